"""Figure 'coefficients' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/coefficients.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("coefficients")
