"""Figure 'frequency' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/frequency.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("frequency")
