"""Forcing design: the optimiser approaches the best bounded forcing, never beats the bound, and keeps
every constraint by construction."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim.design import _run, feasible, leading_power

K = 16


def best_bounded(power, harmonics, odd=True, points=2048):
    """Independent reference: max <f^power> over trigonometric polynomials with |f| <= 1 on a fine grid
    (SciPy SLSQP from a Lanczos-smoothed square wave)."""
    from scipy.optimize import minimize

    ks = np.arange(1, harmonics + 1, 2 if odd else 1)
    t = np.linspace(0, 2 * np.pi, points, endpoint=False)
    S = np.sin(np.outer(t, ks))
    b0 = 4 / np.pi / ks * np.sinc(ks / (harmonics + 1))
    b0 /= np.max(np.abs(S @ b0))

    def negative(b):
        f = S @ b
        return -np.mean(f**power), -power * (S.T @ f ** (power - 1)) / points

    constraint = {
        "type": "ineq",
        "fun": lambda b: 1 - (S @ b) ** 2,
        "jac": lambda b: -2 * (S @ b)[:, None] * S,
    }
    return -minimize(
        negative, b0, jac=True, constraints=[constraint], method="SLSQP", options={"maxiter": 300}
    ).fun


@pytest.mark.parametrize("variant, power", [("paper", 4), ("consistent", 2)])
def test_optimiser_reaches_the_best_bounded_forcing_and_never_beats_the_bound(variant, power):
    """With <f^3> = 0 (odd harmonics) the paper's Ubar is ~ <f^4> and the consistent one ~ <f^2>: under
    |f| <= 1 the suprema are the square wave's, 8/3 and 2 times the sinusoid's. With K harmonics the
    best trigonometric polynomial reaches less (0.875 and 0.906 of them for K = 16); the optimiser must
    reach 95 % of that and never the bound itself."""
    config = es.SwimmerConfig(variant=variant)
    p = es.SwimmerParams(0.1, 10.0, es.Fourier.from_sinusoid(10.0, K))
    start = float(es.mean_velocity(p, "closed", config))
    result = es.optimise_forcing(p, config=config, odd_harmonics_only=True)
    gain = float(es.mean_velocity(result.params, "closed", config)) / start
    bound = {4: 8 / 3, 2: 2.0}[power]
    sinusoid_moment = {4: 3 / 8, 2: 1 / 2}[power]
    achievable = best_bounded(power, K) / sinusoid_moment
    assert achievable < bound
    assert 0.95 * achievable <= gain <= bound * (1 + 1e-12)


@pytest.mark.filterwarnings("ignore::elastoswim.DriftWarning")
def test_lopsided_forcing_swims_under_length_actuation_and_does_not_win_by_drift():
    """Without the half-wave symmetry the paper variant's O(eps^2) <f^3> term dominates. Under force actuation
    it is drift (A stays put on average, L changes at twice the midpoint speed), so the design runs under
    length actuation, where it is genuine swimming: zero drift of L, and far above the <f^4> bound."""
    config = es.SwimmerConfig(variant="paper")
    p = es.SwimmerParams(0.1, 10.0, es.Fourier.from_sinusoid(10.0, 4))
    with pytest.warns(es.DriftWarning, match="optimising under actuation='length'"):
        result = es.optimise_forcing(p, config=config, steps=300)
    assert result.config.actuation == "length"
    lopsided = result.params.forcing
    moments = es.cycle.forcing_moments(result.params, result.config)
    assert abs(float(moments[3])) > 0.1  # the design exploits <f^3>
    rates = es.mean_rates(result.params, "ode", result.config)
    assert float(rates.separation) == 0.0  # the stroke is prescribed: periodic
    sinusoid = float(es.mean_velocity(p, "ode", result.config))
    assert float(rates.velocity) > 10 * (8 / 3) * sinusoid
    # The same forcing under force actuation: the midpoint's Ubar is (nearly all) B running away, A stays put.
    drifting = es.mean_rates(es.SwimmerParams(0.1, 10.0, lopsided), "ode", config)
    u_a = float(drifting.velocity - drifting.separation / 2)  # A behind B: U_B - U_A = d<L>/dt
    u_b = float(drifting.velocity + drifting.separation / 2)
    assert abs(u_a) < 0.05 * abs(u_b)  # the <f^3> term lives in U_B; A's share is O(1/L^3) of it


def test_every_constraint_holds_to_round_off(rng):
    constraints = es.Constraints(f_max=0.8, max_power=0.5, min_separation=6.0)
    p = es.SwimmerParams(0.1, 8.0, es.Fourier(4.0, rng.normal(size=6), rng.normal(size=6)))
    for objective in ("velocity", "efficiency"):
        result = es.optimise_forcing(p, objective, constraints=constraints, steps=200)
        forcing = result.params.forcing
        t = jnp.linspace(0.0, float(forcing.period), 20001)
        assert float(jnp.max(jnp.abs(forcing(t)))) <= 0.8 * (1 + 1e-12)
        assert float(leading_power(forcing, result.params.L, result.config.actuation)) <= 0.5 * (1 + 1e-12)
        stroke = 8.0 - 2 * jax.vmap(forcing.integral)(t)
        assert float(jnp.min(stroke)) >= 6.0 * (1 - 1e-12)
        assert np.all(np.asarray(result.history["peak"]) <= 0.8 * (1 + 1e-12))


def test_feasibility_map_gradient_matches_finite_differences(rng):
    constraints = es.Constraints(f_max=1.0)
    base = rng.normal(size=(2, 4)) * 0.5

    def objective(raw):
        forcing = feasible(es.Fourier(10.0, raw[0], raw[1]), 10.0, constraints)
        return es.mean_velocity(es.SwimmerParams(0.1, 10.0, forcing), "closed")

    grad = jax.grad(objective)(jnp.asarray(base))
    h = 1e-6
    for index in [(0, 0), (1, 2), (1, 3)]:
        step = np.zeros_like(base)
        step[index] = h
        fd = (objective(jnp.asarray(base + step)) - objective(jnp.asarray(base - step))) / (2 * h)
        np.testing.assert_allclose(grad[index], fd, rtol=1e-5)


def test_second_run_does_not_recompile():
    p = es.SwimmerParams(0.1, 10.0, es.Fourier.from_sinusoid(10.0, 4))
    es.optimise_forcing(p, steps=20, odd_harmonics_only=True)
    before = _run._cached._cache_size()  # equinox's jit wraps one jax.jit: its cache counts compiles
    es.optimise_forcing(
        es.SwimmerParams(0.07, 12.0, es.Fourier.from_sinusoid(8.0, 4)), steps=20, odd_harmonics_only=True
    )
    assert _run._cached._cache_size() == before


def test_bad_design_input():
    with pytest.raises(TypeError, match="Fourier"):
        es.optimise_forcing(es.SwimmerParams())
    with pytest.raises(ValueError, match="objective"):
        es.optimise_forcing(es.SwimmerParams(forcing=es.Fourier.from_sinusoid(1.0, 2)), "fastest")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(f_max=-1.0), "f_max must be finite and > 0"),
        (dict(f_max=float("nan")), "f_max must be finite and > 0"),
        (dict(max_power=0.0), "max_power must be None or > 0"),
        (dict(min_separation=1.5), "min_separation must be None or > 2"),
    ],
)
def test_bad_constraints_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        es.Constraints(**kwargs)
