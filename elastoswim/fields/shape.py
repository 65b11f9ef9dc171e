"""Surface shape ``r_s(theta) = 1 + eps^2 s^(2)(theta) + eps^3 s^(3)(theta)`` (s^(1) = 0).

theta is the polar angle of the deformed (spatial) surface, measured from the force direction e_z.
"""

from __future__ import annotations

import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from .. import _poly
from .._validate import (
    as_real,
    check_order,
    eps_failure,
    finite_failure,
    guard,
    overflow_failure,
    readable,
    variant_coefficients,
)


def _prepare(theta, f, where):
    theta, f = as_real(theta, where), as_real(f, where)
    if f.ndim:
        raise ValueError(f"{where}: f must be a scalar (vmap over it for several), got shape {f.shape}")
    return theta, f, [finite_failure(theta, "theta"), finite_failure(f, "f")]


@readable
def surface_shape_term(
    theta: Float[ArrayLike, "*angles"], f: Float[ArrayLike, ""], n: int, *, variant: str = "paper"
) -> Float[Array, "*angles"]:
    """Order-n shape coefficient ``s^(n)(theta)`` (units of R0); theta any shape, returns that shape."""
    check_order(n)
    shape = variant_coefficients(variant).shape
    theta, f, failures = _prepare(theta, f, "surface_shape_term")
    out = f**n * _poly.evaluate_in_c(shape.get(n, _poly.Poly()), jnp.cos(theta))
    return guard(out, *failures, overflow_failure(out, "surface_shape_term"))


@readable
def surface_radius(
    theta: Float[ArrayLike, "*angles"],
    f: Float[ArrayLike, ""],
    eps: Float[ArrayLike, ""],
    *,
    variant: str = "paper",
    order: int = 3,
) -> Float[Array, "*angles"]:
    """Deformed surface ``r_s(theta) = 1 + sum_{n <= order} eps^n s^(n)(theta)`` (units of R0)."""
    check_order(order)
    shape = variant_coefficients(variant).shape
    theta, f, failures = _prepare(theta, f, "surface_radius")
    eps = as_real(eps, "surface_radius")
    s, c = eps * f, jnp.cos(theta)
    out = jnp.ones_like(theta)
    for n in range(2, order + 1):  # s^(n) scales as f^n: eps^n s^(n) = (eps f)^n shape_n
        out = out + s**n * _poly.evaluate_in_c(shape.get(n, _poly.Poly()), c)
    return guard(out, *failures, eps_failure(eps), overflow_failure(out, "surface_radius"))
