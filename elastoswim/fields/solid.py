"""Solid displacement and pressure of orders 1-3, in material coordinates X (|X| <= 1).

Variant "paper" returns the printed fields (``constants.SOLID_PAPER``). They satisfy the paper's own
equations, which take the material divergence of the Cauchy stress; the correct first-Piola balance
fails at O(eps^2) (docs/physics.md section 1.2, documented in the tests). Variant "consistent" returns the fields
of ``derivation/elastic_sphere.py``: first-Piola balance, ``det F = 1``, traction continuity per
reference area with the fluid stress at the deformed point, centroid gauge ``int u dV = 0``.
"""

from __future__ import annotations

from functools import cache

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
    point_failures,
    readable,
    variant_coefficients,
)


def _solid_polys(variant: str, n: int):
    check_order(n, 1, 3)
    return variant_coefficients(variant).solid[n]


@cache
def _displacement_terms(variant: str, n: int):
    ur, uth, _ = _solid_polys(variant, n)
    alpha, beta = _poly.vector_terms(ur, uth)
    # The fields are smooth at the centre: the x/r singularities cancel exactly.
    assert _poly.is_regular(alpha) and _poly.is_regular(beta)
    return alpha, beta


@cache
def _pressure_terms(variant: str, n: int):
    terms = _poly.scalar_terms(_solid_polys(variant, n)[2])
    assert _poly.is_regular(terms)
    return terms


def _prepare(X, f, where):
    X, f = as_real(X, where), as_real(f, where)
    if f.ndim:
        raise ValueError(f"{where}: f must be a scalar (vmap over it for several), got shape {f.shape}")
    return X, f, [*point_failures(X, inside=True, what=where), finite_failure(f, "f")]


@readable
def solid_displacement_term(
    X: Float[ArrayLike, "*points 3"], f: Float[ArrayLike, ""], n: int, *, variant: str = "paper"
) -> Float[Array, "*points 3"]:
    """Order-n coefficient ``u^(n)`` of the displacement (units of R0) at material points X (..., 3)."""
    terms = _displacement_terms(variant, n)
    X, f, failures = _prepare(X, f, "solid_displacement_term")
    out = f**n * _poly.evaluate_vector(*terms, X)
    return guard(out, *failures, overflow_failure(out, "solid_displacement_term"))


@readable
def solid_pressure_term(
    X: Float[ArrayLike, "*points 3"], f: Float[ArrayLike, ""], n: int, *, variant: str = "paper"
) -> Float[Array, "*points"]:
    """Order-n coefficient ``p_s^(n)`` of the solid pressure (units of the shear modulus); shape (...)."""
    terms = _pressure_terms(variant, n)
    X, f, failures = _prepare(X, f, "solid_pressure_term")
    out = f**n * _poly.evaluate(terms, X)
    return guard(out, *failures, overflow_failure(out, "solid_pressure_term"))


def _series(X, f, eps, order, variant, where, vector: bool):
    """``sum_{1 <= n <= order} (eps f)^n w_n(X)``, ``w_n`` the order-n field per ``f^n``."""
    check_order(order)
    variant_coefficients(variant)
    X, f, failures = _prepare(X, f, where)
    eps = as_real(eps, where)
    s = eps * f
    out = jnp.zeros_like(X if vector else X[..., 0])
    for n in range(1, order + 1):
        unit = (
            _poly.evaluate_vector(*_displacement_terms(variant, n), X)
            if vector
            else _poly.evaluate(_pressure_terms(variant, n), X)
        )
        out = out + s**n * unit
    return guard(out, *failures, eps_failure(eps), overflow_failure(out, where))


@readable
def solid_displacement(
    X: Float[ArrayLike, "*points 3"],
    f: Float[ArrayLike, ""],
    eps: Float[ArrayLike, ""],
    *,
    variant: str = "paper",
    order: int = 3,
) -> Float[Array, "*points 3"]:
    """Displacement ``sum_{1 <= n <= order} eps^n u^(n)(X)``; X shape (..., 3), returns (..., 3)."""
    return _series(X, f, eps, order, variant, "solid_displacement", vector=True)


@readable
def solid_pressure(
    X: Float[ArrayLike, "*points 3"],
    f: Float[ArrayLike, ""],
    eps: Float[ArrayLike, ""],
    *,
    variant: str = "paper",
    order: int = 3,
) -> Float[Array, "*points"]:
    """Solid pressure ``sum_{1 <= n <= order} eps^n p_s^(n)(X)``; X shape (..., 3), returns (...)."""
    return _series(X, f, eps, order, variant, "solid_pressure", vector=False)
