"""Swimming at fixed separation: the even part of the midpoint velocity, its cycle mean, and its curve.

The solid's load is proportional to ``s = eps f``, so B's shape depends on ``(s, L)`` only and
``U_mid = f Uhat(s, L)`` exactly (also discretely). Reversing f reverses the forces, so the part of
``U_mid`` odd in f is the reciprocal back-and-forth and the even part ``U_even(f) = (U_mid(f) +
U_mid(-f))/2 = f Uhat_odd(eps f)`` is what survives a cycle at fixed L. Both signs are solved on one
base mesh: discretisation errors linear in f (e.g. the mesh's fore-aft asymmetry, which gives the rigid
pair a spurious ``U_mid ~ 1e-7 f``) cancel exactly, and at eps = 0 the even part is zero to round-off.

Cycle mean for ``f = sin(phi)``: ``U_even(sin(phi))`` has period pi and is even about pi/2, so its mean
is that over [0, pi/2]. The integrand is a power series in ``sin^2(phi)``; the trapezoidal rule with m
intervals on [0, pi/2] (node 0 is free: ``U_even(0) = 0``) is exact for powers ``sin^(2k)`` with
k < 2m (it is the periodic trapezoidal rule, spectrally accurate), where Gauss-Legendre on the quarter
period is exact for none of them; the rule with every other node gives the error estimate for free.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ._checks import check_eps, check_iteration, finite
from .pair import PairModel, PairSolution


@dataclass(frozen=True)
class EvenPart:
    """``value``: ``U_even(f)`` (U_ch); ``plus``, ``minus``: the solves at +f and -f; ``seconds``: both."""

    value: float
    plus: PairSolution
    minus: PairSolution
    seconds: float


@dataclass(frozen=True)
class MeanVelocity:
    """Cycle mean of ``U_mid`` for ``f = sin(phi)`` at fixed L (U_ch), its quadrature error ``estimate``
    (the difference from the rule on every other node), the phases and ``U_even`` there, wall seconds."""

    value: float
    estimate: float
    phases: np.ndarray
    even_parts: np.ndarray
    seconds: float


@dataclass(frozen=True)
class OddFit:
    """Least-squares fit ``Uhat_odd(s) = c1 s + c3 s^3 + ...`` (``coefficients = (c1, c3, ...)``) of the odd
    part of ``U_mid / f`` in ``s = eps f`` at separation L; ``s``, ``values``: the data (``Uhat_odd``);
    ``residual``: largest misfit; ``seconds``: all solves."""

    L: float
    coefficients: np.ndarray
    s: np.ndarray
    values: np.ndarray
    residual: float
    seconds: float

    @classmethod
    def fit(cls, L, s, values, terms: int, seconds: float = 0.0) -> OddFit:
        """The least-squares fit of data ``values = Uhat_odd(s)`` by ``terms`` odd powers of s."""
        s, values = np.asarray(s, dtype=np.float64), np.asarray(values, dtype=np.float64)
        design = s[:, None] ** (2 * np.arange(terms) + 1)
        coefficients = np.linalg.lstsq(design, values, rcond=None)[0]
        return cls(
            L=L,
            coefficients=coefficients,
            s=s,
            values=values,
            residual=float(np.abs(design @ coefficients - values).max()),
            seconds=seconds,
        )

    def mean_velocity(self, eps) -> float:
        """Cycle mean for ``f = sin(phi)``: ``sum_k c_(2k+1) eps^(2k+1) <sin^(2k+2)>``,
        ``<sin^(2n)> = binom(2n, n) / 4^n``."""
        eps = check_eps(eps)
        return float(
            sum(
                c * eps ** (2 * k + 1) * math.comb(2 * k + 2, k + 1) / 4 ** (k + 1)
                for k, c in enumerate(self.coefficients)
            )
        )


@dataclass(frozen=True)
class MeanVelocityTable:
    """Cycle means ``values[i, j]`` at ``L[i]``, ``eps[j]`` (U_ch) from one odd-part fit per L (``fits``),
    each fit's largest misfit as the error scale, wall ``seconds`` in all."""

    eps: np.ndarray
    L: np.ndarray
    values: np.ndarray
    fits: tuple[OddFit, ...]
    seconds: float


def _model(L, model: PairModel | None, options: dict, tol: float) -> PairModel:
    """``model`` (checked against L), or one built from ``options``; ``tol`` checked first, before any
    meshing."""
    check_iteration(tol, 1)
    if model is not None:
        if model.L != L:
            raise ValueError(f"model is of L = {model.L}, asked for L = {L}")
        return model
    return PairModel(L, **options)


def even_part(eps, L, f, *, model: PairModel | None = None, tol: float = 1e-8, **options) -> EvenPart:
    """``U_even(f) = (U_mid(f) + U_mid(-f))/2`` from two solves on one base mesh (``model``, or one built
    from ``options``: ``resolution``, ``r_out``, ``growth``)."""
    f = finite("f", f)
    model = _model(L, model, options, tol)
    plus, minus = model.solve(eps, f, tol=tol), model.solve(eps, -f, tol=tol)
    return EvenPart(0.5 * (plus.U_mid + minus.U_mid), plus, minus, plus.seconds + minus.seconds)


def mean_velocity(
    eps, L, *, points: int = 2, model: PairModel | None = None, tol: float = 1e-8, **options
) -> MeanVelocity:
    """Cycle mean of ``U_mid`` for ``f = sin(phi)`` at fixed L: trapezoidal rule in the phase with
    ``points`` nodes in (0, pi/2] (``2 points`` solves), error estimate from the ``points/2`` rule."""
    if isinstance(points, bool) or not isinstance(points, int) or points < 2 or points % 2:
        raise ValueError(
            f"points must be an even int >= 2 (the estimate uses every other node), got {points!r}"
        )
    eps = check_eps(eps)
    model = _model(L, model, options, tol)
    start = time.perf_counter()
    phases = 0.5 * np.pi * np.arange(1, points + 1) / points
    values = np.array([even_part(eps, L, math.sin(phi), model=model, tol=tol).value for phi in phases])

    def trapezoid(v):  # nodes 1..m of m intervals on [0, pi/2]; node 0 contributes U_even(0) = 0
        return (np.sum(v[:-1]) + 0.5 * v[-1]) / v.size

    value = trapezoid(values)
    return MeanVelocity(
        value=float(value),
        estimate=float(abs(value - trapezoid(values[1::2]))),
        phases=phases,
        even_parts=values,
        seconds=time.perf_counter() - start,
    )


def fit_odd_part(
    L, s, *, terms: int = 2, model: PairModel | None = None, tol: float = 1e-8, **options
) -> OddFit:
    """Solve at ``eps = s_k``, ``f = +-1`` for each ``s_k > 0`` (one base mesh) and fit ``Uhat_odd(s) =
    U_even(f = 1, eps = s)`` by ``terms`` odd powers ``c1 s + c3 s^3 + ...`` (least squares)."""
    s = np.asarray(s, dtype=np.float64)
    if s.ndim != 1 or s.size < terms or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError(f"s must be >= {terms} finite positive values, got {s!r}")
    model = _model(L, model, options, tol)
    start = time.perf_counter()
    values = [even_part(s_k, L, 1.0, model=model, tol=tol).value for s_k in s]
    return OddFit.fit(model.L, s, values, terms, seconds=time.perf_counter() - start)


def mean_velocity_table(eps, L, *, s=None, terms: int = 3, tol: float = 1e-8, **options) -> MeanVelocityTable:
    """Cycle means for ``f = sin(phi)`` over the grid ``L x eps``: per L one base mesh (``options``) and one
    odd-part fit over ``s`` (default: 5 values evenly up to ``max(eps)``), every eps from the same curve
    (exact scaling), so the cost is ``2 len(s)`` coupled solves per L, whatever the number of eps."""
    eps = np.array([check_eps(e) for e in np.atleast_1d(eps)])
    L = np.atleast_1d(np.asarray(L, dtype=np.float64))
    s = np.linspace(0.2, 1.0, 5) * eps.max() if s is None else np.asarray(s, dtype=np.float64)
    start = time.perf_counter()
    fits = tuple(fit_odd_part(L_i, s, terms=terms, tol=tol, **options) for L_i in L)
    values = np.array([[fit.mean_velocity(e) for e in eps] for fit in fits])
    return MeanVelocityTable(eps=eps, L=L, values=values, fits=fits, seconds=time.perf_counter() - start)
