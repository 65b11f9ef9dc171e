"""Mean velocity of the two variants against eps and L: the paper's eps^3/L^2 and the consistent eps/L^2.

Lines: closed forms (paper ``24993/136192 eps^3/L^2``; consistent ``(3/16) eps/L^2``, B deformed by A's
strain); points: the ODE over one cycle (finite stroke, force actuation), nu = 20.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import NullFormatter

import elastoswim as es

from ._common import mean_velocity_batch, parse_args, run_as_program, save

NU = 20.0
STYLE = {"paper": "C3", "consistent": "C0"}


def batch(method, variant, eps, L):
    return mean_velocity_batch(method, eps, L, NU, es.SwimmerConfig(variant=variant))


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    n = 4 if args.quick else 10
    eps, Ls = np.geomspace(0.005, 0.2, n), np.geomspace(6.0, 80.0, n)
    fine_eps, fine_L = np.geomspace(0.005, 0.2, 60), np.geomspace(6.0, 80.0, 60)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for variant, colour in STYLE.items():
        for ax, x, e, l, fx, fe, fl in [
            (axes[0], eps, eps, np.full(n, 10.0), fine_eps, fine_eps, np.full(60, 10.0)),
            (axes[1], Ls, np.full(n, 0.05), Ls, fine_L, np.full(60, 0.05), fine_L),
        ]:
            ax.loglog(fx, batch("closed", variant, fe, fl), color=colour, label=f"{variant}: closed form")
            ax.loglog(x, batch("ode", variant, e, l), "o", color=colour, ms=4, label=f"{variant}: ODE")
    for ax, label, title in [(axes[0], r"$\epsilon$", "$L = 10$"), (axes[1], "$L$", r"$\epsilon = 0.05$")]:
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(label)
        ax.set_ylabel(r"$\bar U$ (towards the elastic sphere)")
        ax.set_title(title)
        ax.legend(fontsize=8)
    fig.suptitle(r"paper $\frac{24993}{136192}\epsilon^3/L^2$ against consistent $\frac{3}{16}\epsilon/L^2$")
    save(fig, args.out / "variants.png")


if __name__ == "__main__":
    run_as_program(main)
