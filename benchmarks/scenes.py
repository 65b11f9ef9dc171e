"""Benchmark: the cost of a scene's cycle mean against N, and the rigid three-sphere swimmer against SciPy.

Run ``python benchmarks/scenes.py`` (``--quick``: fewer sizes and repeats). Prints, measured in one run
(medians over repeats; every compiled program warmed first):

1. the time per cycle mean (ODE, tsit5 at rtol 1e-10, jitted and warm) and the compile time for N = 2, 3,
   4, 8, 16, 32 rigid spheres with every link a prescribed length (the tensions solved at each instant:
   N - 1 unknowns, N (N - 1) ordered pairs) and with every link a prescribed force;
2. the rigid three-sphere swimmer of Golestanian & Ajdari (prescribed arms) against a plain NumPy/SciPy
   implementation of the same model (Rotne-Prager pair mobility ``3/(2d) - 1/d^3``, the tensions by
   ``numpy.linalg.solve``, ``solve_ivp(DOP853)`` at the same tolerance): the two values and the time of
   each, side by side.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("JAX_ENABLE_X64", "1")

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


def scipy_three_sphere(phases, rtol):
    """The same rigid three-sphere model in NumPy/SciPy: Ubar of the centroid over one period."""

    def velocities(t, lengths):
        z = np.concatenate([[0.0], np.cumsum(lengths)])
        d = np.abs(z[:, None] - z[None, :]) + np.eye(3)
        mobility = np.where(np.eye(3) == 1, 1.0, 1.5 / d - 1 / d**3)
        links = np.array([[1.0, 0.0], [-1.0, 1.0], [0.0, -1.0]])  # sphere forces from the tensions
        rates = np.array([-STROKE * NU * np.sin(NU * t + phi) for phi in phases])  # dL_i/dt
        arms = np.diff(mobility @ links, axis=0)  # U_{i+1} - U_i per unit tension
        return mobility @ links @ np.linalg.solve(arms, rates)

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
    print(f"{'N':>4} {'pairs':>6} {'length links':>14} {'compile':>8} {'force links':>13} {'compile':>8}")
    for n in sizes:
        row = []
        for link in ("length", "force"):
            scene, params = chain(n, link)
            ubar = jax.jit(lambda p, scene=scene: es.scene_mean_velocity(p, scene))
            start = time.perf_counter()
            jax.block_until_ready(ubar(params))
            compile_s = time.perf_counter() - start
            row += [1e3 * timed(lambda ubar=ubar, params=params: ubar(params), repeats), compile_s]
        print(f"{n:>4} {n * (n - 1):>6} {row[0]:>14.3f} {row[1]:>8.2f} {row[2]:>13.3f} {row[3]:>8.2f}")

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
    ubar = jax.jit(lambda p: es.scene_mean_velocity(p, scene))
    t_jax = timed(lambda: ubar(params), repeats)
    t_np = timed(lambda: scipy_three_sphere(phases, RTOL), max(repeats // 3, 2))
    u_jax, u_np = float(ubar(params)), scipy_three_sphere(phases, RTOL)
    print(f"   elastoswim: Ubar = {u_jax:.12e}, {1e3 * t_jax:.3f} ms")
    print(f"   NumPy/SciPy: Ubar = {u_np:.12e}, {1e3 * t_np:.3f} ms")
    print(f"   relative difference {abs(u_jax / u_np - 1):.1e}; speed-up {t_np / t_jax:.1f}x")


if __name__ == "__main__":
    main()
