"""Exact polynomials in (r, C = cos theta) and their axis-safe Cartesian evaluation.

The paper prints every field in spherical components. A field is stored here exactly, as
``Poly`` objects in ``r`` (Laurent) and ``C`` with ``fractions.Fraction`` coefficients, and is
converted once, exactly, to Cartesian form ``u = alpha(r, z) x + beta(r, z) e_z`` using
``sin(theta) e_theta = C x_hat - e_z``. The singular pieces of ``x/r`` cancel in exact arithmetic,
so solid fields become polynomials in ``(|x|^2, z)``, finite with finite gradients at the centre and
on the symmetry axis; no ``sqrt(1 - C^2)`` ever appears.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction

import jax
import jax.numpy as jnp


class Poly:
    """Exact polynomial ``sum c[m, n] r^m C^n`` (``m`` any integer, ``n >= 0``)."""

    __slots__ = ("terms",)

    def __init__(self, terms: Mapping[tuple[int, int], Fraction] | None = None):
        self.terms = {k: Fraction(v) for k, v in (terms or {}).items() if v != 0}

    @staticmethod
    def const(value) -> Poly:
        return Poly({(0, 0): Fraction(value)})

    @staticmethod
    def _lift(other) -> Poly:
        return other if isinstance(other, Poly) else Poly.const(other)

    def __add__(self, other):
        other = Poly._lift(other)
        out = dict(self.terms)
        for k, v in other.terms.items():
            out[k] = out.get(k, 0) + v
        return Poly(out)

    __radd__ = __add__

    def __neg__(self):
        return Poly({k: -v for k, v in self.terms.items()})

    def __sub__(self, other):
        return self + (-Poly._lift(other))

    def __rsub__(self, other):
        return Poly._lift(other) - self

    def __mul__(self, other):
        other = Poly._lift(other)
        out: dict[tuple[int, int], Fraction] = {}
        for (m1, n1), v1 in self.terms.items():
            for (m2, n2), v2 in other.terms.items():
                key = (m1 + m2, n1 + n2)
                out[key] = out.get(key, 0) + v1 * v2
        return Poly(out)

    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, Poly):
            # Only division by a monomial in r is needed (e.g. "/ r**3").
            (((m, n), v),) = other.terms.items()
            if n:
                raise ValueError("can only divide by a power of r")
            return Poly({(k[0] - m, k[1]): c / v for k, c in self.terms.items()})
        return Poly({k: v / Fraction(other) for k, v in self.terms.items()})

    def __rtruediv__(self, other):
        # scalar / r^m
        return Poly._lift(other) / self

    def __pow__(self, power: int):
        out = Poly.const(1)
        for _ in range(power):
            out = out * self
        return out

    def __eq__(self, other):
        return self.terms == Poly._lift(other).terms

    def __hash__(self):
        return hash(frozenset(self.terms.items()))

    def __repr__(self):
        body = " + ".join(f"({v})*r^{m}*C^{n}" for (m, n), v in sorted(self.terms.items()))
        return f"Poly({body or 0})"

    def at_r(self, radius) -> Poly:
        """Restrict to a sphere ``r = radius`` (an exact rational): a polynomial in C only."""
        radius = Fraction(radius)
        out: dict[tuple[int, int], Fraction] = {}
        for (m, n), v in self.terms.items():
            out[(0, n)] = out.get((0, n), 0) + v * radius**m
        return Poly(out)

    def laplacian(self) -> Poly:
        """Scalar Laplacian of an axisymmetric field, exactly.

        ``Lap(r^m C^n) = r^(m-2) [(m(m+1) - n(n+1)) C^n + n(n-1) C^(n-2)]`` (spherical coordinates).
        """
        out: dict[tuple[int, int], Fraction] = {}
        for (m, n), v in self.terms.items():
            for key, factor in (((m - 2, n), m * (m + 1) - n * (n + 1)), ((m - 2, n - 2), n * (n - 1))):
                if factor:
                    out[key] = out.get(key, 0) + v * factor
        return Poly(out)

    def on_axis(self, side: int) -> Poly:
        """Restrict to the symmetry axis ``C = side`` (+1 or -1): a Laurent polynomial in r alone."""
        if side not in (1, -1):
            raise ValueError("side must be +1 or -1")
        out: dict[tuple[int, int], Fraction] = {}
        for (m, n), v in self.terms.items():
            out[(m, 0)] = out.get((m, 0), 0) + v * side**n
        return Poly(out)

    def derivative(self) -> Poly:
        """``d/dr`` (at fixed C)."""
        return Poly({(m - 1, n): m * v for (m, n), v in self.terms.items() if m})

    def laurent(self) -> dict[int, Fraction]:
        """``{power of r: coefficient}`` of a polynomial in r alone (e.g. a field on the axis)."""
        if any(n for _, n in self.terms):
            raise ValueError("laurent() needs a polynomial in r only")
        return {m: v for (m, _), v in sorted(self.terms.items())}

    @staticmethod
    def in_r(powers) -> Poly:
        """The Laurent polynomial ``sum c r^m`` of ``{m: c}``."""
        return Poly({(m, 0): Fraction(c) for m, c in dict(powers).items()})

    def legendre(self) -> dict[int, Fraction]:
        """Legendre coefficients ``{l: a_l}`` of a polynomial in C alone."""
        if any(m for m, _ in self.terms):
            raise ValueError("legendre() needs a polynomial in C only")
        rest = dict((n, v) for (_, n), v in self.terms.items())
        out: dict[int, Fraction] = {}
        while rest:
            top = max(rest)
            lead = rest[top]
            p = legendre_poly(top)
            a = lead / p.terms[(0, top)]
            out[top] = a
            for (_, n), v in p.terms.items():
                rest[n] = rest.get(n, 0) - a * v
                if rest[n] == 0:
                    del rest[n]
        return out


R = Poly({(1, 0): Fraction(1)})
C = Poly({(0, 1): Fraction(1)})
COS2 = 2 * C**2 - 1  # cos(2 theta)


def legendre_poly(n: int) -> Poly:
    """Legendre polynomial P_n(C), exactly (Bonnet's recursion)."""
    p_prev, p = Poly.const(1), C
    if n == 0:
        return p_prev
    for k in range(1, n):
        p_prev, p = p, (Fraction(2 * k + 1, k + 1) * C * p - Fraction(k, k + 1) * p_prev)
    return p


CartesianTerms = dict[tuple[int, int], Fraction]  # {(k, n): c}  meaning  sum c r^k z^n


def _to_rz(poly: Poly, shift: int = 0) -> CartesianTerms:
    # r^m C^n = r^(m - n) z^n
    out: CartesianTerms = {}
    for (m, n), v in poly.terms.items():
        key = (m - n + shift, n)
        out[key] = out.get(key, 0) + v
    return {k: v for k, v in out.items() if v != 0}


def scalar_terms(field: Poly) -> CartesianTerms:
    """Cartesian terms of a scalar field given as a Poly in (r, C)."""
    return _to_rz(field)


def vector_terms(radial: Poly, polar_over_sin: Poly) -> tuple[CartesianTerms, CartesianTerms]:
    """Cartesian ``(alpha, beta)`` of an axisymmetric vector field, ``u = alpha x + beta e_z``.

    ``radial`` is ``u_r`` and ``polar_over_sin`` is ``u_theta / sin(theta)``.
    """
    alpha = _to_rz(radial + polar_over_sin * C, shift=-1)
    beta = _to_rz(-polar_over_sin)
    return alpha, beta


def axial_component(radial: Poly, polar_over_sin: Poly) -> Poly:
    """``u_z = C u_r - (1 - C^2) u_theta/sin(theta)`` of an axisymmetric vector field, as a Poly."""
    return C * radial - (1 - C**2) * polar_over_sin


def is_regular(terms: CartesianTerms) -> bool:
    """True when the terms are a polynomial in (|x|^2, z): smooth at the origin."""
    return all(k >= 0 and k % 2 == 0 for k, _ in terms)


def _radius(x):
    """``|x|`` over the last axis without overflow for huge points: scaled by ``max |x_i|``, held
    constant under differentiation (the scaled norm is then exactly |x| to every derivative order)."""
    scale = jax.lax.stop_gradient(jnp.max(jnp.abs(x), axis=-1))
    scale = jnp.where(scale > 0, scale, 1.0)
    return scale * jnp.sqrt(jnp.sum((x / scale[..., None]) ** 2, axis=-1))


def evaluate(terms: CartesianTerms, x):
    """Evaluate ``sum c r^k z^n`` at Cartesian points ``x`` of shape (..., 3).

    Regular terms (even k >= 0) as polynomials in ``(|x|^2, z)``; the others as ``r^(k + n) C^n`` with
    ``C = z/r``, so no power of a large r or z overflows before the decay of the field is applied.
    """
    z = x[..., 2]
    out = jnp.zeros_like(z)
    if is_regular(terms):
        r2 = jnp.sum(x * x, axis=-1)
        for (k, n), c in sorted(terms.items()):
            out = out + float(c) * r2 ** (k // 2) * z**n
        return out
    r = _radius(x)
    cosine = z / r
    for (k, n), c in sorted(terms.items()):
        out = out + float(c) * r ** (k + n) * cosine**n
    return out


def evaluate_vector(alpha: CartesianTerms, beta: CartesianTerms, x):
    """Evaluate ``alpha x + beta e_z`` at points ``x`` of shape (..., 3); returns (..., 3)."""
    a = evaluate(alpha, x)[..., None]
    return (a * x).at[..., 2].add(evaluate(beta, x))


def evaluate_in_c(poly: Poly, c):
    """Evaluate a polynomial in C alone at ``c`` (any shape)."""
    if any(m for m, _ in poly.terms):
        raise ValueError("evaluate_in_c needs a polynomial in C only")
    out = jnp.zeros_like(c)
    for (_, n), v in sorted(poly.terms.items()):
        out = out + float(v) * c**n
    return out
