"""Surface shape ``r_s(theta) = 1 + eps^2 s^(2)(theta) + eps^3 s^(3)(theta)`` (s^(1) = 0).

theta is the polar angle of the deformed (spatial) surface, measured from the force direction e_z.
"""

from __future__ import annotations

import jax.numpy as jnp

from .. import _poly
from .._validate import check_eps, check_finite, check_order, require_float64, variant_coefficients


def surface_shape_term(theta, f, n: int, *, variant: str = "paper"):
    """Order-n shape coefficient ``s^(n)(theta)`` (units of R0); theta any shape, returns that shape."""
    check_order(n)
    shape = variant_coefficients(variant).shape
    require_float64(theta, f, where="surface_shape_term")
    theta = check_finite(theta, "theta")
    f = check_finite(f, "f")
    return f**n * _poly.evaluate_in_c(shape.get(n, _poly.Poly()), jnp.cos(theta))


def surface_radius(theta, f, eps, *, variant: str = "paper", order: int = 3):
    """Deformed surface ``r_s(theta) = 1 + sum_{n <= order} eps^n s^(n)(theta)`` (units of R0)."""
    check_order(order)
    require_float64(eps, where="surface_radius")
    eps = check_eps(eps)
    out = 1.0 + 0.0 * jnp.asarray(theta)
    for n in range(2, order + 1):
        out = out + eps**n * surface_shape_term(theta, f, n, variant=variant)
    return out
