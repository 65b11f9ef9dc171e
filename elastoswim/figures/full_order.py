"""The full-order FEM solution judges both variants: it swims like eps/L^2 (consistent), not eps^3/L^2 (paper).

Left: ``Ubar L^2 / eps`` at fixed L for ``f = sin`` (small stroke, quasi-static): the stored table of coupled
finite-element solves (``elastoswim/reference/table.json``, ``make reference``; points with error bars)
over variant "consistent" (lines: method "quadrature", the full first-reflection fields; dashed: its
closed form 3/16). Middle: ``Ubar L^2 / eps^3`` against eps: the full solution against variant "paper",
whose ``24993/136192`` misses the O(eps) term (the gap grows as 1/eps^2). Right: each model's relative
error against the full solution, with the 1 % and 10 % lines. The table is stored, so ``--quick`` only
thins the eps drawn.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from elastoswim.comparison import EPS, compare

from ._common import label_log_axis, parse_args, run_as_program, save

STYLE = {"consistent": "C0", "paper": "C3"}


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    eps = EPS[1::2] if args.quick else EPS
    comparison = compare(eps=eps)
    L = comparison.L
    order = np.argsort(L)
    fig, (left, middle, right) = plt.subplots(1, 3, figsize=(15, 4.4))
    colours = plt.cm.viridis(np.linspace(0.1, 0.85, len(comparison.eps)))
    for j, (e, colour) in enumerate(zip(comparison.eps, colours, strict=True)):
        full, error = comparison.full[order, j], comparison.error[order, j]
        if not np.isfinite(full).any():  # beyond every L's largest load: no points to label
            continue
        left.errorbar(
            L[order],
            full * L[order] ** 2 / e,
            yerr=error * L[order] ** 2 / e,
            fmt="o",
            color=colour,
            ms=4,
            capsize=2,
            label=rf"full solution, $\epsilon$ = {e:g}",
        )
        left.plot(
            L[order],
            comparison.models[("consistent", "quadrature")][order, j] * L[order] ** 2 / e,
            "-",
            color=colour,
            lw=1,
        )
        for variant, colour_v in STYLE.items():
            for method, style in (("quadrature", "-o"), ("closed", "--")):
                right.semilogx(
                    L[order],
                    np.abs(comparison.relative(variant, method)[order, j]),
                    style,
                    ms=3,
                    color=colour_v,
                    alpha=0.35 + 0.65 * j / max(len(comparison.eps) - 1, 1),
                    label=f"{variant}: {method}" if j == len(comparison.eps) - 1 else None,
                )
    left.axhline(3 / 16, color="k", ls="--", lw=0.8, label="consistent, closed: 3/16")
    left.set_xscale("log")
    label_log_axis(left.xaxis)
    left.set_xlabel("L")
    left.set_ylabel(r"$\bar U L^2/\epsilon$")
    left.set_title("full solution (points) and variant consistent (lines)")
    left.legend(fontsize=7)
    # The smallest and largest L only: beyond L ~ 4 the curves coincide to < 1 % and hide each other.
    for i, style in zip(order[[0, -1]], ("o-", "s--"), strict=True):
        finite = np.isfinite(comparison.full[i])
        middle.loglog(
            comparison.eps[finite],
            comparison.full[i, finite] * L[i] ** 2 / comparison.eps[finite] ** 3,
            style,
            ms=4,
            mfc="none",
            label=f"full solution, L = {L[i]:g}",
        )
    middle.axhline(24993 / 136192, color=STYLE["paper"], lw=1.5, label="paper: 24993/136192")
    middle.set_xlabel(r"$\epsilon$")
    middle.set_ylabel(r"$\bar U L^2/\epsilon^3$")
    middle.set_title("against variant paper")
    middle.legend(fontsize=7)
    for level in (0.01, 0.1):
        right.axhline(level, color="grey", lw=0.6, ls=":")
    right.set_yscale("log")
    label_log_axis(right.xaxis)
    right.set_xlabel("L")
    right.set_ylabel("|model / full - 1|")
    right.set_title(r"relative error (darker: larger $\epsilon$)")
    right.legend(fontsize=7)
    save(fig, args.out / "full_order.png")


if __name__ == "__main__":
    run_as_program(main)
