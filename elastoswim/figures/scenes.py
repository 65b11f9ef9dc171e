"""Three-sphere scenes: a passive spring arm against frequency, what one elastic sphere adds, and the best
stroke at a fixed power.

Left: one active arm ``l + d cos(nu t)`` and one passive spring (relaxation time tau), Ubar against
``nu tau`` (points: the scene's ODE at two separations l) beside Montino & DeSimone's leading-order law
``(a/12) [2/l^2 - 1/(4 l^2)] d^2 nu (nu tau)/(1 + (nu tau)^2)`` (line), both divided by the law's peak.
Right: what an elastic sphere (variant "consistent", at the rear or in the middle) adds to three spheres
with arms ``10 + cos(nu t + phi_i)`` and ``12 + cos(nu t + phi_i)``, against eps: in phase (a reciprocal
stroke: the rigid spheres do not move, the elastic scene swims at O(eps)) and a quarter period apart
(the elastic sphere changes Golestanian's Ubar at O(eps)); dotted: slope 1 (docs/physics.md section 5).
Third: three rigid spheres, equal arms ``l + d cos(nu t + phi_i)`` scaled to one mean power
(``stroke_at_power``), Ubar against the phase lag, divided by its value at a quarter period (points: the
scene's quadrature at l = 20 and 80), beside the leading-order law ``2 sin(phi)/(2 + cos(phi))`` (line):
the best stroke is two thirds of a period (dashed), less ``(sqrt(3)/4)/l``. ``--quick`` (a smoke test):
one separation, 4 cycles (the transient not yet gone), the elastic sphere at the rear only, fewer points.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import matplotlib.pyplot as plt
import numpy as np

import elastoswim as es

from ._common import parse_args, run_as_program, save


def spring_panel(ax, quick: bool) -> None:
    nu = 10.0  # tau <= 1: the start's transient dies within the cycles (--quick: mostly, a smoke test)
    config = es.SwimmerConfig(variant="consistent", cycles=4 if quick else 16)
    scene = es.Scene(("rigid",) * 3, ("length", "spring"), config)
    omega_tau = np.geomspace(0.1, 10.0, 4 if quick else 13)
    for l, marker in ((20.0, "o"),) if quick else ((20.0, "o"), (80.0, "s")):
        d = 0.01 * l
        law = (2 / l**2 - 1 / (2 * l) ** 2) / 12 * d**2 * nu

        def ubar(wt, l=l, d=d):
            passive = -(d / 2) * wt / (1 + wt**2) * wt  # Re of the lag's complex amplitude at t = 0
            drives = [es.arm_stroke(nu, d), es.Spring(2 * nu / (3 * wt), l)]
            return es.scene_mean_velocity(es.SceneParams(0.0, jnp.stack([l + d, l + passive]), drives), scene)

        got = jax.vmap(ubar)(jnp.asarray(omega_tau))
        ax.semilogx(omega_tau, np.asarray(got) / (law / 2), marker, ms=5, label=f"scene, l = {l:g}")
    fine = np.geomspace(0.1, 10.0, 200)
    ax.semilogx(fine, 2 * fine / (1 + fine**2), "k-", lw=1, label="Montino & DeSimone (leading order)")
    ax.set_xlabel(r"$\nu\tau$")
    ax.set_ylabel(r"$\bar U$ / its peak")
    ax.set_title("passive spring arm")
    ax.legend(fontsize=8)


def _three_sphere(eps, phases, scene, nu=1.0):
    """Ubar of arms ``10 + cos(nu t + phi_1)``, ``12 + cos(nu t + phi_2)``."""
    lengths = jnp.stack([base + jnp.cos(phi) for base, phi in zip((10.0, 12.0), phases, strict=True)])
    drives = [es.arm_stroke(nu, 1.0, phi) for phi in phases]
    return es.scene_mean_velocity(es.SceneParams(eps, lengths, drives), scene)


def elastic_panel(ax, quick: bool) -> None:
    eps = jnp.asarray(np.geomspace(0.01, 0.1, 2 if quick else 5))
    placements = ((("elastic", "rigid", "rigid"), "C0"), (("rigid", "elastic", "rigid"), "C3"))
    model = es.SwimmerConfig(variant="consistent", sliding=False)
    rigid = es.Scene(("rigid",) * 3, ("length", "length"), model)
    strokes = (((0.0, 0.0), "-o", "in phase"), ((np.pi / 2, 0.0), "--s", "quarter period"))
    baseline = {phases: _three_sphere(0.0, phases, rigid) for phases, _, _ in strokes}  # no eps in it
    for spheres, colour in placements[:1] if quick else placements:  # --quick: each scene compiles anew
        scene = es.Scene(spheres, ("length", "length"), model)
        where = "rear" if scene.elastic == (0,) else "middle"
        for phases, style, name in strokes:
            elastic = jax.vmap(lambda e, phases=phases, scene=scene: _three_sphere(e, phases, scene))(eps)
            added = np.abs(np.asarray(elastic - baseline[phases]))
            ax.loglog(eps, added, style, color=colour, ms=4, label=f"{where} elastic, {name}")
    ax.loglog(eps, 1e-4 * eps / eps[0], "k:", lw=1, label="slope 1")
    ax.set_xlabel(r"$\varepsilon$")
    ax.set_ylabel(r"$|\bar U - \bar U_{\rm rigid}|$")
    ax.set_title("what one elastic sphere adds")
    ax.legend(fontsize=7)


def power_panel(ax, quick: bool) -> None:
    scene = es.Scene(("rigid",) * 3, ("length", "length"), es.SwimmerConfig(variant="consistent"))
    lags = np.linspace(0.2, np.pi - 0.2, 5 if quick else 25)
    for l, marker in ((20.0, "o"),) if quick else ((20.0, "o"), (80.0, "s")):

        def ubar(lag, l=l):
            def stroke(r):
                lengths = jnp.stack([l + r * jnp.cos(lag), l + r])
                return es.SceneParams(0.0, lengths, [es.arm_stroke(1.0, r, lag), es.arm_stroke(1.0, r)])

            return es.stroke_at_power(stroke, scene, 0.5, "quadrature")[1].velocity

        got = np.asarray(jax.vmap(ubar)(jnp.asarray([*lags, np.pi / 2])))
        ax.plot(lags, got[:-1] / got[-1], marker, ms=4, label=f"scene, l = {l:g}")
    fine = np.linspace(0.05, np.pi - 0.05, 200)
    ax.plot(fine, 2 * np.sin(fine) / (2 + np.cos(fine)), "k-", lw=1, label="leading order")
    ax.axvline(2 * np.pi / 3, color="k", ls="--", lw=0.8)
    ax.set_xlabel(r"phase lag $\phi_1 - \phi_2$")
    ax.set_ylabel(r"$\bar U$ at fixed power / at $\pi/2$")
    ax.set_title("best stroke at a fixed power: 2\u03c0/3")
    ax.legend(fontsize=8)


def main(argv=None) -> None:
    args = parse_args(" ".join(__doc__.split("\n\n")[0].split()), argv)  # the first line ends mid-sentence
    fig, (left, right, third) = plt.subplots(1, 3, figsize=(16, 4.2))
    spring_panel(left, args.quick)
    elastic_panel(right, args.quick)
    power_panel(third, args.quick)
    fig.tight_layout()
    save(fig, args.out / "scenes.png")


if __name__ == "__main__":
    run_as_program(main)
