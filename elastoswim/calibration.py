"""Fitting variant "calibrated" to the full solution, and writing the fit as data.

Variant "calibrated" (``elastoswim.calibrated``, docs/physics.md section 2.6) keeps every term of variant
"consistent" and adds, for each power ``s^j`` (j = 0..5) of the midpoint ``(Ahat + Bhat)/2`` and of the half
difference ``(Bhat - Ahat)/2`` of the velocities per unit force, the next powers of 1/L beyond those the
consistent model derives (``POWERS``), fitted by least squares to the stored full-order table
(``elastoswim.full_order``): so the large-L limit is the asymptotic model, exactly, and the fit only carries
what the asymptotics leave. The rigid pair (j = 0) is fitted to the exact two-sphere mobility
(``rigid_pair``) rather than to the table, which agrees with it to 2e-5. The fit carries ``s^0 .. s^5`` (the
velocity is a polynomial of degree 6 in f): ``s^5`` swims (for the sinusoid ``(5/16) c5 eps^5``, 8e-4 of
Ubar at eps = 0.2), ``s^4`` holds the isolated sphere's next mobility term.

The model does not fit at run time: ``python -m elastoswim.calibration`` writes the fitted monomials, the
fitted range and the cross-validated error into ``elastoswim/_calibrated_fit.py`` (a module of floats, with
the table's SHA-256), which the model imports; ``tests/test_calibrated.py`` refits and compares, so a
changed table or consistent model cannot leave a stale fit. This module sits above the model (it runs it).
"""

from __future__ import annotations

import argparse
import hashlib
import math
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import rigid_pair
from ._validate import require_float64, restart_in_float64
from .couplings import Monomials, merge, velocity_monomials
from .forcing import sine_moment
from .full_order import TABLE, FullOrderTable, load_table
from .params import SwimmerConfig

DATA = Path(__file__).with_name("_calibrated_fit.py")

# (part, j) -> the powers m of L^-m fitted to the full solution. Each list starts at the first power the
# consistent model does not derive: midpoint j = 1 is exact through 1/L^6, j = 3 through 1/L^2 with no
# 1/L^3 term (docs/physics.md section 2.5); the difference holds the pair's second reflection (1/L^4 for the
# rigid pair, 1/L^5 at O(eps), B's response to A's flow curvature at O(eps^3 / L^3)).
POWERS = {
    ("difference", 0): tuple(range(4, 14)),
    ("midpoint", 1): (7, 8, 9, 10),
    ("difference", 1): (5, 6, 7, 8),
    ("midpoint", 2): (4, 5, 6, 7),
    ("difference", 2): (4, 5, 6, 7),
    ("midpoint", 3): (4, 5, 6, 7),
    ("difference", 3): (3, 4, 5, 6),
    # the model has no s^4, s^5 terms: the isolated sphere's s^4 mobility (the constant) and the couplings
    ("midpoint", 4): (0, 3, 4, 5),
    ("difference", 4): (0, 3, 4, 5),
    ("midpoint", 5): (2, 3, 4, 5),
    ("difference", 5): (2, 3, 4, 5),
}
# Degree of the polynomial in s fitted to each L's velocities (its s^0..s^5 coefficients are used).
TAYLOR_DEGREE = 7
# Separations below this are not fitted: near contact the lubrication layer makes the velocities
# singular in L - 2, beyond reach of a few powers of 1/L (at L = 2.5 the consistent model is 12 % off).
FIT_MIN_L = 3.0
# Powers s^0 .. s^(TERMS - 1) carried.
TERMS = 6
# The s^j coefficient of a separation is fitted only where its loads reach this far: the s^4 and s^5 terms
# are ~1e-4 of the velocity at s = 0.12 and indistinguishable from the misfit there.
DETERMINED = {4: 0.2, 5: 0.2}
# The rigid pair's fit: separations from the table's smallest to this, log-spaced.
RIGID_FIT_L = 200.0


def taylor_coefficients(table: FullOrderTable) -> tuple[np.ndarray, np.ndarray]:
    """``(Ahat_j, Bhat_j)``, each (n, TERMS): the s^0..s^5 coefficients at each of the table's L (f = f_A = +1,
    orientation +1), from a least-squares polynomial over its solved loads, of degree ``TAYLOR_DEGREE`` or
    two below the number of loads where fewer were solved; NaN where a coefficient is not determined
    (``DETERMINED``)."""
    out = []
    for data in (table.A, table.B):
        rows = []
        for values, reach in zip(data, table.reach(), strict=True):
            solved = np.isfinite(values)
            degree = min(TAYLOR_DEGREE, int(solved.sum()) - 2)
            row = np.polynomial.polynomial.polyfit(table.s_signed[solved], values[solved], degree)[:TERMS]
            row = np.pad(row, (0, TERMS - row.size), constant_values=np.nan)
            row[[j for j in range(TERMS) if reach < DETERMINED.get(j, 0.0)]] = np.nan
            rows.append(row)
        out.append(np.array(rows))
    return out[0], out[1]


def _model_coefficients(L: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The consistent model's ``(Ahat_j, Bhat_j)`` (n, TERMS) at the separations ``L`` (orientation +1)."""
    out = []
    for monomials in velocity_monomials(SwimmerConfig(variant="consistent")):
        rows = np.zeros((L.size, TERMS))
        for (n, _, m), c in monomials.items():
            rows[:, n] += float(c) * L**m
        out.append(rows)
    return out[0], out[1]


def _fit(L: np.ndarray, residual: np.ndarray, powers, weight) -> np.ndarray:
    """Least squares of ``sum_m c_m L^-m`` on ``residual``, each row weighted by ``weight``."""
    design = L[:, None] ** -np.array(powers, dtype=np.float64)
    return np.linalg.lstsq(design * weight[:, None], residual * weight, rcond=None)[0]


def corrections(table: FullOrderTable | None = None, exclude=()) -> tuple[Monomials, Monomials]:
    """The fitted ``(U_A, U_B)`` monomials ``{(j, j + 1, -m): c}`` (floats; orientation +1), fitted to
    ``table`` (the stored one by default) without the separations in ``exclude`` (cross-validation)."""
    require_float64(where="elastoswim.calibration (the rigid-pair fit)")
    table = load_table() if table is None else table
    keep = ~np.isin(table.L, np.asarray(exclude, dtype=np.float64)) & (table.L >= FIT_MIN_L)
    L = table.L[keep]
    full_a, full_b = (c[keep] for c in taylor_coefficients(table))
    model_a, model_b = _model_coefficients(L)
    residual = {
        "midpoint": ((full_a + full_b) - (model_a + model_b)) / 2,
        "difference": ((full_b - full_a) - (model_b - model_a)) / 2,
    }
    # The rigid pair: Ahat_0 = -Bhat_0 = the exact approach mobility (no midpoint part, by symmetry).
    rigid_L = np.geomspace(L.min(), RIGID_FIT_L, 200)
    exact = np.asarray(rigid_pair.approach_mobility(rigid_L), dtype=np.float64)
    rigid_residual = {"difference": -(exact - _model_coefficients(rigid_L)[0][:, 0])}
    table_a: Monomials = {}
    table_b: Monomials = {}
    for (part, j), powers in POWERS.items():
        if j == 0:  # relative to the mobility (~1)
            coefficients = _fit(rigid_L, rigid_residual[part], powers, 1 / exact)
        else:  # relative to the swimming terms (~1/L^2): every separation counts alike
            known = np.isfinite(residual[part][:, j])
            coefficients = _fit(L[known], residual[part][known, j], powers, L[known] ** 2)
        sign = 1.0 if part == "midpoint" else -1.0  # A = mid - diff, B = mid + diff
        for m, c in zip(powers, coefficients, strict=True):
            table_a[(j, j + 1, -m)] = table_a.get((j, j + 1, -m), 0.0) + float(c) * sign
            table_b[(j, j + 1, -m)] = table_b.get((j, j + 1, -m), 0.0) + float(c)
    return table_a, table_b


def fixed_L_mean_velocity(tables: tuple[Monomials, Monomials], eps, L) -> np.ndarray:
    """``Ubar`` for ``f = sin(nu t)`` at fixed L and small stroke from velocity tables ``(U_A, U_B)``
    (orientation +1): ``sum (c_A + c_B)/2 eps^n <sin^k> L^m``, in NumPy (no program to compile per L)."""
    eps, L = np.asarray(eps, dtype=np.float64), np.asarray(L, dtype=np.float64)
    out = np.zeros(np.broadcast_shapes(eps.shape, L.shape))
    for table in tables:
        for (n, k, m), c in table.items():
            out = out + float(c) / 2 * eps**n * sine_moment(k) * L**m
    return out


def cross_validation(eps=(0.05, 0.1, 0.2), table: FullOrderTable | None = None):
    """Leave one separation out: ``(L, relative)``, ``relative[i, j]`` the error of the calibrated
    ``Ubar(eps_j)`` at ``L_i`` fitted without ``L_i`` (NaN beyond the table's reach there, and below
    ``FIT_MIN_L``); at the smallest and largest fitted L this is an extrapolation."""
    table = load_table() if table is None else table
    eps = np.asarray(eps, dtype=np.float64)
    full, _ = table.mean_velocity(eps)
    model = velocity_monomials(SwimmerConfig(variant="consistent"))
    relative = np.full((table.L.size, eps.size), np.nan)
    for i, L in enumerate(table.L):
        if L < FIT_MIN_L:
            continue
        fit = corrections(table, exclude=(L,))
        tables = tuple(merge(m, c) for m, c in zip(model, fit, strict=True))
        relative[i] = fixed_L_mean_velocity(tables, eps, L) / full[i] - 1
    return table.L, relative


def interior(L: np.ndarray) -> np.ndarray:
    """Mask of the fitted separations strictly inside the fitted range, where leaving one out of the fit
    and predicting it interpolates."""
    fitted = L >= FIT_MIN_L
    return fitted & (L > L[fitted].min()) & (L < L[fitted].max())


def cross_validated_error(table: FullOrderTable | None = None) -> float:
    """The largest ``|relative|`` of ``cross_validation()`` at the ``interior`` separations: the calibrated
    variant's error inside its range, as ``choose_method`` reports it."""
    L, relative = cross_validation(table=table)
    inside = interior(L)
    return float(np.nanmax(np.abs(relative[inside]))) if inside.any() else math.inf


def fitted_range(table: FullOrderTable) -> tuple[np.ndarray, np.ndarray]:
    """``(L, reach)``, sorted by L: the fitted separations of ``table`` and the largest load solved at each."""
    order = np.argsort(table.L)
    fitted = table.L[order] >= FIT_MIN_L
    return table.L[order][fitted], table.reach()[order][fitted]


def table_digest(path: str | Path = TABLE) -> str:
    """SHA-256 of the stored table's bytes: what the written fit was fitted to."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@lru_cache(maxsize=1)
def fit() -> dict:
    """Everything the model reads of the fit, from the stored table: ``digest``, ``corrections`` (the
    ``(U_A, U_B)`` monomials, orientation +1), ``separations`` and ``reach`` (``fitted_range``) and
    ``cross_validated_error``."""
    table = load_table()
    separations, reach = fitted_range(table)
    return dict(
        digest=table_digest(),
        corrections=corrections(table),
        separations=tuple(float(L) for L in separations),
        reach=tuple(float(s) for s in reach),
        cross_validated_error=cross_validated_error(table),
    )


def _table_text(table: Monomials) -> str:
    rows = "".join(f"    {key!r}: {float(c)!r},\n" for key, c in sorted(table.items()))
    return "{\n" + rows + "}"


def render(data: dict) -> str:
    """The text of ``_calibrated_fit.py`` for ``data`` (``fit()``): floats by ``repr``, which round-trips
    exactly."""
    table_a, table_b = data["corrections"]
    return (
        '"""Variant "calibrated"\'s fit to the full-order table: generated by ``python -m elastoswim.calibration``\n'
        "(``elastoswim.calibration``); do not edit. ``tests/test_calibrated.py`` refits and compares.\n"
        '"""\n\n'
        "# SHA-256 of elastoswim/reference/table.json, the table fitted.\n"
        f'TABLE_SHA256 = "{data["digest"]}"\n'
        "# The fitted (U_A, U_B) monomials {(n, k, m): c}, c eps^n f^k L^m, orientation +1.\n"
        f"CORRECTIONS_A = {_table_text(table_a)}\n"
        f"CORRECTIONS_B = {_table_text(table_b)}\n"
        "# The fitted separations (ascending) and the largest eps |f| solved at each.\n"
        f"SEPARATIONS = {data['separations']!r}\n"
        f"REACH = {data['reach']!r}\n"
        "# Leave-one-separation-out error of Ubar at the interior separations (calibration.cross_validation).\n"
        f"CROSS_VALIDATED_ERROR = {data['cross_validated_error']!r}\n"
    )


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m elastoswim.calibration", description="Refit variant 'calibrated' and write its data."
    )
    parser.add_argument("--check", action="store_true", help="compare with the stored fit, write nothing")
    args = parser.parse_args(argv)
    text = render(fit())
    if args.check:
        stale = DATA.read_text() != text
        print(f"{DATA}: {'stale: run python -m elastoswim.calibration' if stale else 'up to date'}")
        return int(stale)
    DATA.write_text(text)
    print(f"wrote {DATA}")
    return 0


if __name__ == "__main__":
    restart_in_float64([sys.executable, "-m", "elastoswim.calibration", *sys.argv[1:]])
    raise SystemExit(main())
