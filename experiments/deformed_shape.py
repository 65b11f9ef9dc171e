"""Figure 'deformed_shape' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/deformed_shape.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("deformed_shape")
