"""The swimmer's cycle-mean methods and what each is: one record per method, in order of cost.

``cycle.mean_velocity`` dispatches on the name; ``choose_method`` tries the methods without time steps in
this order before the ODE's settings, ``sweep`` and the command line offer the same names. A new method is
a record here and a branch in ``cycle._rates``; nothing else lists the methods.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Method:
    """``name`` (``cycle.mean_velocity``'s module docstring says what each computes); ``time_steps``:
    integrates the ODE (False: a closed form or a quadrature over one period, whose cost does not depend
    on a tolerance)."""

    name: str
    time_steps: bool


# Cheapest first.
REGISTRY = (
    Method("closed", time_steps=False),  # far field and small stroke, from the forcing's moments
    Method("quadrature", time_steps=False),  # the full first-reflection velocities at fixed L
    Method("stroke", time_steps=False),  # the same quadrature along the leading-order stroke L(t)
    Method("ode", time_steps=True),  # the positions integrated over config.cycles periods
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
