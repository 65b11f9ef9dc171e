"""Figure 'full_order' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/full_order.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("full_order")
