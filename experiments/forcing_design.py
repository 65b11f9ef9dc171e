"""Figure 'forcing_design' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/forcing_design.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("forcing_design")
