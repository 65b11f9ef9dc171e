"""Fluid velocity and pressure of each order, in the lab frame (sphere centred at the origin).

Order 0 is the rigid sphere; order 1 vanishes (``U_1 = 0``, paper section 2); orders 2 and 3 are
the Stokes flows forced by the shapes ``s^(2)``, ``s^(3)`` through the perturbed no-slip condition,
built from the exact shape-mode responses of ``constants.SHAPE_MODES``. For variant "paper" this
reproduces the printed ``v^(2)``, ``v^(3)`` exactly and mends the printed pressures (docs/physics.md section 1.1:
the sign in ``p^(2)`` and the power ``r^-3`` in ``p^(3)``), which the tests check.
"""

from __future__ import annotations

from functools import cache

from jaxtyping import Array, ArrayLike, Float

from .. import _poly
from .._validate import (
    as_real,
    check_order,
    eps_failure,
    finite_failure,
    guard,
    overflow_failure,
    point_failures,
    readable,
    variant_coefficients,
)
from ..constants import RIGID_P, RIGID_VR, RIGID_VTH, SHAPE_MODES, Poly


@cache
def order_polys(variant: str, n: int) -> tuple[Poly, Poly, Poly]:
    """Exact ``(v_r, v_theta/sin, p)`` of order n per ``f^(n+1)``."""
    if n == 0:
        return RIGID_VR, RIGID_VTH, RIGID_P
    zero = Poly()
    if n == 1:
        return zero, zero, zero
    vr, vth, p = zero, zero, zero
    for degree, amplitude in variant_coefficients(variant).shape[n].legendre().items():
        mode = SHAPE_MODES[degree]
        vr = vr + amplitude * mode.velocity_r
        vth = vth + amplitude * mode.velocity_theta
        p = p + amplitude * mode.pressure
    return vr, vth, p


@cache
def _velocity_terms(variant: str, n: int):
    vr, vth, _ = order_polys(variant, n)
    return _poly.vector_terms(vr, vth)


@cache
def _pressure_terms(variant: str, n: int):
    return _poly.scalar_terms(order_polys(variant, n)[2])


def _prepare(x, f, where):
    x, f = as_real(x, where), as_real(f, where)
    if f.ndim:
        raise ValueError(f"{where}: f must be a scalar (vmap over it for several), got shape {f.shape}")
    return x, f, [*point_failures(x, inside=False, what=where), finite_failure(f, "f")]


@readable
def fluid_velocity_term(
    x: Float[ArrayLike, "*points 3"], f: Float[ArrayLike, ""], n: int, *, variant: str = "paper"
) -> Float[Array, "*points 3"]:
    """Order-n coefficient ``v^(n)`` of the fluid velocity (units of U_ch).

    x: points, shape (..., 3), |x| >= 1 (sphere radius R0 = 1). f: force density (scalar).
    Returns shape (..., 3).
    """
    check_order(n)
    variant_coefficients(variant)
    x, f, failures = _prepare(x, f, "fluid_velocity_term")
    out = f ** (n + 1) * _poly.evaluate_vector(*_velocity_terms(variant, n), x)
    return guard(out, *failures, overflow_failure(out, "fluid_velocity_term"))


@readable
def fluid_pressure_term(
    x: Float[ArrayLike, "*points 3"], f: Float[ArrayLike, ""], n: int, *, variant: str = "paper"
) -> Float[Array, "*points"]:
    """Order-n coefficient ``p_f^(n)`` of the fluid pressure (units of eta_f U_ch / R0); shape (...)."""
    check_order(n)
    variant_coefficients(variant)
    x, f, failures = _prepare(x, f, "fluid_pressure_term")
    out = f ** (n + 1) * _poly.evaluate(_pressure_terms(variant, n), x)
    return guard(out, *failures, overflow_failure(out, "fluid_pressure_term"))


def _series(x, f, eps, order, variant, where, vector: bool):
    """``f sum_{n <= order} (eps f)^n w_n(x)``, ``w_n`` the order-n field per ``f^(n + 1)``: written so
    that eps = 0 with a large f gives the rigid field, not 0 * inf."""
    check_order(order)
    variant_coefficients(variant)
    x, f, failures = _prepare(x, f, where)
    eps = as_real(eps, where)
    s = eps * f
    if vector:
        unit = [_poly.evaluate_vector(*_velocity_terms(variant, n), x) for n in range(order + 1)]
    else:
        unit = [_poly.evaluate(_pressure_terms(variant, n), x) for n in range(order + 1)]
    out = f * sum(s**n * w for n, w in enumerate(unit))
    return guard(out, *failures, eps_failure(eps), overflow_failure(out, where))


@readable
def fluid_velocity(
    x: Float[ArrayLike, "*points 3"],
    f: Float[ArrayLike, ""],
    eps: Float[ArrayLike, ""],
    *,
    variant: str = "paper",
    order: int = 3,
) -> Float[Array, "*points 3"]:
    """Fluid velocity ``sum_{n <= order} eps^n v^(n)(x)``; x shape (..., 3), returns (..., 3)."""
    return _series(x, f, eps, order, variant, "fluid_velocity", vector=True)


@readable
def fluid_pressure(
    x: Float[ArrayLike, "*points 3"],
    f: Float[ArrayLike, ""],
    eps: Float[ArrayLike, ""],
    *,
    variant: str = "paper",
    order: int = 3,
) -> Float[Array, "*points"]:
    """Fluid pressure ``sum_{n <= order} eps^n p_f^(n)(x)``; x shape (..., 3), returns (...)."""
    return _series(x, f, eps, order, variant, "fluid_pressure", vector=False)
