"""Figure 'trajectories' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/trajectories.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("trajectories")
