"""Exact axial drag of two equal rigid spheres in Stokes flow: the reference for the first reflection.

Two rigid spheres of radius 1 (units of R0), centres a distance ``L > 2`` apart on the z axis, in
Stokes flow at rest at infinity. Bispherical coordinates put the spheres on ``xi = +-alpha`` with
``cosh(alpha) = L/2``; the axisymmetric Stokes stream function separates in them (Stimson & Jeffery
1926) and each Legendre mode ``n`` gives a 2x2 system in closed form. The force on each sphere is
``F = 6 pi mu a U lambda`` (``a = 1``); ``lambda`` is dimensionless. With ``s = sinh(alpha)``,
``m = 2n + 1`` and ``c_n = n(n+1) / ((2n-1)(2n+3))``:

* Equal velocities (both spheres at ``U`` along the line of centres), Stimson & Jeffery (1926), Proc.
  R. Soc. Lond. A 111, 110-116:
  ``lambda = (4/3) s sum_n c_n [1 - (4 sinh^2(m alpha/2) - m^2 s^2) / (2 sinh(m alpha) + m sinh 2alpha)]``.
* Equal and opposite velocities (``+-U``, the spheres approach), Maude (1961), Brit. J. Appl. Phys. 12,
  293-295, and Brenner (1961), Chem. Eng. Sci. 16, 242-251: by symmetry the midplane carries no normal
  velocity and no shear stress, so this is one sphere approaching a *free* (shear-free, undeformed)
  plane at distance ``L/2``, Brenner's case (ii) -- not his rigid no-slip wall, case (i):
  ``lambda = (4/3) s sum_n c_n [(4 cosh^2(m alpha/2) + m^2 s^2) / (2 sinh(m alpha) - m sinh 2alpha) - 1]``.

Both brackets are evaluated in a form divided through by ``e^(m alpha)`` (with ``q = e^(-m alpha)``
each is ``q`` times a ratio of O(1) terms), so nothing overflows for large ``L`` and the cancellation
``2 sinh(m alpha) - m sinh(2 alpha) = O(alpha^3)`` of the approach denominator is done analytically.

Mobility forms, velocities in units of the isolated velocity ``F/(6 pi mu a)``: the swimmer pushes its
spheres with ``+-F``, so they move at ``+-U`` with ``U = F / (6 pi mu a lambda_approach)``, i.e.
``approach_mobility = 1/lambda_approach``. The first reflection (Rotne-Prager on the axis) gives
``1 -+ (3/(2L) - 1/L^3)``; the exact mobilities differ from it by ``-15/(4 L^4) + O(L^-6)`` (Jeffrey &
Onishi 1984, J. Fluid Mech. 139, 261-290: ``x11a -+ x12a`` for equal spheres). Near contact
``lambda_approach = 1/(2h) + (9/20) ln(1/h) + O(1)`` with the gap ``h = L - 2`` (lubrication:
``F = 6 pi mu (a/2)^2 (2U)/h``; the log from Jeffrey & Onishi's ``g2``), while the equal-velocity
factor stays finite, ``lambda -> 0.645`` at contact (Faxen's value; Cooley & O'Neill 1969).

The series converge like ``e^(-2n alpha)`` with ``alpha ~ sqrt(h)`` near contact: ``terms`` (static)
is the truncation, and the default ``DEFAULT_TERMS = 400`` keeps the neglected tail below ~1e-16
relative for ``L >= 2.01`` (``alpha >= 0.0999``: ``e^(-2 * 400 * 0.0999) ~ 2e-35`` times ``n^2 alpha^2``).
Closer, pass more: the functions raise unless ``2 terms alpha >= 36`` (``h = 1e-3`` needs ~600 terms).
"""

from __future__ import annotations

from functools import cache

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ._validate import FirstReflectionWarning, as_real, readable, warn_user
from .params import CONTACT

# Neglected tail < ~1e-16 relative down to L = 2.01 (module docstring); a few hundred terms are cheap.
DEFAULT_TERMS = 400
# The tail after `terms` modes is ~exp(-2 terms alpha); demand exp(-36) ~ 2e-16 or raise.
_TAIL_EXPONENT = 36.0
# Below this argument sinh(y) - y is summed as its Taylor series (no cancellation); above, directly.
_SERIES_SWITCH = 1.0
# Odd Taylor terms y^3/3! .. y^25/25! of sinh(y) - y; at y = 1 the next one is ~1e-28 of the sum.
_SHC_TERMS = 11


def _check_terms(terms) -> int:
    if isinstance(terms, bool) or not isinstance(terms, int) or terms < 1:
        raise ValueError(f"terms must be a positive Python int (static), got {terms!r}")
    return terms


def _check_domain(L, where: str):
    """``L`` unchanged, with an error (raised under jit, vmap and grad too) unless finite and > 2."""
    return eqx.error_if(
        L,
        ~(L > CONTACT) | ~jnp.isfinite(L),
        f"{where}: L must be finite and > 2: spheres of radius 1 overlap at L <= 2",
    )


def _sinh_minus_identity(y):
    """``sinh(y) - y`` without cancellation for small ``y``; both branches stay finite (grad-safe)."""
    small = jnp.minimum(y, _SERIES_SWITCH)
    y2 = small * small
    series = jnp.zeros_like(small)
    for k in range(_SHC_TERMS, 0, -1):  # Horner in y^2: y^3/3! (1 + y^2/(4*5) (1 + y^2/(6*7) (...)))
        series = 1.0 + series * y2 / ((2 * k + 2) * (2 * k + 3))
    series = series * small * y2 / 6.0
    return jnp.where(y < _SERIES_SWITCH, series, jnp.sinh(y) - y)


@eqx.filter_jit
def _drag_series(L, terms: int, approach: bool, where: str):
    """``lambda`` of either problem, shape of ``L``; the bracket of mode n is ``q`` times O(1) terms.
    Compiled once per (shape, terms, problem): eager calls would otherwise compile op by op."""
    L = _check_domain(L, where)
    u = 0.5 * L - 1.0  # half the gap: accurate near contact, where cosh(alpha) - 1 is all that matters
    s = jnp.sqrt(u) * jnp.sqrt(u + 2.0)  # sinh(alpha), without forming (L/2)^2 (no overflow)
    alpha = jnp.log1p(u + s)  # arccosh(L/2), accurate as alpha -> 0
    alpha = eqx.error_if(
        alpha,
        jnp.any(2 * terms * alpha < _TAIL_EXPONENT),
        f"{where}: L is too close to contact for terms={terms}: pass terms >= 18/alpha, "
        "alpha = arccosh(L/2) (about 18/sqrt(L - 2))",
    )
    s_over_e = s / (0.5 * L + s)  # sinh(alpha) e^(-alpha), in (0, 1/2)
    # Modes along a new last axis of the same rank as L (the project forbids rank promotion).
    n = jnp.arange(1, terms + 1, dtype=jnp.float64).reshape((1,) * L.ndim + (terms,))
    a, s, s_over_e = alpha[..., None], s[..., None], s_over_e[..., None]
    m = 2.0 * n + 1.0
    x = m * a
    q = jnp.exp(-x)
    # q m sinh(2 alpha) and q m^2 s^2 built from exponentials that never overflow (m >= 3).
    m_sinh2a_q = 0.5 * m * (jnp.exp(-(m - 2.0) * a) - jnp.exp(-(m + 2.0) * a))
    m2_s2_q = (m * s_over_e * jnp.exp(-(n - 0.5) * a)) ** 2
    # 1 - q, accurate for small x. One expm1 only: XLA:CPU (jaxlib 0.10.2) miscompiled expm1(-x) next to
    # expm1(-2x) in one fused sum of >= 4096 terms (wrong values under jit; see the test of long series).
    one_minus_q = -jnp.expm1(-x)
    one_minus_q2 = one_minus_q * (1.0 + q)  # 2 sinh(m alpha) e^(-m alpha)
    if approach:
        # (4 cosh^2 + m^2 s^2)/(2 sinh(m a) - m sinh 2a) - 1 = q [2(1+q) + m sinh 2a + m^2 s^2] / D,
        # D = q [2 sinh(m a) - m sinh(2a)] = q [2 (sinh x - x) - m (sinh 2a - 2a)] since x = m a:
        # the O(a) parts cancel exactly, the O(a^3) rest has no cancellation (m^2 > 4).
        numerator = 2.0 * q * (1.0 + q) + m_sinh2a_q + m2_s2_q
        # Clamped so the branch jnp.where discards stays finite (sinh(x) overflows; its grad would be NaN).
        xs = jnp.minimum(x, _SERIES_SWITCH)
        small = 2.0 * _sinh_minus_identity(xs) - m * _sinh_minus_identity(2.0 * xs / m)
        denominator = jnp.where(x < _SERIES_SWITCH, q * small, one_minus_q2 - m_sinh2a_q)
    else:
        # 1 - (4 sinh^2 - m^2 s^2)/(2 sinh(m a) + m sinh 2a) = q [2(1-q) + m sinh 2a + m^2 s^2] / (...):
        # every term positive, no cancellation.
        numerator = 2.0 * q * one_minus_q + m_sinh2a_q + m2_s2_q
        denominator = one_minus_q2 + m_sinh2a_q
    weight = n * (n + 1.0) / ((2.0 * n - 1.0) * (2.0 * n + 3.0))
    return (4.0 / 3.0) * s[..., 0] * jnp.sum(weight * numerator / denominator, axis=-1)


@readable
def equal_velocity_drag(L, terms: int = DEFAULT_TERMS):
    """Stimson-Jeffery factor ``lambda(L)``: both spheres at ``U`` along the line of centres,
    ``F = 6 pi mu a U lambda`` on each (dimensionless, shape of ``L``; ``L`` centre to centre in radii).
    ``lambda < 1``: each sphere drags the other along; ``-> 0.645`` at contact, ``-> 1`` as ``L -> inf``."""
    where = "equal_velocity_drag"
    return _drag_series(as_real(L, where), _check_terms(terms), approach=False, where=where)


@readable
def approach_drag(L, terms: int = DEFAULT_TERMS):
    """Maude/Brenner factor ``lambda(L)``: the spheres at ``+-U`` (approaching), ``F = 6 pi mu a U lambda``
    on each (dimensionless, shape of ``L``). Brenner's free-surface case; ``~ 1/(2 (L - 2))`` near contact."""
    where = "approach_drag"
    return _drag_series(as_real(L, where), _check_terms(terms), approach=True, where=where)


@readable
def approach_mobility(L, terms: int = DEFAULT_TERMS):
    """Exact speed of each sphere under equal and opposite forces ``+-F``, in units of the isolated
    velocity ``F/(6 pi mu a)``: ``1/approach_drag(L)`` (dimensionless, shape of ``L``)."""
    return 1.0 / approach_drag(L, terms)


@readable
def equal_velocity_mobility(L, terms: int = DEFAULT_TERMS):
    """Exact speed of each sphere under equal forces ``F`` along the axis, units of ``F/(6 pi mu a)``:
    ``1/equal_velocity_drag(L)`` (dimensionless, shape of ``L``)."""
    return 1.0 / equal_velocity_drag(L, terms)


@eqx.filter_jit
def _rotne_prager_axial(L, where: str):
    """The partner's velocity per unit isolated velocity on the axis, ``3/(2L) - 1/L^3`` (Rotne-Prager)."""
    L = _check_domain(L, where)
    return 1.5 / L - 1.0 / L**3


@readable
def first_reflection_approach(L):
    """Rotne-Prager (first-reflection) counterpart of ``approach_mobility``: ``1 - (3/(2L) - 1/L^3)``."""
    where = "first_reflection_approach"
    return 1.0 - _rotne_prager_axial(as_real(L, where), where=where)


@readable
def first_reflection_equal_velocity(L):
    """Rotne-Prager counterpart of ``equal_velocity_mobility``: ``1 + 3/(2L) - 1/L^3``."""
    where = "first_reflection_equal_velocity"
    return 1.0 + _rotne_prager_axial(as_real(L, where), where=where)


@readable
def first_reflection_error(L, terms: int = DEFAULT_TERMS):
    """Relative error of the first-reflection approach mobility against the exact one,
    ``first_reflection_approach / approach_mobility - 1`` (dimensionless, shape of ``L``); it is
    ``+15/(4 L^4) + O(L^-5)`` far apart and tends to ``+inf`` at contact (the exact mobility -> 0).
    A small difference of O(1) numbers: its error is absolute, ~1e-16 (relative ~1e-9 at L = 80)."""
    # first_reflection * lambda - 1 == first_reflection / mobility - 1, without a second division.
    return first_reflection_approach(L) * approach_drag(L, terms) - 1.0


# Warn when the first reflection's mobility is off the exact one by more than this, i.e. for L below
# REFLECTION_LIMIT = reflection_limit(REFLECTION_WARN) (stored, so a warning check costs nothing; a
# test recomputes it).
REFLECTION_WARN = 1e-2
REFLECTION_LIMIT = 4.8008


@cache
def reflection_limit(tolerance: float = REFLECTION_WARN) -> float:
    """The separation below which ``first_reflection_error`` exceeds ``tolerance`` (~4.8 for 1 %),
    interpolated on a fine grid in one call (the error falls monotonically with L); cached."""
    L = 2.0 + np.geomspace(1e-2, 1e3, 4001)
    error = np.asarray(first_reflection_error(jnp.asarray(L)))
    i = int(np.argmax(error <= tolerance))
    if i == 0:
        return float(L[0])
    # log-linear interpolation between the bracketing grid points
    x0, x1, y0, y1 = np.log(L[i - 1]), np.log(L[i]), np.log(error[i - 1]), np.log(error[i])
    return float(np.exp(x0 + (np.log(tolerance) - y0) * (x1 - x0) / (y1 - y0)))


def first_reflection_error_near(L) -> float:
    """``first_reflection_error`` at a concrete ``L`` (host float), with as many series terms as its
    closeness to contact needs (``2 terms alpha >= 36``, in powers of two to bound recompiles)."""
    L = float(L)
    alpha = float(np.arccosh(L / 2))
    terms = max(DEFAULT_TERMS, 1 << int(np.ceil(np.log2(_TAIL_EXPONENT / (2 * alpha) + 1))))
    return float(first_reflection_error(L, terms))


def warn_first_reflection(L, where: str, what: str = "the stroke's closest approach") -> None:
    """Warn (concrete L only) when the spheres come too close for the first reflection: ``L`` the
    smallest separation they reach (``what`` says which one it is)."""
    if isinstance(L, jax.core.Tracer):
        return
    L = float(np.min(np.asarray(L)))
    limit = REFLECTION_LIMIT
    if CONTACT < L < limit:
        error = first_reflection_error_near(L)
        warn_user(
            f"{where}: {what} is L = {L:.6g} < {limit:.3g}, where the first reflection's pair mobility is "
            f"off the exact two-sphere value (Stimson-Jeffery/Brenner) by {100 * error:.1f} %; Ubar "
            "inherits an error of that order.",
            FirstReflectionWarning,
        )
