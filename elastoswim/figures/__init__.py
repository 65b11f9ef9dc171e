"""The figures of ``elastoswim reproduce``: one module per figure, each a program with ``main(argv)`` and
``--quick`` / ``--out DIR`` (``python -m elastoswim.figures.<name>``; the scripts in ``experiments/``).
Needs matplotlib (``pip install elastoswim[plot]``)."""

FIGURES = (
    "accuracy_cost",
    "coefficients",
    "deformed_shape",
    "failure_map",
    "flow_field",
    "forcing_design",
    "frequency",
    "full_order",
    "mean_velocity_scaling",
    "scenes",
    "trajectories",
    "variants",
)


def launch(name: str) -> None:
    """Run figure ``name`` as this process's program (the scripts in ``experiments/`` call this)."""
    import importlib

    from ._common import run_as_program

    if name not in FIGURES:
        raise ValueError(f"unknown figure {name!r}; one of {FIGURES}")
    run_as_program(importlib.import_module(f"{__name__}.{name}").main)
