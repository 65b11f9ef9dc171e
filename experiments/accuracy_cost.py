"""Figure 'accuracy_cost' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/accuracy_cost.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("accuracy_cost")
