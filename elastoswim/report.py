"""The report of ``elastoswim reproduce``: the paper's printed numbers beside both variants, and the figures.

Most numbers in the table are read off the library's functions by a route independent of the stored
coefficient they are compared with, so a "reproduced" mark means the library's model gives the printed
value, not that a constant equals itself; the two that are not (the paper's P3 coefficient and Faxen
coefficient, which its variant stores and uses as printed) are marked as read back:

- ``U_2``: the drag law ``U = f (1 + a_2/5)`` of the P2 shape, projected from ``surface_radius`` (the
  shape, not the stored velocity coefficient), checked against ``sphere_velocity``;
- the aspect ratio: ``aspect_ratio`` at three eps, Richardson-extrapolated;
- the P3 coefficient of ``s^(3)``: ``surface_radius`` projected on P3 (Gauss-Legendre; for variant
  "paper" this reads its stored ``s^(3)`` back);
- the stresslet of ``v^(3)``: ``-r^2 v_r / (3 C^2 - 1)`` of ``fluid_velocity_term`` far away;
- the paper's Faxen coefficient: the operator ``faxen_paper_elastic`` applied to the test field
  ``(0, 0, z^2)`` (``Lap v_z = 2``; the operator is built from the stored coefficient: read back);
- the swimmer's Ubar: method "closed", built from the fields' monomials (not from the printed value), at
  ``SWIM_EPS``, ``SWIM_L``.
"""

from __future__ import annotations

import ast
import itertools
import json
import warnings
from fractions import Fraction
from pathlib import Path

import jax.numpy as jnp
import numpy as np

from . import sphere
from ._validate import DriftWarning
from .constants import PAPER, STRESSLET3_PAPER
from .couplings import laurent_sum, swimming_coefficients
from .cycle import mean_velocity
from .faxen import faxen_paper_elastic
from .fields import fluid_velocity_term, surface_radius
from .forcing import Sinusoid
from .params import SwimmerConfig, SwimmerParams

# "(reproduced)" when the library's value is the printed one to this relative accuracy (the read-off
# routes are exact up to round-off, ~1e-13, or Richardson-extrapolated, ~1e-11).
REPRODUCED = 1e-9
VARIANTS = ("paper", "consistent")
# The truncated shape and velocity are polynomials in eps: their coefficients are read off exactly at a
# moderate eps (round-off ~1e-16 / eps^n); the aspect ratio is a ratio of them, so it is extrapolated.
EPS = 0.1
RICHARDSON_EPS = (4e-2, 2e-2, 1e-2)
# Ubar is read at a small eps and a large L, where the closed form's leading powers dominate.
SWIM_EPS, SWIM_L = 1e-3, 1e3
# Rows whose paper value reads the stored coefficient back (no independent route): not "reproduced".
READ_BACK = ("P3 coefficient of s^(3)", "Faxen F_B: c in (1/6 + c eps^2 f_B^2) Lap")


def _legendre_projection(variant: str, degree: int, eps: float = EPS) -> float:
    """The P_degree coefficient of ``surface_radius(theta, f = 1, eps)`` by Gauss-Legendre in cos(theta)."""
    c, w = np.polynomial.legendre.leggauss(24)
    radius = np.asarray(surface_radius(jnp.asarray(np.arccos(c)), 1.0, eps, variant=variant))
    legendre = np.polynomial.legendre.Legendre.basis(degree)(c)
    return (2 * degree + 1) / 2 * float(np.sum(w * radius * legendre))


def velocity2(variant: str) -> float:
    """``U_2`` from the drag of the projected P2 shape, ``a_2 / 5`` per (eps f)^2 (only eps^2 P2 in the shape)."""
    return _legendre_projection(variant, 2) / EPS**2 / 5


def velocity2_direct(variant: str) -> float:
    """``U_2`` from ``sphere_velocity`` (``f (1 + U_2 (eps f)^2)`` exactly), the cross-check of ``velocity2``."""
    return (float(sphere.sphere_velocity(1.0, EPS, variant=variant)) - 1) / EPS**2


def aspect2(variant: str) -> float:
    """``c`` in the aspect ratio ``1 - c f^2 eps^2``: ``aspect_ratio`` at three eps halving, Richardson-extrapolated
    twice (the ratio of polynomials has every even power of eps: the eps^2 and eps^4 terms are removed)."""
    values = [(1 - float(sphere.aspect_ratio(1.0, eps, variant=variant))) / eps**2 for eps in RICHARDSON_EPS]
    for power in (2, 4):  # halving eps: c + a eps^power -> (2^power fine - coarse) / (2^power - 1)
        values = [(2**power * fine - coarse) / (2**power - 1) for coarse, fine in itertools.pairwise(values)]
    return values[0]


def shape3(variant: str) -> float:
    """The P3 coefficient of ``s^(3)`` per f^3 (only eps^3 carries P3)."""
    return _legendre_projection(variant, 3) / EPS**3


def stresslet3(variant: str) -> float:
    """``-r^2 v_r / (3 C^2 - 1)`` of ``v^(3)`` per f^4 on the axis far away (relative error ~1/r^2)."""
    r = 1e6
    return float(-fluid_velocity_term(jnp.array([0.0, 0.0, r]), 1.0, 3, variant=variant)[2] * r**2 / 2)


def paper_faxen_coefficient(eps: float = 0.1) -> float:
    """``c`` in the paper's ``F_B = 1 + (1/6 + c eps^2 f_B^2) Lap``, from the operator on ``(0, 0, z^2)``."""
    z0 = 3.0
    value = float(
        faxen_paper_elastic(lambda x: jnp.zeros(3).at[2].set(x[2] ** 2), jnp.array([0.0, 0.0, z0]), 1.0, eps)[
            2
        ]
    )
    return ((value - z0**2) / 2 - 1 / 6) / eps**2


def swimming(variant: str, power: int) -> float:
    """``Ubar L^2 / eps^power`` of the sinusoid, method "closed", at ``SWIM_EPS``, ``SWIM_L``."""
    eps, L = SWIM_EPS, SWIM_L
    params = SwimmerParams(eps, L, Sinusoid(10.0))
    with warnings.catch_warnings():  # the drift of force actuation is the docs' subject, not the table's
        warnings.simplefilter("ignore", DriftWarning)
        return float(mean_velocity(params, "closed", SwimmerConfig(variant=variant)) * L**2 / eps**power)


def paper_table() -> list[dict]:
    """Rows ``{quantity, printed, paper, consistent, verdict}`` (None where a variant has no such number)."""
    rows = [
        (
            "U_2 (U = f [1 + U_2 f^2 eps^2])",
            Fraction(-31, 380),
            velocity2,
            "differs: first-Piola balance (docs/physics.md 1)",
        ),
        ("aspect ratio 1 - c f^2 eps^2: c", Fraction(93, 152), aspect2, "differs: follows s^(2)"),
        (
            "P3 coefficient of s^(3)",
            PAPER.shape[3].legendre()[3],
            shape3,
            "differs: first-Piola balance (docs/physics.md 1)",
        ),
        (
            "stresslet of v^(3): -r^2 v_r / (3C^2-1)",
            STRESSLET3_PAPER,
            stresslet3,
            "differs: the gauge (P1) part of s^(3) (docs/physics.md 1)",
        ),
        (
            "Faxen F_B: c in (1/6 + c eps^2 f_B^2) Lap",
            PAPER.faxen_b2,
            lambda variant: paper_faxen_coefficient() if variant == "paper" else None,
            "replaced: Faxen law of the P2 shape (docs/physics.md 2)",
        ),
        (
            f"Ubar L^2 / eps^3 (sinusoid, at eps = {SWIM_EPS:g}, L = {SWIM_L:g})",
            Fraction(24993, 136192),
            lambda variant: swimming(variant, 3),
            "differs: consistent Ubar = (3/16) eps/L^2, so (3/16)/eps^2 here (docs/physics.md 2)",
        ),
        (
            f"Ubar L^2 / eps (sinusoid, at eps = {SWIM_EPS:g}, L = {SWIM_L:g})",
            None,
            lambda variant: swimming(variant, 1),
            "consistent leading order 3/16; paper's is (24993/136192) eps^2 at this eps",
        ),
    ]
    table = []
    for name, printed, read_off, verdict in rows:
        values = {variant: read_off(variant) for variant in VARIANTS}
        reproduced = (
            printed is not None
            and values["paper"] is not None
            and abs(values["paper"] - float(printed)) <= REPRODUCED * abs(float(printed))
        )
        table.append(
            dict(
                quantity=name,
                printed=None if printed is None else float(printed),
                printed_exact=None if printed is None else str(printed),
                **values,
                reproduced=reproduced,
                independent=name not in READ_BACK,
                verdict=verdict,
            )
        )
    return table


def full_order_section(quick: bool = False) -> tuple[list[str], dict]:
    """The verdict of the full-order table (``elastoswim.full_order``): markdown lines and their data;
    ``quick``: every other eps (each model value is a call of its own)."""
    from .calibration import FIT_MIN_L, cross_validation, interior
    from .comparison import EPS as TABLE_EPS
    from .comparison import compare
    from .full_order import load_table

    table = load_table()
    comparison = compare(table, eps=TABLE_EPS[1::2] if quick else TABLE_EPS)
    order = np.argsort(comparison.L)
    lines = [
        "## The full-order solution judges the variants",
        "",
        "Coupled finite-element solves of the whole quasi-static problem (`elastoswim.reference`,",
        f"docs/reference.md; stored in `elastoswim/reference/table.json`, resolution {table.meta['resolution']},",
        f"{table.meta['seconds'] / 3600:.1f} h to regenerate with `make reference`), against both variants at fixed L",
        "(method `quadrature`, small stroke, force actuation). In parentheses: beside the full solution its",
        "absolute error bar, beside each model its relative error against the full solution. Cells beyond the",
        "largest load the table solved at that L are left out.",
        "",
        "| L | eps | Ubar full (error) | consistent | consistent closed | paper | calibrated, this L left out |",
        "|---|---|---|---|---|---|---|",
    ]
    _, left_out = cross_validation(eps=comparison.eps, table=table)
    inside = interior(table.L)
    for i in order:
        for j, e in enumerate(comparison.eps):
            full, error = comparison.full[i, j], comparison.error[i, j]
            if not np.isfinite(full):
                continue
            cells = [
                f"{comparison.models[key][i, j]:.4g} ({comparison.models[key][i, j] / full - 1:+.1e})"
                for key in (("consistent", "quadrature"), ("consistent", "closed"), ("paper", "quadrature"))
            ]
            cells.append(f"{left_out[i, j]:+.1e}" if np.isfinite(left_out[i, j]) else "not fitted")
            lines.append(
                f"| {comparison.L[i]:g} | {e:g} | {full:.5g} ({error:.1e}) | " + " | ".join(cells) + " |"
            )
    verdict = {}
    for variant in ("consistent", "paper"):
        for tolerance in (0.01, 0.1):
            within = comparison.within(variant, tolerance) & np.isfinite(comparison.full)
            verdict[f"{variant} within {tolerance:.0%}"] = [
                (float(comparison.L[i]), float(comparison.eps[j]))
                for i, j in zip(*np.nonzero(within), strict=True)
            ]
    finite = np.isfinite(comparison.full)
    consistent = np.abs(comparison.relative("consistent"))[finite]
    paper = np.abs(comparison.relative("paper"))[finite]
    lines += [
        "",
        f"**Verdict.** The full solution swims at O(eps/L^2), towards the elastic sphere: variant `consistent` is off by "
        f"{consistent.min():.1e} to {consistent.max():.1e}, variant `paper` by {paper.min():.2f} to {paper.max():.2f} "
        "(its O(eps^3/L^2) law misses the leading order). Variant `calibrated` (the consistent model with the "
        "powers of 1/L it does not derive fitted to this table, `elastoswim.calibrated`), fitted without the L "
        f"it is judged at, is off by at most {np.nanmax(np.abs(left_out[inside])):.1e} "
        f"at the interior separations of its fitted range (L >= {FIT_MIN_L:g}; at the ends it extrapolates). "
        "Where each asymptotic variant "
        "is within 1 % and 10 % of the full solution (its error bar counted against it), as (L, eps):",
        "",
    ]
    for name, cells in verdict.items():
        lines.append(f"- {name}: " + (", ".join(f"({L:g}, {e:g})" for L, e in cells) if cells else "nowhere"))
    parts = table.odd_parts()
    model = {n: swimming_coefficients(SwimmerConfig(variant="consistent"), n) for n in (1, 3)}

    def model_l2(n, L):  # L^2 c_n(L) of the consistent model's velocity tables
        return laurent_sum(model[n], L) * L**2

    lines += [
        "",
        "The odd part of the midpoint velocity in s = eps f, `c1 s + c3 s^3 + c5 s^5`, per L, beside the "
        "consistent model's (`c1` exact through 1/L^6, `c3` through 1/L^2: `L^2 c3 -> a_3 = 82533/161728`; "
        "docs/physics.md section 2.5):",
        "",
        "| L | c1 L^2 full | c1 L^2 consistent | c3 L^2 full | c3 L^2 consistent | largest load solved |",
        "|---|---|---|---|---|---|",
    ]
    for i in order:
        L = parts[i].L
        lines.append(
            f"| {L:g} | {parts[i].coefficients[0] * L**2:.6f} | {model_l2(1, L):.6f} | "
            f"{parts[i].coefficients[1] * L**2:.4f} | {model_l2(3, L):.4f} | {table.reach()[i]:g} |"
        )
    data = dict(
        L=comparison.L.tolist(),
        eps=comparison.eps.tolist(),
        full=comparison.full.tolist(),
        error=comparison.error.tolist(),
        models={f"{v} {m}": comparison.models[(v, m)].tolist() for v, m in comparison.models},
        verdict=verdict,
        c1L2=[p.coefficients[0] * p.L**2 for p in parts],
        c3L2=[p.coefficients[1] * p.L**2 for p in parts],
    )
    return lines, data


def _json_number(value):
    return None if value != value else float(value)  # NaN (not reached) as null


def _fmt(value, exact=None) -> str:
    if value is None:
        return "-"
    return f"{exact} = {value:.6g}" if exact else f"{value:.6g}"


def _caption(script: Path | None, name: str) -> str:
    """The first paragraph of the script's docstring, on one line (a first line may end mid-sentence)."""
    doc = ast.get_docstring(ast.parse(script.read_text())) if script is not None and script.exists() else None
    return " ".join(doc.strip().split("\n\n")[0].split()) if doc else name


def write_report(out: Path, timings: dict, quick: bool, scripts: dict[str, Path]) -> Path:
    """``out/report.md`` and ``out/report.json``: the table and every figure in ``out`` with its caption
    (the first docstring paragraph of the script that drew it, ``scripts[stem]``)."""
    table = paper_table()
    figures = sorted(p.name for p in out.glob("*.png"))
    lines = [
        "# elastoswim: the paper's results, reproduced and corrected",
        "",
        "Variant `paper` is the published model (printed slips mended); variant `consistent` is the corrected",
        "model (docs/physics.md). Each library value is read off its functions by a route independent of the",
        "stored coefficient (elastoswim/report.py), except where marked *(the stored coefficient, read back)*:",
        "there variant `paper` uses the printed number as given, so agreement checks only its transcription.",
        f"*(reproduced)* marks agreement with the printed number to {REPRODUCED:.0e} by an independent route.",
        "",
        "| quantity | printed in the paper | library, paper | library, consistent | verdict |",
        "|---|---|---|---|---|",
    ]
    for row in table:
        mark = " (reproduced)" if row["reproduced"] else ""
        if row["reproduced"] and not row["independent"]:  # agreement by construction: say so
            mark = " (the stored coefficient, read back)"
        lines.append(
            f"| {row['quantity']} | {_fmt(row['printed'], row['printed_exact'])} | {_fmt(row['paper'])}{mark} | "
            f"{_fmt(row['consistent'])} | {row['verdict']} |"
        )
    full_lines, full_data = full_order_section(quick)
    lines += ["", *full_lines, "", "## Figures", ""]
    for name in figures:
        lines += [f"### {_caption(scripts.get(Path(name).stem), name)}", "", f"![{name}]({name})", ""]
    total = sum(timings.values())
    lines += [
        "",
        f"Generated in {total:.1f} s{' (quick mode)' if quick else ''}: "
        + ", ".join(f"{name} {seconds:.0f} s" for name, seconds in timings.items())
        + ".",
    ]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    (out / "report.json").write_text(
        json.dumps(
            {"table": table, "full_order": full_data, "figures": figures, "timings": timings},
            indent=1,
            default=_json_number,
        )
    )
    return out / "report.md"
