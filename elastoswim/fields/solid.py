"""Solid displacement and pressure of orders 1-3, in material coordinates X (|X| <= 1).

Variant "paper" returns the printed fields (``constants.SOLID_PAPER``). They satisfy the paper's own
equations, which take the material divergence of the Cauchy stress; the correct first-Piola balance
fails at O(eps^2) (NOTES section 2, documented in the tests). Variant "consistent" returns the fields
of ``derivation/elastic_sphere.py``: first-Piola balance, ``det F = 1``, traction continuity per
reference area with the fluid stress at the deformed point, centroid gauge ``int u dV = 0``.
"""

from __future__ import annotations

from functools import lru_cache

from .. import _poly
from .._validate import check_eps, check_finite, check_order, check_points, require_float64, variant_coefficients


def _solid_polys(variant: str, n: int):
    check_order(n, 1, 3)
    return variant_coefficients(variant).solid[n]


@lru_cache(maxsize=None)
def _displacement_terms(variant: str, n: int):
    ur, uth, _ = _solid_polys(variant, n)
    alpha, beta = _poly.vector_terms(ur, uth)
    # The fields are smooth at the centre: the x/r singularities cancel exactly.
    assert _poly.is_regular(alpha) and _poly.is_regular(beta)
    return alpha, beta


@lru_cache(maxsize=None)
def _pressure_terms(variant: str, n: int):
    terms = _poly.scalar_terms(_solid_polys(variant, n)[2])
    assert _poly.is_regular(terms)
    return terms


def _prepare(X, f, where):
    require_float64(X, f, where=where)
    return check_points(X, inside=True, what=where), check_finite(f, "f")


def solid_displacement_term(X, f, n: int, *, variant: str = "paper"):
    """Order-n coefficient ``u^(n)`` of the displacement (units of R0) at material points X (..., 3)."""
    terms = _displacement_terms(variant, n)
    X, f = _prepare(X, f, "solid_displacement_term")
    return f**n * _poly.evaluate_vector(*terms, X)


def solid_pressure_term(X, f, n: int, *, variant: str = "paper"):
    """Order-n coefficient ``p_s^(n)`` of the solid pressure (units of the shear modulus); shape (...)."""
    terms = _pressure_terms(variant, n)
    X, f = _prepare(X, f, "solid_pressure_term")
    return f**n * _poly.evaluate(terms, X)


def solid_displacement(X, f, eps, *, variant: str = "paper", order: int = 3):
    """Displacement ``sum_{1 <= n <= order} eps^n u^(n)(X)``; X shape (..., 3), returns (..., 3)."""
    check_order(order)
    require_float64(eps, where="solid_displacement")
    eps = check_eps(eps)
    out = 0.0 * X
    for n in range(1, order + 1):
        out = out + eps**n * solid_displacement_term(X, f, n, variant=variant)
    return out


def solid_pressure(X, f, eps, *, variant: str = "paper", order: int = 3):
    """Solid pressure ``sum_{1 <= n <= order} eps^n p_s^(n)(X)``; X shape (..., 3), returns (...)."""
    check_order(order)
    require_float64(eps, where="solid_pressure")
    eps = check_eps(eps)
    out = 0.0 * X[..., 0]
    for n in range(1, order + 1):
        out = out + eps**n * solid_pressure_term(X, f, n, variant=variant)
    return out
