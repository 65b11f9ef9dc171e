"""Figure 'flow_field' ([--quick] [--out DIR]); its code and caption: elastoswim/figures/flow_field.py."""

if __name__ == "__main__":
    from elastoswim.figures import launch

    launch("flow_field")
