"""Design the forcing with optax: from the sinusoid to the best bounded stroke, both variants.

Fourier forcing with K = 16 harmonics (odd ones only, so <f^3> = 0), |f| <= 1, eps = 0.1, L = 10, nu = 10.
Panels: initial and optimised f(t); the stroke L(t) of one ODE cycle; Ubar against the optimiser's step.
``--quick``: variant "paper" only, 50 steps.
"""

from __future__ import annotations

import jax.numpy as jnp
import matplotlib.pyplot as plt
import numpy as np

import elastoswim as es

from ._common import parse_args, run_as_program, save

EPS, L, NU, K = 0.1, 10.0, 10.0, 16
COLOURS = {"paper": "C3", "consistent": "C0"}


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    steps = 50 if args.quick else 1000
    variants = list(COLOURS)[:1] if args.quick else list(COLOURS)  # --quick: each variant compiles anew
    start = es.SwimmerParams(EPS, L, es.Fourier.from_sinusoid(NU, K))
    t = jnp.linspace(0.0, float(start.forcing.period), 400)
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    axes[0].plot(t, start.forcing(t), color="0.5", ls="--", label="sinusoid (start)")
    for variant in variants:
        colour = COLOURS[variant]
        config = es.SwimmerConfig(variant=variant)
        result = es.optimise_forcing(start, config=config, steps=steps, odd_harmonics_only=True)
        u0 = float(es.mean_velocity(start, "closed", config))
        gain = float(es.mean_velocity(result.params, "closed", config)) / u0
        print(f"{variant}: Ubar x {gain:.3f} of the sinusoid's (converged: {bool(result.converged)})")
        axes[0].plot(t, result.params.forcing(t), color=colour, label=f"{variant}: optimised")
        trajectory = es.simulate(result.params, config.replace(saves_per_cycle=128))
        axes[1].plot(trajectory.ts, trajectory.separation, color=colour, label=variant)
        axes[2].plot(
            np.arange(1, steps + 1),
            np.asarray(result.history["objective"]) / u0,
            color=colour,
            label=f"{variant} (bound {'8/3' if variant == 'paper' else '2'})",
        )
    sinusoid = es.simulate(start, es.SwimmerConfig(saves_per_cycle=128))
    axes[1].plot(sinusoid.ts, sinusoid.separation, color="0.5", ls="--", label="sinusoid")
    axes[0].set(xlabel="t", ylabel="f(t)", title="forcing")
    axes[1].set(xlabel="t", ylabel="L(t)", title="stroke (ODE, one cycle)")
    axes[2].set(xlabel="optimiser step", ylabel=r"$\bar U / \bar U_{\sin}$", title="convergence")
    for ax in axes:
        ax.legend(fontsize=7)
    save(fig, args.out / "forcing_design.png")


if __name__ == "__main__":
    run_as_program(main)
