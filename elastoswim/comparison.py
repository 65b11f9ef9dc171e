"""The reduced models against the full solution: the stored table's cycle means beside both variants'.

``compare`` evaluates the paper's and the consistent variant (methods "closed" and "quadrature", fixed L,
small stroke, force actuation, the sliding surface off: the full solution is quasi-static) on the table's
separations and the eps of ``EPS``; ``model_error`` interpolates a variant's measured relative error, as
``choose_method`` reports it. The table itself is read by ``elastoswim.full_order``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ._validate import ModelWarning
from .cycle import mean_velocity
from .forcing import Sinusoid
from .full_order import FullOrderTable, load_table
from .params import SwimmerConfig, SwimmerParams

# The swimming table of the report: the separations of the stored table and these eps.
EPS = (0.02, 0.05, 0.1, 0.2, 0.3)
# A frequency high enough that the leading-order stroke 4/nu never reaches contact at the smallest L; the
# fixed-L methods compared here do not depend on it (the sliding surface, a rate effect, is off: the
# full solution is quasi-static).
COMPARISON_NU = 100.0


@dataclass(frozen=True)
class Comparison:
    """The full solution against the reduced models on the grid ``L`` (n,) x ``eps`` (k,): ``full`` and its
    ``error`` bar (n, k); ``models[(variant, method)]`` (n, k) for methods "closed" and "quadrature" (fixed
    L, small stroke, force actuation, sliding off); ``relative(...)`` each model's relative error."""

    L: np.ndarray
    eps: np.ndarray
    full: np.ndarray
    error: np.ndarray
    models: dict

    def relative(self, variant: str, method: str = "quadrature") -> np.ndarray:
        return self.models[(variant, method)] / self.full - 1

    def within(self, variant: str, tolerance: float, method: str = "quadrature") -> np.ndarray:
        """Where the model is within ``tolerance`` of the full solution, its error bar counted against it."""
        return np.abs(self.relative(variant, method)) + self.error / np.abs(self.full) <= tolerance


def compare(table: FullOrderTable | None = None, eps=EPS) -> Comparison:
    """``Comparison`` of both variants with the stored full solution (``load_table()`` by default)."""
    table = load_table() if table is None else table
    eps = np.asarray(eps, dtype=np.float64)
    full, error = table.mean_velocity(eps)
    models = {}
    with warnings.catch_warnings():  # the comparison is the point: the models are used where they fail
        warnings.simplefilter("ignore", ModelWarning)
        for variant in ("paper", "consistent"):
            config = SwimmerConfig(variant=variant, sliding=False)
            for method in ("closed", "quadrature"):
                models[(variant, method)] = np.array(
                    [
                        [
                            float(mean_velocity(SwimmerParams(e, L, Sinusoid(COMPARISON_NU)), method, config))
                            for e in eps
                        ]
                        for L in table.L
                    ]
                )
    return Comparison(table.L, eps, full, error, models)


@lru_cache(maxsize=1)
def _default_comparison() -> Comparison:
    return compare()


def model_error(variant: str, eps: float, L: float) -> float | None:
    """The relative error of ``variant`` (method "quadrature", fixed L) against the full solution at
    ``(eps, L)``, interpolated in (log L, log eps) over the stored table; ``None`` outside it (L beyond
    its separations, eps beyond its loads, or no table)."""
    try:
        comparison = _default_comparison()
    except FileNotFoundError:
        return None
    errors = np.abs(comparison.relative(variant)) + comparison.error / np.abs(comparison.full)
    order = np.argsort(comparison.L)
    log_L, log_eps = np.log(comparison.L[order]), np.log(comparison.eps)
    errors = errors[order]
    if not (log_L[0] <= np.log(L) <= log_L[-1] and log_eps[0] <= np.log(max(eps, 1e-300)) <= log_eps[-1]):
        return None
    i = min(int(np.searchsorted(log_L, np.log(L), side="right")) - 1, log_L.size - 2)
    j = min(int(np.searchsorted(log_eps, np.log(eps), side="right")) - 1, log_eps.size - 2)
    u = (np.log(L) - log_L[i]) / (log_L[i + 1] - log_L[i])
    v = (np.log(eps) - log_eps[j]) / (log_eps[j + 1] - log_eps[j])
    corners = errors[i : i + 2, j : j + 2]
    if not np.all(np.isfinite(corners)):
        return None
    value = (
        (1 - u) * (1 - v) * corners[0, 0]
        + u * (1 - v) * corners[1, 0]
        + (1 - u) * v * corners[0, 1]
        + u * v * corners[1, 1]
    )
    return float(value)
