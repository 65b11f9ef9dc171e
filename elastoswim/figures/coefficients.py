"""The swimming coefficients against L: the full solution's c1 L^2 and c3 L^2, the completed expansion and the calibrated variant.

``U_even(f) = f (c1 s + c3 s^3 + ...)``, ``s = eps f``, at fixed L (docs/physics.md section 2.5). Points: the
stored finite-element table's odd-part fits (``elastoswim.full_order``). Lines: variant "consistent", its c1
summed through 1/L^2, 1/L^4, 1/L^5, 1/L^6 (each added power closer), and its c3 (the exact
``a_3 = 82533/161728`` and its partial 1/L^4 term); dashed: variant "calibrated" (``elastoswim.calibrated``).
Right: each curve's distance from the points. The table is stored, so ``--quick`` draws the same.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from elastoswim.constants import SWIM_A3, SWIM_C1
from elastoswim.couplings import laurent_sum, swimming_coefficients
from elastoswim.full_order import load_table
from elastoswim.params import SwimmerConfig

from ._common import label_log_axis, parse_args, run_as_program, save


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    table = load_table()
    parts = sorted(table.odd_parts(), key=lambda part: part.L)
    L_fem = np.array([part.L for part in parts])
    c1_fem = np.array([part.coefficients[0] for part in parts])
    c3_fem = np.array([part.coefficients[1] for part in parts])
    L = np.geomspace(L_fem.min() * 0.9, 40.0, 200)
    consistent = {n: swimming_coefficients(SwimmerConfig(variant="consistent"), n) for n in (1, 3)}
    calibrated = {n: swimming_coefficients(SwimmerConfig(variant="calibrated"), n) for n in (1, 3)}
    fig, (ax1, ax3, err) = plt.subplots(1, 3, figsize=(15, 4.4))
    ax1.plot(L_fem, c1_fem * L_fem**2, "ko", ms=5, label="full solution")
    for top, colour in zip((-2, -4, -5, -6), plt.cm.Blues(np.linspace(0.4, 1.0, 4)), strict=True):
        partial = {m: c for m, c in SWIM_C1.items() if m >= top}
        ax1.plot(
            L, laurent_sum(partial, L) * L**2, color=colour, lw=1.2, label=f"consistent through $L^{{{top}}}$"
        )
        err.loglog(
            L_fem,
            np.abs(laurent_sum(partial, L_fem) / c1_fem - 1),
            "-o",
            ms=3,
            color=colour,
            label=f"c1 through $L^{{{top}}}$",
        )
    ax1.plot(L, laurent_sum(calibrated[1], L) * L**2, "--", color="C1", label="calibrated")
    ax1.set_ylabel(r"$c_1 L^2$")
    ax3.plot(L_fem, c3_fem * L_fem**2, "ko", ms=5, label="full solution")
    ax3.axhline(float(SWIM_A3), color="C0", lw=0.8, ls=":", label=r"$a_3 = 82533/161728$")
    ax3.plot(L, laurent_sum(consistent[3], L) * L**2, color="C0", label="consistent")
    ax3.plot(L, laurent_sum(calibrated[3], L) * L**2, "--", color="C1", label="calibrated")
    ax3.set_ylabel(r"$c_3 L^2$")
    for name, colour, style in (("consistent", "C0", "-s"), ("calibrated", "C1", "--s")):
        model = consistent if name == "consistent" else calibrated
        err.loglog(
            L_fem,
            np.abs(laurent_sum(model[3], L_fem) / c3_fem - 1),
            style,
            ms=3,
            color=colour,
            label=f"c3 {name}",
        )
    err.loglog(
        L_fem,
        np.abs(laurent_sum(calibrated[1], L_fem) / c1_fem - 1),
        "--o",
        ms=3,
        color="C1",
        label="c1 calibrated (in the fit)",
    )
    for ax in (ax1, ax3):
        ax.set_xscale("log")
        ax.set_xlabel("L")
        ax.legend(fontsize=7)
    for ax in (ax1, ax3, err):
        label_log_axis(ax.xaxis)
    err.set_xlabel("L")
    err.set_ylabel("|model / full - 1|")
    err.set_title("distance from the full solution")
    err.legend(fontsize=6, ncol=2)
    ax1.set_title("O(eps) swimming: each order of 1/L")
    ax3.set_title("O(eps^3) swimming")
    save(fig, args.out / "coefficients.png")


if __name__ == "__main__":
    run_as_program(main)
