"""Trajectories of the paper's swimmer: z_A, z_B and L(t) over a few cycles, and the drift they hide.

eps = 0.1, L = 10, nu = 2 (a visible stroke). The drift of the midpoint, ~1e-6 per cycle, is invisible
beside the stroke; the lower panel shows it directly against the closed-form ``Ubar t``.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

import elastoswim as es

from ._common import parse_args, run_as_program, save

EPS, L, NU = 0.1, 10.0, 2.0


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    cycles = 2 if args.quick else 8
    params = es.SwimmerParams(EPS, L, es.Sinusoid(NU))
    config = es.SwimmerConfig(variant="paper", cycles=cycles, saves_per_cycle=64)
    tr = es.simulate(params, config)
    t = np.asarray(tr.ts)
    midpoint = (np.asarray(tr.z_a) + np.asarray(tr.z_b)) / 2 - L / 2
    closed = float(es.mean_velocity(params, "closed", config))
    ode = float(es.mean_velocity(params, "ode", config))

    fig, axes = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    axes[0].plot(t, tr.z_a, label="$z_A$ (rigid)")
    axes[0].plot(t, np.asarray(tr.z_b) - L, label="$z_B - L$ (elastic)")
    axes[0].set_ylabel("position")
    axes[0].legend(fontsize=8)
    axes[1].plot(t, tr.separation, color="C2")
    axes[1].set_ylabel("separation $L(t)$")
    axes[2].plot(t, midpoint, color="k", label="midpoint displacement (ODE)")
    axes[2].plot(t, closed * t, "--", color="C3", label=rf"closed form $\bar U t$, $\bar U$ = {closed:.3e}")
    axes[2].plot(
        t[::64], midpoint[::64], "o", color="k", ms=4, label=rf"end of each cycle: ODE $\bar U$ = {ode:.3e}"
    )
    axes[2].set_ylabel("midpoint drift")
    axes[2].set_xlabel(r"time $t$ ($R_0/U_{ch}$)")
    axes[2].legend(fontsize=8)
    fig.suptitle(rf"paper's swimmer, $\epsilon = {EPS}$, $L = {L:g}$, $f = \sin({NU:g} t)$")
    save(fig, args.out / "trajectories.png")


if __name__ == "__main__":
    run_as_program(main)
