"""Where each method fails: first reflection near contact, closed form and stroke quadrature over (L, nu), the eps-expansion, long and fast ODE runs.

(a) The first reflection (Rotne-Prager on the axis) against the exact two-sphere mobilities (Stimson &
Jeffery 1926; Maude 1961 / Brenner 1961): the model warns below L = 4.8, where the error passes 1 %.
(b), (c) The relative error of the closed form and of the "stroke" quadrature against the ODE over
(L, nu), variant "paper", eps = 0.1; white below the black line: the stroke reaches contact (an error
is raised); grey line: the first-reflection warning. (d) B's mobility ``U/f = 1 + U_2 (eps f)^2``: it changes sign at
``eps f = sqrt(-1/U_2)``; shaded where the expansion warning fires. (e) The ODE's numerical error over
many cycles and (f) at high frequency, for explicit solvers at several rtol, against the exact
length-actuated mean velocity (the "stroke" quadrature is that model's exact cycle mean). (g), (h) Each
variant against the full-order finite-element solution over (L, eps) at fixed L: where it is off by
more than 1 % and 10 % (``elastoswim.full_order``; blank beyond the table's reach).
"""

from __future__ import annotations

import warnings

import jax.numpy as jnp
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import NullFormatter

import elastoswim as es
from elastoswim import rigid_pair as ts
from elastoswim._validate import EXPANSION_WARN
from elastoswim.constants import VARIANTS

from ._common import label_log_axis, mean_velocity_batch, parse_args, run_as_program, save

EPS = 0.1


def reflection_panel(ax) -> None:
    L = 2.0 + np.geomspace(2e-3, 60.0, 200)
    approach = np.abs(np.asarray(ts.first_reflection_error(jnp.asarray(L), terms=2000)))
    equal = np.abs(
        np.asarray(
            ts.first_reflection_equal_velocity(jnp.asarray(L))
            * ts.equal_velocity_drag(jnp.asarray(L), terms=2000)
        )
        - 1
    )
    ax.loglog(L - 2, approach, "-", color="C0", label="approach (the swimmer's stroke)")
    ax.loglog(L - 2, equal, "-", color="C1", label="equal velocities (its drift)")
    ax.loglog(L - 2, 15 / (4 * L**4), "--", color="0.4", label=r"$15/(4L^4)$ (Jeffrey & Onishi)")
    ax.axhline(ts.REFLECTION_WARN, color="0.6", lw=0.8)
    ax.axvline(ts.REFLECTION_LIMIT - 2, color="0.6", lw=0.8)
    ax.text(ts.REFLECTION_LIMIT - 2, 2e-6, f" warns: L < {ts.REFLECTION_LIMIT:.1f}", fontsize=7)
    ax.set_xlabel("gap $L - 2$")
    ax.set_ylabel("relative error of the first reflection")
    ax.set_title("(a) first reflection vs exact two-sphere mobility", fontsize=9)
    ax.legend(fontsize=7)


def error_map(ax, fig, Ls, nus, method, reference, feasible, title) -> None:
    values = np.full(feasible.shape, np.nan)
    L_grid, nu_grid = np.meshgrid(Ls, nus, indexing="ij")
    values[feasible] = mean_velocity_batch(method, EPS, L_grid[feasible], nu_grid[feasible])
    error = np.log10(np.maximum(np.abs(values / reference - 1), 1e-16))
    mesh = ax.pcolormesh(Ls, nus, error.T, cmap="viridis", vmin=-8, vmax=0, shading="nearest")
    ax.contour(Ls, nus, error.T, levels=[-3, -2], colors="w", linewidths=0.8)
    contact = np.geomspace(nus[0], nus[-1], 100)
    ax.plot(
        es.params.CONTACT + 4 / contact, contact, "k-", lw=1.2, label="contact: $L = 2 + 4/\\nu$ (raises)"
    )
    ax.axvline(ts.REFLECTION_LIMIT, color="0.7", lw=1, label="first reflection off > 1 % (warns)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(Ls[0], Ls[-1])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks([3, 5, 10, 20, 50], ["3", "5", "10", "20", "50"])
    ax.legend(fontsize=7, loc="upper right")
    ax.set_xlabel("$L$")
    ax.set_ylabel(r"$\nu$")
    ax.set_title(title, fontsize=9)
    fig.colorbar(mesh, ax=ax, label=r"$\log_{10}$ |relative error| (white: 1e-3, 1e-2)")


def expansion_panel(ax) -> None:
    x = np.linspace(0.0, 4.5, 300)  # eps |f|
    for variant, colour in (("paper", "C3"), ("consistent", "C0")):
        u2 = float(VARIANTS[variant].velocity2)
        ax.plot(x, 1 + u2 * x**2, color=colour, label=rf"{variant}: $U_2 = {VARIANTS[variant].velocity2}$")
        ax.axvline((-1 / u2) ** 0.5, color=colour, ls=":", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.axvspan(
        EXPANSION_WARN ** (1 / 4),
        x[-1],
        color="0.9",
        zorder=0,
        label=rf"warns: $(\epsilon f)^4 > {EXPANSION_WARN:g}$ (order 3)",
    )
    ax.set_xlabel(r"$\epsilon |f|$")
    ax.set_ylabel("B's mobility $U_B / f_B$")
    ax.set_title("(d) the eps-expansion: B's mobility changes sign", fontsize=9)
    ax.legend(fontsize=7)


def ode_panels(ax_cycles, ax_nu, quick: bool) -> None:
    length = es.SwimmerConfig(variant="paper", actuation="length")
    exact = length.replace(quadrature_points=256)
    cycles = [1, 2] if quick else [1, 2, 4, 8, 16, 32, 64]  # each count compiles anew
    nus = np.geomspace(1.0, 1e3, 3 if quick else 10)
    settings = (
        [("tsit5", 1e-6)]
        if quick
        else [("tsit5", 1e-6), ("tsit5", 1e-8), ("tsit5", 1e-10), ("dopri5", 1e-8), ("dopri8", 1e-8)]
    )
    p = es.SwimmerParams(EPS, 10.0, es.Sinusoid(10.0))
    colours = ["C1", "C2", "C4", "C3", "C0"] if not quick else ["C1"]  # one per setting, kept across modes
    for (solver, rtol), colour in zip(settings, colours, strict=True):
        config = length.replace(solver=solver, rtol=rtol, atol=rtol * 1e-3, max_steps=1_000_000)
        errors = [
            abs(
                float(es.mean_velocity(p, "ode", config.replace(cycles=n) if n > 1 else config))
                / float(es.mean_velocity(p, "stroke", exact))
                - 1
            )
            for n in cycles
        ]
        ax_cycles.loglog(
            cycles, np.maximum(errors, 1e-16), "o-", color=colour, ms=3, label=f"{solver}, rtol {rtol:g}"
        )
        errors = []
        for nu in nus:  # one compiled program per configuration, reused for every nu
            q = es.SwimmerParams(EPS, 10.0, es.Sinusoid(nu))
            errors.append(
                abs(
                    float(es.mean_velocity(q, "ode", config)) / float(es.mean_velocity(q, "stroke", exact))
                    - 1
                )
            )
        ax_nu.loglog(
            nus, np.maximum(errors, 1e-16), "o-", color=colour, ms=3, label=f"{solver}, rtol {rtol:g}"
        )
    label_log_axis(ax_cycles.xaxis, cycles)
    ax_cycles.set_xlabel("cycles integrated")
    ax_cycles.set_ylabel("relative error of Ubar")
    ax_cycles.set_title(r"(e) long runs: $L = 10$, $\nu = 10$, length actuation", fontsize=9)
    ax_cycles.legend(fontsize=7)
    ax_nu.set_xlabel(r"$\nu$")
    ax_nu.set_ylabel("relative error of Ubar")
    ax_nu.set_title("(f) high frequency (stroke 4/nu), one cycle", fontsize=9)
    ax_nu.legend(fontsize=7)


def full_order_panels(axes, quick: bool) -> None:
    """(g), (h): |model / full - 1| of each variant over the stored table's (L, eps), with 1 % and 10 % lines."""
    from matplotlib.colors import LogNorm

    from elastoswim.comparison import EPS as TABLE_EPS
    from elastoswim.comparison import compare

    comparison = compare(eps=TABLE_EPS[1::2] if quick else TABLE_EPS)  # each model value is a separate call
    order = np.argsort(comparison.L)
    L, eps = comparison.L[order], comparison.eps
    for ax, variant, label in zip(axes, VARIANTS, "gh", strict=True):
        error = (np.abs(comparison.relative(variant)) + comparison.error / np.abs(comparison.full))[order]
        mesh = ax.pcolormesh(
            L, eps, np.ma.masked_invalid(error).T, norm=LogNorm(1e-4, 1.0), shading="nearest", cmap="magma_r"
        )
        if np.isfinite(error).sum() > 3:
            lines = ax.contour(L, eps, np.ma.masked_invalid(error).T, levels=[0.01, 0.1], colors=["w", "k"])
            ax.clabel(lines, fmt={0.01: "1 %", 0.1: "10 %"}, fontsize=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        label_log_axis(ax.xaxis)
        ax.set_xlabel("L")
        ax.set_ylabel(r"$\epsilon$")
        ax.set_title(f"({label}) variant {variant} against the full solution", fontsize=9)
        plt.colorbar(mesh, ax=ax, label="|model / full - 1| (+ the full solution's error bar)")


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    n = 6 if args.quick else 24
    Ls, nus = np.geomspace(3.0, 60.0, n), np.geomspace(0.5, 50.0, n)
    L_grid, nu_grid = np.meshgrid(Ls, nus, indexing="ij")
    # The leading-order stroke of the sinusoid reaches L - 4/nu; the library refuses contact there.
    feasible = L_grid - 4 / nu_grid > es.params.CONTACT + 0.05
    reference = np.full(feasible.shape, np.nan)
    config = es.SwimmerConfig(variant="paper", solver="dopri8", rtol=1e-12, atol=1e-15)
    reference[feasible] = mean_velocity_batch("ode", EPS, L_grid[feasible], nu_grid[feasible], config)

    fig, axes = plt.subplots(3, 3, figsize=(16, 13.5))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", es.ExpansionWarning)
        reflection_panel(axes[0, 0])
        error_map(
            axes[0, 1],
            fig,
            Ls,
            nus,
            "closed",
            reference,
            feasible,
            r"(b) closed form vs ODE (paper, $\epsilon = 0.1$); white: contact",
        )
        error_map(axes[0, 2], fig, Ls, nus, "stroke", reference, feasible, "(c) stroke quadrature vs ODE")
        expansion_panel(axes[1, 0])
        ode_panels(axes[1, 1], axes[1, 2], args.quick)
        full_order_panels(axes[2, :2], args.quick)
    axes[2, 2].axis("off")
    fig.suptitle("Where each method fails (every failure region raises an error or a warning)")
    fig.tight_layout()
    save(fig, args.out / "failure_map.png")


if __name__ == "__main__":
    run_as_program(main)
