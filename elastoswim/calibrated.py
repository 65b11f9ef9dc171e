"""Variant "calibrated": the consistent model, with the powers of 1/L it does not derive fitted to the full solution.

In the quasi-static problem the velocities are exactly ``U_A = f Ahat(eps f, L)``, ``U_B = f Bhat(eps f, L)``
(docs/physics.md section 2.5). Variant "calibrated" keeps every term of variant "consistent" and adds float
monomials in eps, f and 1/L fitted to the stored full-order table (``elastoswim.calibration`` fits them and
writes them into ``elastoswim._calibrated_fit``, which this module reads: the model imports data, not the
fitter). Every method, the ODE, gradients and sweeps run on them at the consistent model's cost.

Its range is the table's: ``L >= L_min`` (its smallest fitted separation) and ``eps |f|`` up to the largest
load solved at the nearest separation below (``reach_at``); outside it the fitted powers extrapolate
(``ModelWarning`` on eager calls).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from . import _calibrated_fit as stored
from ._validate import ModelWarning, warn_user

# ``{(n, k, m): c}``: ``sum c eps^n f^k L^m`` (``couplings.Monomials``, with float coefficients).
FloatMonomials = dict[tuple[int, int, int], float]


@cache
def calibrated_corrections(orientation: int) -> tuple[FloatMonomials, FloatMonomials]:
    """The fitted ``(U_A, U_B)`` monomials for either orientation (the mirror image: ``(-1)^j``)."""
    return tuple(
        {key: c * orientation ** key[0] for key, c in table.items()}
        for table in (stored.CORRECTIONS_A, stored.CORRECTIONS_B)
    )


def calibrated_range() -> tuple[np.ndarray, np.ndarray]:
    """``(L, reach)``, sorted by L: the fitted separations of the stored table and the largest load solved
    at each."""
    return np.array(stored.SEPARATIONS), np.array(stored.REACH)


def reach_at(L: float) -> float:
    """The calibrated range's largest ``eps |f|`` at separation ``L``: that of the nearest solved separation
    at or below L (the fixed point reaches less far at smaller L); 0 below the smallest."""
    separations, reach = calibrated_range()
    below = separations <= L * (1 + 1e-12)
    return float(reach[below][-1]) if below.any() else 0.0


def warn_outside(L: float, load: float, where: str) -> None:
    """``ModelWarning`` when ``(L, eps |f|)`` is outside the calibrated range (eager values only)."""
    L_min = stored.SEPARATIONS[0]
    if L < L_min or load > reach_at(L) * (1 + 1e-12):
        warn_user(
            f"{where}: variant 'calibrated' is fitted to the full solution for L >= {L_min:g} and eps |f| up to "
            f"{reach_at(max(L, L_min)):g} there; at L = {L:g}, eps |f| = {load:.3g} its fitted powers extrapolate",
            ModelWarning,
        )


def cross_validated_error() -> float:
    """The calibrated variant's error inside its range, as ``choose_method`` reports it: the largest
    leave-one-separation-out error of Ubar at the interior fitted separations
    (``calibration.cross_validation``)."""
    return stored.CROSS_VALIDATED_ERROR
