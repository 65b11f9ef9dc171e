"""Figure 'scenes' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/scenes.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("scenes")
