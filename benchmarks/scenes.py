"""Benchmark: the cost of a scene's cycle mean against N, and the rigid three-sphere swimmer against SciPy.

Run ``python benchmarks/scenes.py`` (``--quick``: fewer sizes and repeats). Prints, measured in one run
(medians over repeats; every compiled program warmed first):

1. the time per cycle mean (ODE, tsit5 at rtol 1e-10, jitted and warm) and the compile time for N = 2, 3,
   4, 8, 16, 32 rigid spheres with every link a prescribed length (the tensions solved at each instant:
   N - 1 unknowns, N (N - 1) ordered pairs), the same by the scene's quadrature (every length prescribed:
   64 points per period, no ODE), and with every link a prescribed force (N = 2 is the swimmer's scene
   of two rigid spheres: the scene engine, not the swimmer's program);
2. the rigid three-sphere swimmer of Golestanian & Ajdari (prescribed arms) against a plain NumPy/SciPy
   implementation of the same model (Rotne-Prager pair mobility ``3/(2d) - 1/d^3``, the tensions by
   ``numpy.linalg.solve``, ``solve_ivp(DOP853)`` at the same tolerance) and against the same integration
   with a peer code's mobilities, pystokes' ``unbounded.Rbm.mobilityTT`` (Rotne-Prager; installed by
   ``pip install "elastoswim[peer]"``, skipped without it; its OpenMP pinned to one thread, as JAX's
   CPU work here is single-threaded): the values and the time of each, side by side.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("JAX_ENABLE_X64", "1")
# pystokes' OpenMP pool at its default size oversubscribes a busy machine (one cycle 570x slower measured
# on 2 loaded cores), which inflates the speed-up printed against it: one thread, set before it loads.
os.environ["OMP_NUM_THREADS"] = "1"

import jax

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import elastoswim as es  # noqa: E402

RTOL = 1e-10
NU, ARM, STROKE = 1.0, 10.0, 1.0


def timed(fn, repeats: int) -> float:
    jax.block_until_ready(fn())  # warm
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        jax.block_until_ready(fn())
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def chain(n: int, link: str):
    """N rigid spheres, every link ``link``, arm i phase-shifted by i pi/2 (a travelling wave)."""
    scene = es.Scene(("rigid",) * n, (link,) * (n - 1), es.SwimmerConfig(variant="consistent", rtol=RTOL))
    phases = np.arange(n - 1) * np.pi / 2
    drives = [es.arm_stroke(NU, STROKE, phi) if link == "length" else es.Sinusoid(NU, 0.05) for phi in phases]
    lengths = ARM + (STROKE * np.cos(phases) if link == "length" else np.zeros(n - 1))
    return scene, es.SceneParams(0.0, lengths, drives)


def rotne_prager(z):
    """(3, 2): the three spheres' velocities per unit tension of each link, the axial Rotne-Prager
    mobility ``3/(2d) - 1/d^3`` in NumPy."""
    d = np.abs(z[:, None] - z[None, :]) + np.eye(3)
    mobility = np.where(np.eye(3) == 1, 1.0, 1.5 / d - 1 / d**3)
    return mobility @ LINKS


# sphere forces per unit tension of each link: sphere i gets +t_i, sphere i + 1 gets -t_i
LINKS = np.array([[1.0, 0.0], [-1.0, 1.0], [0.0, -1.0]])


def pystokes_mobility():
    """``rotne_prager`` by pystokes (``None`` if it is not installed): one mobilityTT call per link, the
    spheres on the z axis, viscosity 1/(6 pi) so that a unit sphere's self-mobility is 1."""
    try:
        import pystokes
    except ImportError:
        return None
    rbm = pystokes.unbounded.Rbm(radius=1.0, particles=3, viscosity=1 / (6 * np.pi))

    def mobility(z):
        r = np.concatenate([np.zeros(6), z])
        columns = []
        for force in LINKS.T:
            v = np.zeros(9)
            rbm.mobilityTT(v, r, np.concatenate([np.zeros(6), force]))
            columns.append(v[6:])
        return np.stack(columns, axis=1)

    return mobility


def scipy_three_sphere(phases, rtol, per_tension=rotne_prager):
    """The same rigid three-sphere model in NumPy/SciPy: Ubar of the centroid over one period, the
    spheres' velocities per unit tension from ``per_tension(z)`` (3, 2)."""

    def velocities(t, lengths):
        velocity_per_tension = per_tension(np.concatenate([[0.0], np.cumsum(lengths)]))
        rates = np.array([-STROKE * NU * np.sin(NU * t + phi) for phi in phases])  # dL_i/dt
        arms = np.diff(velocity_per_tension, axis=0)  # U_{i+1} - U_i per unit tension
        return velocity_per_tension @ np.linalg.solve(arms, rates)

    def rhs(t, state):
        lengths = ARM + STROKE * np.cos(NU * t + np.asarray(phases))
        u = velocities(t, lengths)
        return [np.mean(u)]

    period = 2 * np.pi / NU
    solution = solve_ivp(rhs, (0.0, period), [0.0], method="DOP853", rtol=rtol, atol=rtol * 1e-3)
    return solution.y[0, -1] / period


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    repeats = 3 if args.quick else 10
    sizes = (2, 3, 4, 8) if args.quick else (2, 3, 4, 8, 16, 32)

    print("1. cost of a cycle mean against N (rigid spheres; ms per call, warm; compile s)")
    print(
        f"{'N':>4} {'pairs':>6} {'length links':>14} {'compile':>8} {'quadrature':>11} {'compile':>8} "
        f"{'force links':>13} {'compile':>8}"
    )
    for n in sizes:
        row = []
        for link, method in (("length", "ode"), ("length", "quadrature"), ("force", "ode")):
            scene, params = chain(n, link)
            ubar = jax.jit(lambda p, scene=scene, method=method: es.scene_mean_velocity(p, scene, method))
            start = time.perf_counter()
            jax.block_until_ready(ubar(params))
            compile_s = time.perf_counter() - start
            row += [1e3 * timed(lambda ubar=ubar, params=params: ubar(params), repeats), compile_s]
        print(
            f"{n:>4} {n * (n - 1):>6} "
            + " ".join(
                f"{w:>{k}.3f} {c:>8.2f}" for w, c, k in zip(row[::2], row[1::2], (14, 11, 13), strict=True)
            )
        )

    print(
        "\n2. rigid three-sphere swimmer (arms 10 + cos(t + phi), phases pi/2, 0) against NumPy/SciPy DOP853"
    )
    phases = (np.pi / 2, 0.0)
    scene = es.Scene(("rigid",) * 3, ("length", "length"), es.SwimmerConfig(variant="consistent", rtol=RTOL))
    params = es.SceneParams(
        0.0,
        [ARM + STROKE * np.cos(phi) for phi in phases],
        [es.arm_stroke(NU, STROKE, phi) for phi in phases],
    )
    t_np = timed(lambda: scipy_three_sphere(phases, RTOL), max(repeats // 3, 2))
    u_np = scipy_three_sphere(phases, RTOL)
    print(f"   NumPy/SciPy:            Ubar = {u_np:.12e}, {1e3 * t_np:.3f} ms")
    peer = pystokes_mobility()
    if peer is None:
        print('   pystokes: not installed (pip install "elastoswim[peer]")')
    else:
        t_peer = timed(lambda: scipy_three_sphere(phases, RTOL, peer), max(repeats // 3, 2))
        u_peer = scipy_three_sphere(phases, RTOL, peer)
        print(
            f"   pystokes + SciPy:       Ubar = {u_peer:.12e}, {1e3 * t_peer:.3f} ms: relative difference "
            f"{abs(u_peer / u_np - 1):.1e} from NumPy"
        )
        # the instantaneous velocities of the same tensions at 64 instants of the stroke
        gap = 0.0
        for t in np.arange(64) * (2 * np.pi / NU / 64):
            lengths = ARM + STROKE * np.cos(NU * t + np.asarray(phases))
            tension = np.array([0.3, -0.2])
            ours = np.asarray(
                es.scene.velocities(jax.numpy.asarray(tension), jax.numpy.asarray(lengths), 0.0, scene)
            )
            theirs = peer(np.concatenate([[0.0], np.cumsum(lengths)])) @ tension
            gap = max(gap, float(np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs))))
        print(
            f"   instantaneous velocities, elastoswim against pystokes: largest relative difference {gap:.1e}"
        )
    for method in ("ode", "quadrature"):
        ubar = jax.jit(lambda p, method=method: es.scene_mean_velocity(p, scene, method))
        t_jax = timed(lambda ubar=ubar: ubar(params), repeats)
        u_jax = float(ubar(params))
        print(
            f"   elastoswim {method:<12} Ubar = {u_jax:.12e}, {1e3 * t_jax:.3f} ms: relative difference "
            f"{abs(u_jax / u_np - 1):.1e}, speed-up {t_np / t_jax:.1f}x"
            + ("" if peer is None else f" ({t_peer / t_jax:.1f}x over pystokes)")
        )


if __name__ == "__main__":
    main()
