"""Mean swimming velocity Ubar against eps and against L (variant "paper"), log axes.

Lines: the closed form ``24993/136192 eps^3/L^2``; points: the ODE over one cycle (finite stroke,
L(t) varying) and the fixed-L quadrature of the full first-reflection fields.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import NullFormatter

from ._common import mean_velocity_batch, parse_args, run_as_program, save

NU = 10.0


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    n = 5 if args.quick else 12
    eps = np.geomspace(0.01, 0.3, n)
    Ls = np.geomspace(5.0, 80.0, n)
    fine_eps, fine_L = np.geomspace(0.01, 0.3, 100), np.geomspace(5.0, 80.0, 100)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    panels = [
        (axes[0], eps, np.full(n, 10.0), fine_eps, np.full(100, 10.0), eps, r"$\epsilon$", r"$L = 10$"),
        (axes[1], np.full(n, 0.1), Ls, np.full(100, 0.1), fine_L, Ls, r"$L$", r"$\epsilon = 0.1$"),
    ]
    for ax, e, l, fe, fl, x, label, fixed in panels:
        ax.loglog(
            fe if label == r"$\epsilon$" else fl,
            mean_velocity_batch("closed", fe, fl, NU),
            "-",
            color="C3",
            label=r"closed form $\frac{24993}{136192}\epsilon^3/L^2$",
        )
        ax.loglog(
            x,
            mean_velocity_batch("quadrature", e, l, NU),
            "s",
            mfc="none",
            color="C0",
            label="quadrature, full fields",
        )
        ax.loglog(
            x, mean_velocity_batch("ode", e, l, NU), "o", color="k", ms=4, label=rf"ODE, $\nu = {NU:g}$"
        )
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(label)
        ax.set_ylabel(r"$\bar U$")
        ax.set_title(fixed)
        ax.legend(fontsize=8)
    fig.suptitle("paper's swimmer: mean velocity, towards the elastic sphere")
    save(fig, args.out / "mean_velocity_scaling.png")


if __name__ == "__main__":
    run_as_program(main)
