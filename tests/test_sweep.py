"""Sweeps: the outer-product grid, chunks, the progress bar, errors, and sharding over 4 host devices."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import warnings

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim.choose import candidate_rank, choice_key
from elastoswim.sweep import grid_params

CLOSED = es.SwimmerConfig(variant="consistent")
BASE = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))


def closed(p):
    return es.mean_velocity(p, "closed", CLOSED)


def ode(p):
    return es.mean_velocity(p, "ode", es.SwimmerConfig())


def test_grid_is_the_outer_product_in_c_order():
    batch, shape = grid_params(BASE, {"eps": [0.1, 0.2], "L": [5.0, 6.0, 7.0]})
    assert shape == (2, 3)
    np.testing.assert_array_equal(batch.eps, [0.1, 0.1, 0.1, 0.2, 0.2, 0.2])
    np.testing.assert_array_equal(batch.L, [5.0, 6.0, 7.0] * 2)
    np.testing.assert_array_equal(batch.forcing.nu, [10.0] * 6)  # untouched leaves are broadcast


def test_closed_form_sweep_equals_the_pointwise_values():
    eps, Ls = np.array([0.01, 0.05, 0.1]), np.array([5.0, 10.0, 40.0, 80.0])
    out = es.sweep(closed, BASE, {"eps": eps, "L": Ls})
    assert out.shape == (3, 4) and out.dtype == jnp.float64
    expected = [[float(closed(es.SwimmerParams(e, L, es.Sinusoid(10.0)))) for L in Ls] for e in eps]
    np.testing.assert_allclose(out, expected, rtol=1e-13)
    # and the consistent model's law (3/16) eps / L^2 holds along both axes of the grid (far field, small eps)
    np.testing.assert_allclose(out[:, -1] * 80.0**2 / eps, 3 / 16, rtol=2e-2)


def test_ode_sweep_over_three_axes_equals_the_pointwise_solves():
    grid = {"eps": [0.05, 0.2], "L": [8.0, 20.0], "forcing.nu": [5.0, 10.0]}
    out = es.sweep(ode, BASE, grid, chunk_size=3)
    assert out.shape == (2, 2, 2)
    for i, e in enumerate(grid["eps"]):
        for j, L in enumerate(grid["L"]):
            for k, nu in enumerate(grid["forcing.nu"]):
                point = float(ode(es.SwimmerParams(e, L, es.Sinusoid(nu))))
                # vmapped adaptive solves take the same steps up to rounding of the batched arithmetic
                np.testing.assert_allclose(out[i, j, k], point, rtol=1e-8)


@pytest.mark.parametrize("chunk_size", [1, 4, 5, 100])
def test_chunks_do_not_change_the_result(chunk_size):
    grid = {"L": np.linspace(5.0, 50.0, 10)}
    np.testing.assert_allclose(
        es.sweep(closed, BASE, grid, chunk_size=chunk_size), es.sweep(closed, BASE, grid), rtol=1e-15
    )


def test_sweep_of_fourier_coefficients_and_of_a_pytree_output():
    forcing = es.Fourier(10.0, jnp.zeros(2), jnp.array([1.0, 0.0]))
    sines = np.array([[1.0, 0.0], [0.0, 1.0], [0.5, 0.5]])

    def value_and_slope(p):  # Ubar and dUbar/dL by autodiff inside the sweep
        return jax.value_and_grad(lambda L: closed(es.SwimmerParams(p.eps, L, p.forcing)))(p.L)

    value, slope = es.sweep(value_and_slope, es.SwimmerParams(0.1, 20.0, forcing), {"forcing.sin": sines})
    assert value.shape == slope.shape == (3,)
    for row, v in zip(sines, value, strict=True):
        point = es.SwimmerParams(0.1, 20.0, es.Fourier(10.0, jnp.zeros(2), jnp.asarray(row)))
        np.testing.assert_allclose(v, closed(point), rtol=1e-13)
    # Ubar = a eps <f^2>/L^2 + b eps^2 <f^3> with <f^3> = 0 here: dUbar/dL = -2 Ubar / L exactly
    np.testing.assert_allclose(slope, -2 * value / 20.0, rtol=1e-12)


def test_an_already_batched_params_needs_no_grid():
    batch = es.SwimmerParams(
        jnp.array([0.1, 0.2]), jnp.array([10.0, 12.0]), es.Sinusoid(jnp.array([10.0, 10.0]), jnp.ones(2))
    )
    out = es.sweep(closed, batch)
    np.testing.assert_allclose(
        out,
        [
            closed(es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))),
            closed(es.SwimmerParams(0.2, 12.0, es.Sinusoid(10.0))),
        ],
        rtol=1e-13,
    )


def test_progress_bar_counts_the_chunks(capsys):
    es.sweep(closed, BASE, {"L": np.linspace(5.0, 50.0, 6)}, chunk_size=2, progress=True)
    err = capsys.readouterr().err
    assert "1/3 chunks" in err and "3/3 chunks" in err and err.endswith("\n")


@pytest.mark.parametrize(
    "grid, message",
    [
        ({"mass": [1.0]}, "'mass' is not an array leaf"),
        ({"forcing": [1.0]}, "'forcing' is not an array leaf"),
        ({"eps": [[0.1, 0.2]]}, "must have shape (n, *())"),
        ({"eps": []}, "must have shape (n, *())"),
    ],
)
def test_bad_grids_are_rejected(grid, message):
    with pytest.raises(ValueError) as error:
        es.sweep(closed, BASE, grid)
    assert message in str(error.value)


def test_bad_values_inside_the_sweep_raise_with_their_reason():
    with pytest.raises(es.ModelError, match="L must be > 2"):
        es.sweep(closed, BASE, {"L": [10.0, 1.5]})
    with pytest.raises(ValueError, match="chunk_size must be >= 1"):
        es.sweep(closed, BASE, {"L": [10.0]}, chunk_size=0)
    with pytest.raises(ValueError, match="same leading batch axis"):
        es.sweep(closed, BASE)
    empty = es.SwimmerParams(jnp.zeros(0), jnp.zeros(0), es.Sinusoid(jnp.zeros(0), jnp.zeros(0)))
    with pytest.raises(ValueError, match="the batch is empty"):
        es.sweep(closed, empty, chunk_size=4)


def test_float32_grids_raise():
    with pytest.raises(es.Float64Required):
        es.sweep(closed, BASE, {"eps": np.array([0.1], dtype=np.float32)})


SHARDED = textwrap.dedent("""
    import json, numpy as np, jax
    import elastoswim as es
    assert len(jax.local_devices()) == 4, jax.local_devices()
    base = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    grid = {"eps": [0.05, 0.1, 0.2], "L": [8.0, 12.0, 20.0], "forcing.nu": [5.0, 10.0]}
    ode = lambda p: es.mean_velocity(p, "ode", es.SwimmerConfig())
    closed = lambda p: es.mean_velocity(p, "closed", es.SwimmerConfig())
    out = {}
    for name, fn in (("ode", ode), ("closed", closed)):
        sharded = es.sweep(fn, base, grid, chunk_size=8)  # 18 points: 3 chunks of 2 per device
        single = es.sweep(fn, base, grid, devices=jax.local_devices()[:1])
        out[name] = [np.asarray(sharded).tolist(), np.asarray(single).tolist()]
    print(json.dumps(out))
""")


def test_sharded_over_four_devices_equals_unsharded():
    env = {
        **os.environ,
        "JAX_ENABLE_X64": "1",
        "XLA_FLAGS": "--xla_force_host_platform_device_count=4",
        "JAX_PLATFORMS": "cpu",
    }
    result = subprocess.run(
        [sys.executable, "-c", SHARDED], capture_output=True, text=True, env=env, timeout=600
    )
    assert result.returncode == 0, result.stderr[-3000:]
    import json

    data = json.loads(result.stdout.strip().splitlines()[-1])
    for name, (sharded, single) in data.items():
        np.testing.assert_array_equal(sharded, single, err_msg=name)
    # and the same numbers as this one-device process computes with the same program
    grid = {"eps": [0.05, 0.1, 0.2], "L": [8.0, 12.0, 20.0], "forcing.nu": [5.0, 10.0]}
    paper_closed = es.sweep(lambda p: es.mean_velocity(p, "closed", es.SwimmerConfig()), BASE, grid)
    np.testing.assert_allclose(data["closed"][0], paper_closed, rtol=1e-14)
    np.testing.assert_allclose(data["ode"][1], es.sweep(ode, BASE, grid), rtol=1e-14)


def test_a_sweep_at_a_tolerance_meets_it_everywhere():
    """sweep_mean_velocity picks one method for the grid that meets tol at every corner (each corner asked
    for at least the most demanding choice), and inside the grid too: against the reference ODE on a finer
    grid, with the chosen config; the choice is never below the at_least it was asked for."""
    template = es.SwimmerParams(0.1, 10.0, es.Sinusoid(4.0))
    config, tol = es.SwimmerConfig(variant="consistent"), 1e-7
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", es.ModelWarning)
        ubar, choice = es.sweep_mean_velocity(template, {"eps": [0.02, 0.2], "L": [5.0, 40.0]}, tol, config)
    assert choice.estimate <= tol
    fine = {"eps": [0.02, 0.08, 0.2], "L": [5.0, 12.0, 40.0]}
    got = es.sweep(lambda p: es.mean_velocity(p, choice.method, choice.config), template, fine)
    reference = es.sweep(
        lambda p: es.mean_velocity(p, "ode", config.replace(solver="dopri8", rtol=1e-13, atol=1e-16)),
        template,
        fine,
    )
    assert float(np.max(np.abs(np.asarray(got) / np.asarray(reference) - 1))) <= tol
    np.testing.assert_array_equal(ubar, np.asarray(got)[::2, ::2])  # the corners, the same program
    floor = ("ode", 3, "constant", 32)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", es.ModelWarning)
        again = es.choose_method(template, 1e-2, config, at_least=floor)
    assert candidate_rank(choice_key(again)) >= candidate_rank(floor)
