"""Benchmark: the jitted diffrax mean velocity against a plain NumPy/SciPy implementation of the same model.

Run ``python benchmarks/ode_vs_scipy.py`` (``--quick`` for fewer repetitions). Prints, measured side by side
in one run: the time per ODE mean velocity (jitted, warm) of elastoswim and of SciPy ``solve_ivp(DOP853)``
at the same tolerance, with each one's measured error against a converged reference; the cost per point
of a vmapped sweep against a single solve; the cost of dUbar/d(eps, L) (forward mode) and of the gradient
with respect to 32 Fourier coefficients (reverse mode) against the forward solve; the compile time.
The SciPy baseline evaluates the same exact velocity polynomials (``swimmer.velocity_monomials``).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("JAX_ENABLE_X64", "1")

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

import elastoswim as es  # noqa: E402
from elastoswim.swimmer import velocity_monomials  # noqa: E402

EPS, L, NU = 0.1, 10.0, 10.0


def scipy_mean_velocity(eps, rest, nu, config, rtol, atol):
    """The same model in NumPy: state (midpoint displacement, L - L0), DOP853."""
    tables = []
    for table in velocity_monomials(config):
        keys = sorted(table)
        tables.append((np.array([float(table[k]) for k in keys]), *(np.array([k[i] for k in keys]) for i in range(3))))
    s = config.orientation

    def velocity(table, f, separation):
        c, n, k, m = table
        return np.sum(c * eps**n * f**k * separation**m)

    def rhs(t, y):
        f = np.sin(nu * t)
        u_a, u_b = velocity(tables[0], f, rest + y[1]), velocity(tables[1], f, rest + y[1])
        return [(u_a + u_b) / 2, s * (u_b - u_a)]

    period = 2 * np.pi / nu
    solution = solve_ivp(rhs, (0.0, period), [0.0, 0.0], method="DOP853", rtol=rtol, atol=atol)
    return solution.y[0, -1] / period


def timed(fn, repeats):
    fn()  # warm
    start = time.perf_counter()
    for _ in range(repeats):
        out = fn()
    jax.block_until_ready(out)
    return (time.perf_counter() - start) / repeats, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    repeats = 20 if args.quick else 200
    params = es.SwimmerParams(EPS, L, es.Sinusoid(NU))
    reference = float(es.mean_velocity(params, "ode", es.SwimmerConfig(solver="dopri8", rtol=1e-13, atol=1e-16)))
    print(f"reference Ubar = {reference:.12e} (dopri8, rtol 1e-13)\n")

    print(f"{'rtol':>8} {'elastoswim ms':>14} {'error':>9} {'SciPy ms':>9} {'error':>9} {'speed-up':>9}")
    for rtol in (1e-8, 1e-10, 1e-12):
        config = es.SwimmerConfig(solver="dopri8", rtol=rtol, atol=rtol * 1e-3)
        t_jax, u_jax = timed(lambda: es.mean_velocity(params, "ode", config), repeats)
        t_np, u_np = timed(lambda: scipy_mean_velocity(EPS, L, NU, config, rtol, rtol * 1e-3), max(repeats // 10, 3))
        print(f"{rtol:8.0e} {1e3 * t_jax:14.3f} {abs(float(u_jax) / reference - 1):9.1e} {1e3 * t_np:9.2f} "
              f"{abs(u_np / reference - 1):9.1e} {t_np / t_jax:8.0f}x")

    config = es.SwimmerConfig()
    t_single, _ = timed(lambda: es.mean_velocity(params, "ode", config), repeats)
    for n in (64, 1024):
        eps = jnp.linspace(0.01, 0.2, n)
        sweep = jax.jit(jax.vmap(lambda e: es.mean_velocity(es.SwimmerParams(e, L, es.Sinusoid(NU)), "ode", config)))
        t_sweep, _ = timed(lambda: sweep(eps), max(repeats // 20, 2))
        print(f"\nvmapped sweep of {n} points: {1e3 * t_sweep / n:.4f} ms per point = {t_sweep / n / t_single:.2f} x a single solve")

    t_forward, _ = timed(lambda: es.mean_velocity_grad(params, "ode", config, mode="forward")[1].eps, repeats)
    print(f"\ndUbar/d(eps, L, nu), forward mode: {t_forward / t_single:.2f} x the forward solve")
    fourier = es.SwimmerParams(EPS, L, es.Fourier(NU, jnp.zeros(16), jnp.zeros(16).at[0].set(1.0)))
    t_fourier_solve, _ = timed(lambda: es.mean_velocity(fourier, "ode", config), repeats)
    t_reverse, _ = timed(lambda: es.mean_velocity_grad(fourier, "ode", config, mode="reverse")[1].forcing.sin, repeats)
    print(f"gradient with respect to 32 Fourier coefficients, reverse mode: {t_reverse / t_fourier_solve:.2f} x the forward solve")

    fresh = es.SwimmerConfig(rtol=1.234e-10)
    start = time.perf_counter()
    jax.block_until_ready(es.mean_velocity(params, "ode", fresh))
    print(f"\ncompile (first call of a new configuration, ODE): {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
