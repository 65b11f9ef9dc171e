"""One elastic sphere under a body force: translational velocity and aspect ratio."""

from __future__ import annotations

import jax.numpy as jnp

from ._validate import check_eps, check_finite, check_order, require_float64, variant_coefficients, warn_expansion
from .fields.shape import surface_radius


def sphere_velocity(f, eps, *, variant: str = "paper", order: int = 3):
    """Translational velocity ``U = f [1 + U_2 f^2 eps^2] + O(eps^4)`` along e_z (units of U_ch).

    ``U^(1) = U^(3) = 0`` (paper section 2; parity), so orders 2 and 3 give the same value.
    ``U_2 = -31/380`` (variant "paper") or ``-37/380`` (variant "consistent", NOTES section 2).
    """
    check_order(order)
    coefficients = variant_coefficients(variant)
    require_float64(f, eps, where="sphere_velocity")
    f, eps = check_finite(f, "f"), check_eps(eps)
    warn_expansion(f, eps, order, "sphere_velocity")
    correction = float(coefficients.velocity2) * f**2 * eps**2 if order >= 2 else 0.0
    return f * (1.0 + correction)


def aspect_ratio(f, eps, *, variant: str = "paper", order: int = 3):
    """Axial length over equatorial diameter of the truncated shape ``r_s`` (dimensionless).

    Expanded, it is ``1 - (93/152) f^2 eps^2`` ("paper") or ``1 - (111/152) f^2 eps^2``
    ("consistent"); odd shape modes cancel in the axial length.
    """
    require_float64(f, eps, where="aspect_ratio")
    warn_expansion(f, eps, order, "aspect_ratio")
    poles = surface_radius(jnp.array([0.0, jnp.pi, jnp.pi / 2]), f, eps, variant=variant, order=order)
    return (poles[0] + poles[1]) / (2.0 * poles[2])
