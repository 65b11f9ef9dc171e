"""Faxen operators: the velocity of a sphere placed in an ambient Stokes flow.

``faxen(u, x0, c) = u(x0) + c Lap u(x0)``, the Laplacian taken by forward-over-forward autodiff of
any velocity-field callable ``u: (3,) -> (3,)``. A rigid unit sphere has ``c = 1/6``
(Faxen's first law). The paper's elastic sphere B uses ``c = 1/6 + (31/228) eps^2 f_B^2``
(printed without f_B^2: the shape correction is O(eps^2 f_B^2)), and ``faxen_deformed`` is the law of
a sphere deformed into ``r = 1 + delta P2`` (docs/physics.md section 2).
"""

from __future__ import annotations

from collections.abc import Callable

import jax
import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from ._validate import as_real, eps_failure, finite_failure, guard, overflow_failure, readable
from .constants import FAXEN_P2_AXIAL, FAXEN_P2_LAPLACIAN, FAXEN_P2_QUARTIC, FAXEN_SPHERE, PAPER


def second_derivative(u, x0, direction):
    """``(direction . grad)^2 u`` at x0, by forward-over-forward autodiff."""
    first = lambda x: jax.jvp(u, (x,), (direction,))[1]  # noqa: E731
    return jax.jvp(first, (x0,), (direction,))[1]


def laplacian(u: Callable, x0: Float[ArrayLike, 3]) -> Float[Array, 3]:
    """Laplacian of a vector field ``u: (3,) -> (3,)`` at a point x0 of shape (3,)."""
    axes = jnp.eye(3, dtype=jnp.result_type(x0))
    return sum(second_derivative(u, x0, axes[i]) for i in range(3))


def _point(x0, where):
    x0 = as_real(x0, where)
    if x0.shape != (3,):
        raise ValueError(f"{where}: x0 must be one point of shape (3,), got {x0.shape}")
    return x0


@readable
def faxen(u: Callable, x0: Float[ArrayLike, 3], coeff: Float[ArrayLike, ""]) -> Float[Array, 3]:
    """``u(x0) + coeff * Lap u(x0)`` for an ambient flow ``u`` at a sphere centre x0 (shape (3,))."""
    x0, coeff = _point(x0, "faxen"), as_real(coeff, "faxen")
    out = u(x0) + coeff * laplacian(u, x0)
    return guard(
        out, finite_failure(x0, "x0"), finite_failure(coeff, "coeff"), overflow_failure(out, "faxen")
    )


@readable
def faxen_rigid(u: Callable, x0: Float[ArrayLike, 3]) -> Float[Array, 3]:
    """Velocity of a force-free rigid unit sphere at x0 in the ambient flow u: Faxen's law, c = 1/6."""
    return faxen(u, x0, float(FAXEN_SPHERE))


@readable
def faxen_paper_elastic(
    u: Callable, x0: Float[ArrayLike, 3], f_b: Float[ArrayLike, ""], eps: Float[ArrayLike, ""]
) -> Float[Array, 3]:
    """The paper's Faxen operator of the elastic sphere B, ``c = 1/6 + (31/228) eps^2 f_B^2``.

    Variant "paper" (section 3), with the f_B^2 that the O(eps^2) shape carries (docs/physics.md section 2).
    """
    f_b, eps = as_real(f_b, "faxen_paper_elastic"), as_real(eps, "faxen_paper_elastic")
    checks = finite_failure(f_b, "f_b"), eps_failure(eps)
    f_b = guard(f_b, *checks)  # before the coefficient's own check, which would name the wrong input
    return guard(faxen(u, x0, float(FAXEN_SPHERE) + float(PAPER.faxen_b2) * (eps * f_b) ** 2), *checks)


@readable
def faxen_deformed(u: Callable, x0: Float[ArrayLike, 3], delta: Float[ArrayLike, ""]) -> Float[Array, ""]:
    """Axial velocity of a force-free sphere ``r = 1 + delta P2`` at x0 in an axisymmetric flow u.

    ``U_z = v_z + (1/6)(1 - delta) Lap v_z + (delta/2) d_zz v_z + (delta/20) d_zz Lap v_z`` to O(delta)
    (docs/physics.md section 1.4; the last term, on flows of degree >= 4, by fourth-order autodiff); the
    symmetry axis of the flow and of the body is e_z through x0. Returns a scalar.
    """
    x0, delta = _point(x0, "faxen_deformed"), as_real(delta, "faxen_deformed")
    axial = jnp.array([0.0, 0.0, 1.0], dtype=x0.dtype)
    uz = lambda x: u(x)[2]  # noqa: E731
    lap_uz = lambda x: laplacian(lambda y: u(y)[2:], x)[0]  # noqa: E731
    lap = lap_uz(x0)
    dzz = second_derivative(uz, x0, axial)
    dzz_lap = second_derivative(lap_uz, x0, axial)
    out = (
        uz(x0)
        + float(FAXEN_SPHERE) * (1.0 + float(6 * FAXEN_P2_LAPLACIAN) * delta) * lap
        + float(FAXEN_P2_AXIAL) * delta * dzz
        + float(FAXEN_P2_QUARTIC) * delta * dzz_lap
    )
    return guard(
        out, finite_failure(x0, "x0"), finite_failure(delta, "delta"), overflow_failure(out, "faxen_deformed")
    )
