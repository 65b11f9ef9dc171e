"""One elastic sphere under a body force: translational velocity and aspect ratio."""

from __future__ import annotations

import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from ._validate import (
    as_real,
    check_order,
    eps_failure,
    finite_failure,
    guard,
    overflow_failure,
    readable,
    variant_coefficients,
    warn_expansion,
)
from .fields.shape import surface_radius


@readable
def sphere_velocity(
    f: Float[ArrayLike, "*batch"], eps: Float[ArrayLike, "*batch"], *, variant: str = "paper", order: int = 3
) -> Float[Array, "*batch"]:
    """Translational velocity ``U = f [1 + U_2 f^2 eps^2] + O(eps^4)`` along e_z (units of U_ch).

    ``U^(1) = U^(3) = 0`` (paper section 2; parity), so orders 2 and 3 give the same value.
    ``U_2 = -31/380`` (variant "paper") or ``-37/380`` (variant "consistent", docs/physics.md section 1).
    f and eps broadcast against each other.
    """
    check_order(order)
    coefficients = variant_coefficients(variant)
    f, eps = as_real(f, "sphere_velocity"), as_real(eps, "sphere_velocity")
    s = eps * f  # the velocity depends on eps and f through U = f (1 + U_2 (eps f)^2) only
    correction = float(coefficients.velocity2) * s**2 if order >= 2 else jnp.zeros_like(s)
    out = f * (1.0 + correction)
    out = guard(out, finite_failure(f, "f"), eps_failure(eps), overflow_failure(out, "sphere_velocity"))
    warn_expansion(f, eps, order, "sphere_velocity")
    return out


@readable
def aspect_ratio(
    f: Float[ArrayLike, ""], eps: Float[ArrayLike, ""], *, variant: str = "paper", order: int = 3
) -> Float[Array, ""]:
    """Axial length over equatorial diameter of the truncated shape ``r_s`` (dimensionless).

    Expanded, it is ``1 - (93/152) f^2 eps^2`` ("paper") or ``1 - (111/152) f^2 eps^2``
    ("consistent"); odd shape modes cancel in the axial length.
    """
    poles = surface_radius(jnp.array([0.0, jnp.pi, jnp.pi / 2]), f, eps, variant=variant, order=order)
    warn_expansion(f, eps, order, "aspect_ratio")
    return (poles[0] + poles[1]) / (2.0 * poles[2])
