"""Figure 'variants' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/variants.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("variants")
