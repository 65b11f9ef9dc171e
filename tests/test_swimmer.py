"""Swimmer dynamics: trajectory bookkeeping, forcing profiles, and clear errors for bad input."""

import subprocess
import sys

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es

C = es.SwimmerConfig


def test_trajectory_bookkeeping():
    p = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    tr = es.simulate(p, C(cycles=3))
    assert tr.ts.shape == tr.z_a.shape == tr.separation.shape == (3 * 64 + 1,)
    np.testing.assert_allclose(tr.z_b - tr.z_a, tr.separation, atol=1e-13)
    np.testing.assert_allclose([tr.z_a[0], tr.z_b[0]], [0.0, 10.0], atol=1e-15)
    # The mean velocity over 3 cycles is the mean of the per-cycle displacements over the period.
    ubar = es.mean_velocity(p, "ode", C(cycles=3))
    # (two compiled programs: their rounding differs and the adaptive steps with it, at ~1e-11)
    np.testing.assert_allclose(jnp.sum(tr.cycle_displacement) / tr.ts[-1], ubar, rtol=1e-9)


def test_rigid_stroke_integrates_exactly():
    """eps = 0: dL/dt = -2 f g(L), g = 1 - 3/(2L) + 1/L^3 (Rotne-Prager), so int_L0^L dl/g(l) = -(2/nu)(1 - cos nu t)."""
    from scipy.integrate import quad

    g = lambda l: 1 - 3 / (2 * l) + 1 / l**3  # noqa: E731
    tr = es.simulate(es.SwimmerParams(0.0, 8.0, es.Sinusoid(1.0)), C(rtol=1e-12, atol=1e-14))
    lhs = [quad(lambda l: 1 / g(l), 8.0, float(L), epsabs=1e-13)[0] for L in tr.separation[::8]]
    rhs = -2 * (1 - np.cos(np.asarray(tr.ts[::8])))
    np.testing.assert_allclose(lhs, rhs, atol=1e-9)
    # docs/physics.md section 2.4: L_min 4.93 instead of 4.00 at nu = 1, L0 = 8.
    assert abs(float(jnp.min(tr.separation)) - 4.93) < 0.01


def _fourier_and_periodic(nu):
    """One profile twice: as a ``Fourier`` series and as a ``Periodic`` callable."""
    fourier = es.Fourier(nu, jnp.array([0.2, 0.0, 0.1]), jnp.array([0.7, 0.0, -0.3]))
    periodic = es.Periodic(
        lambda t: (
            0.2 * jnp.cos(nu * t)
            + 0.1 * jnp.cos(3 * nu * t)
            + 0.7 * jnp.sin(nu * t)
            - 0.3 * jnp.sin(3 * nu * t)
        ),
        nu,
    )
    return fourier, periodic


def test_fourier_and_periodic_forcing_agree():
    nu = 8.0
    fourier, periodic = _fourier_and_periodic(nu)
    t = jnp.linspace(0.0, 2.0, 7)
    np.testing.assert_allclose(fourier(t), jax.vmap(periodic)(t), atol=1e-15)
    np.testing.assert_allclose(
        jax.vmap(fourier.integral)(t), jax.vmap(periodic.integral)(t), atol=1e-13
    )  # Gauss-Legendre
    for method in es.METHODS:
        a = es.mean_velocity(es.SwimmerParams(0.1, 10.0, fourier), method)
        b = es.mean_velocity(es.SwimmerParams(0.1, 10.0, periodic), method)
        np.testing.assert_allclose(a, b, rtol=1e-9)


def test_fourier_from_sinusoid_matches_sinusoid():
    a = es.mean_velocity(es.SwimmerParams(0.1, 10.0, es.Fourier.from_sinusoid(10.0, 4)), "ode")
    b = es.mean_velocity(es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0)), "ode")
    np.testing.assert_allclose(a, b, rtol=1e-10)


@pytest.mark.parametrize("method", es.METHODS)
@pytest.mark.parametrize(
    "eps, L, nu, message",
    [
        (-0.1, 10.0, 10.0, "eps must be finite and >= 0"),
        (0.1, 2.0, 10.0, "L must be > 2"),
        (0.1, 3.0, 1.0, "contact"),  # stroke 4/nu = 4 > L - 2
        (0.1, 10.0, -1.0, "nu must be finite and > 0"),
    ],
)
def test_bad_parameters_raise(method, eps, L, nu, message):
    with pytest.raises(es.ModelError, match=message):
        es.mean_velocity(es.SwimmerParams(eps, L, es.Sinusoid(nu)), method)


def test_errors_are_raised_inside_jit():
    fn = eqx.filter_jit(lambda e: es.mean_velocity(es.SwimmerParams(e, 10.0, es.Sinusoid(10.0)), "ode"))
    assert float(fn(0.1)) > 0
    with pytest.raises(eqx.EquinoxRuntimeError, match="eps must be finite and >= 0"):  # the caller's jit
        fn(-0.1)


def test_non_finite_and_non_periodic_forcing_raise():
    with pytest.raises(es.ModelError, match=r"Fourier\.sin must be finite"):
        es.mean_velocity(
            es.SwimmerParams(0.1, 10.0, es.Fourier(10.0, jnp.zeros(2), jnp.array([1.0, jnp.nan]))), "closed"
        )
    with pytest.raises(es.ModelError, match="not periodic"):
        es.mean_velocity(
            es.SwimmerParams(0.1, 10.0, es.Periodic(lambda t: jnp.sin(10.0 * t) + 0.01 * t, 10.0)), "ode"
        )
    with pytest.raises(es.ModelError, match="zero mean"):
        es.mean_velocity(
            es.SwimmerParams(0.1, 10.0, es.Periodic(lambda t: jnp.sin(10.0 * t) + 0.1, 10.0)), "ode"
        )
    with pytest.raises(es.ModelError, match=r"forcing f\(t\) must be finite"):
        es.mean_velocity(
            es.SwimmerParams(0.1, 10.0, es.Periodic(lambda t: jnp.log(jnp.sin(10.0 * t)), 10.0)), "ode"
        )


def test_bad_configuration_raises():
    for bad, message in [
        (dict(order=4), "order"),
        (dict(orientation=0), "orientation"),
        (dict(solver="euler9"), "solver"),
        (dict(variant="nope"), "unknown variant"),
        (dict(cycles=0), "cycles"),
        (dict(step="sometimes"), "step"),
    ]:
        with pytest.raises(ValueError, match=message):
            C(**bad)
    with pytest.raises(ValueError, match="method"):
        es.mean_velocity(es.SwimmerParams(), "magic")


def test_expansion_warning():
    with pytest.warns(es.ExpansionWarning, match="first neglected term"):
        es.mean_velocity(es.SwimmerParams(0.6, 10.0, es.Sinusoid(10.0)), "closed")


def test_float32_is_refused_with_instructions():
    code = (
        "import jax, elastoswim as es\n"
        "try:\n    es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))\n"
        "except es.Float64Required as e:\n    print('REFUSED', e)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env={"JAX_ENABLE_X64": "0", "PATH": ""}
    )
    assert "REFUSED" in out.stdout and "jax_enable_x64" in out.stdout, out.stderr
    with pytest.raises(es.Float64Required, match="jax_enable_x64"):
        es.SwimmerParams(jnp.float32(0.1), 10.0)


def test_periodic_integral_and_length_actuation_over_many_periods():
    """Periodic.integral reduces t to one period (f has zero mean), so it stays exact over long runs."""
    nu = 8.0
    fourier, periodic = _fourier_and_periodic(nu)
    t = jnp.array([0.3, 16.3, 31.9]) * fourier.period
    np.testing.assert_allclose(jax.vmap(periodic.integral)(t), jax.vmap(fourier.integral)(t), atol=1e-13)
    config = C(actuation="length", cycles=16)
    a = es.mean_velocity(es.SwimmerParams(0.1, 10.0, fourier), "ode", config)
    b = es.mean_velocity(es.SwimmerParams(0.1, 10.0, periodic), "ode", config)
    np.testing.assert_allclose(a, b, rtol=1e-9)
