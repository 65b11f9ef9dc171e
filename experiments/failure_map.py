"""Figure 'failure_map' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/failure_map.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("failure_map")
