"""Figure 'mean_velocity_scaling' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/mean_velocity_scaling.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("mean_velocity_scaling")
