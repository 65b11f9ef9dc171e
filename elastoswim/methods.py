"""The swimmer's cycle-mean methods and what each is: one record per method, in order of cost.

``cycle.mean_velocity`` dispatches on the name; ``choose_method`` tries the methods without time steps in
this order before the ODE's settings, ``sweep`` and the command line offer the same names. A new method is
a record here and a branch in ``cycle._rates``; nothing else lists the methods.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Method:
    """``name``; ``stroke``: evaluated along the stroke L(t) (False: at fixed L, the small-stroke limit);
    ``time_steps``: integrates the ODE (False: a closed form or a quadrature over one period, whose cost
    does not depend on a tolerance); ``summary``: one line."""

    name: str
    stroke: bool
    time_steps: bool
    summary: str


# Cheapest first.
REGISTRY = (
    Method("closed", False, False, "far field and small stroke, from the forcing's moments"),
    Method("quadrature", False, False, "the full first-reflection velocities over one period at fixed L"),
    Method("stroke", True, False, "the same quadrature along the (leading-order) stroke L(t)"),
    Method("ode", True, True, "the positions integrated over config.cycles periods (finite stroke)"),
)
METHODS = tuple(method.name for method in REGISTRY)
# The methods without time steps, cheapest first: the candidates choose_method judges against "stroke".
QUADRATURES = tuple(method.name for method in REGISTRY if not method.time_steps)


def check_method(method, where: str = "mean_velocity") -> str:
    """``method`` if it names a registered method, else ``ValueError`` listing them."""
    if method not in METHODS:
        raise ValueError(f"{where}: method must be one of {METHODS}, got {method!r}")
    return method


def cost_rank(method: str) -> int:
    """The method's place in ``REGISTRY`` (cheapest 0)."""
    return METHODS.index(check_method(method))
