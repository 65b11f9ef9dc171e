"""Inputs that once gave a silent wrong number, a NaN or a foreign error: each is now right or refused.

Every case here was found by fuzzing the public API; ``tests/test_fuzz.py`` keeps fuzzing it.
"""

import warnings

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es

P = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))


@pytest.mark.parametrize("variant", es.VARIANTS)
def test_integer_points_are_promoted_not_truncated(variant):
    x = jnp.array([0, 0, 2])
    np.testing.assert_array_equal(
        es.fluid_velocity(x, 1.0, 0.1, variant=variant),
        es.fluid_velocity(x.astype(float), 1.0, 0.1, variant=variant),
    )
    assert float(es.fluid_velocity(x, 1, 0.1, variant=variant)[2]) > 0.6  # 0.2801 when built in int64
    X = jnp.array([0, 0, 1])
    np.testing.assert_array_equal(
        es.solid_displacement(X, 1, 0.1, variant=variant),
        es.solid_displacement(X.astype(float), 1.0, 0.1, variant=variant),
    )
    np.testing.assert_array_equal(
        es.surface_radius(jnp.array([0, 1]), 1, 0.3, variant=variant),
        es.surface_radius(jnp.array([0.0, 1.0]), 1.0, 0.3, variant=variant),
    )


@pytest.mark.filterwarnings("ignore::elastoswim.DriftWarning")
@pytest.mark.parametrize("variant", es.VARIANTS)
def test_closed_form_honours_length_actuation(variant):
    """Under length actuation the force is the one that holds the prescribed length, f = profile/g(L) at
    leading order: the closed form follows it (its far-field error ~1/L against the quadrature), and
    is not the force-actuation number, lower by 1/g^2 (consistent: 16 % at L = 20) or 1/g^4 (paper)."""
    config = es.SwimmerConfig(variant=variant, actuation="length")
    errors = []
    for L in (20.0, 40.0, 80.0):
        p = es.SwimmerParams(0.05, L, es.Sinusoid(10.0))
        closed, quadrature = (float(es.mean_velocity(p, m, config)) for m in ("closed", "quadrature"))
        force = float(es.mean_velocity(p, "closed", config.replace(actuation="force")))
        g = float(es.rigid_pair.first_reflection_approach(L))
        assert abs(closed / quadrature - 1) < 0.5 * abs(force / quadrature - 1)
        power = 2 if variant == "consistent" else 4  # Ubar ~ eps <f^2> / L^2 or eps^3 <f^4> / L^2
        np.testing.assert_allclose(closed / force, 1 / g**power, rtol=2e-3)
        errors.append(abs(closed / quadrature - 1))
    assert errors[0] > errors[1] > errors[2]  # the far-field error falls with L


@pytest.mark.parametrize("order", [0, 1])
def test_closed_form_at_low_order_is_a_float_and_differentiable(order):
    config = es.SwimmerConfig(variant="paper", order=order)  # the paper's swims from O(eps^2) on
    value = es.mean_velocity(P, "closed", config)
    assert value.dtype == jnp.float64 and float(value) == 0.0
    grad = jax.grad(
        lambda e: es.mean_velocity(es.SwimmerParams(e, 10.0, es.Sinusoid(10.0)), "closed", config)
    )(0.1)
    assert grad.dtype == jnp.float64 and float(grad) == 0.0
    _, g = es.mean_velocity_grad(P, "closed", config, mode="reverse")
    assert float(g.eps) == 0.0


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: es.faxen(lambda y: y, jnp.array([0.0, 0.0, 3.0]), jnp.nan), "coeff must be finite"),
        (lambda: es.faxen(lambda y: y, jnp.array([0.0, 0.0, jnp.inf]), 0.1), "x0 must be finite"),
        (lambda: es.faxen_deformed(lambda y: y, jnp.array([0.0, 0.0, 3.0]), jnp.inf), "delta must be finite"),
        (
            lambda: es.faxen_paper_elastic(lambda y: y, jnp.array([0.0, 0.0, 3.0]), jnp.nan, 0.1),
            "f_b must be finite",
        ),
        (
            lambda: es.faxen_paper_elastic(lambda y: y, jnp.array([0.0, 0.0, 3.0]), 1.0, -0.1),
            "eps must be finite",
        ),
        (lambda: es.surface_radius(jnp.nan, 1.0, 0.1, order=1), "theta must be finite"),
        (lambda: es.surface_radius(0.3, jnp.nan, 0.1, order=0), "f must be finite"),
        (lambda: es.surface_radius(0.3, 1.0, -0.1, order=1), "eps must be finite"),
        (lambda: es.fluid_velocity(jnp.array([0.0, 0.0, -jnp.inf]), 1.0, 0.1), "points must be finite"),
        (lambda: es.fluid_pressure(jnp.array([jnp.nan, 0.0, 3.0]), 1.0, 0.1), "points must be finite"),
        (lambda: es.solid_displacement(jnp.array([jnp.nan, 0.0, 0.0]), 1.0, 0.1), "points must be finite"),
        (lambda: es.sphere_velocity(1.0, -0.1, order=0), "eps must be finite"),
        (
            lambda: es.mean_velocity(
                es.SwimmerParams(-1.0, 10.0, es.Sinusoid(10.0)), "closed", es.SwimmerConfig(order=0)
            ),
            "eps must be finite",
        ),
        (lambda: es.Periodic(jnp.sin, 0.0), "nu must be finite and > 0"),
        (lambda: es.Sinusoid(1e-308), "finite period"),
        (lambda: es.fluid_velocity_term(jnp.array([0.0, 0.0, 2.0]), 1e100, 3), "overflows float64"),
    ],
)
def test_bad_values_raise_a_model_error_with_the_reason(call, message):
    with pytest.raises(es.ModelError, match=message):
        call()


@pytest.mark.parametrize("order", [0, 1, 3])
def test_checks_survive_jit_when_the_checked_value_does_not_reach_the_result(order):
    """At order 0 eps does not enter the result; the check is attached to the result, so it stays."""
    with pytest.raises(eqx.EquinoxRuntimeError, match="eps must be finite"):
        eqx.filter_jit(lambda e: es.sphere_velocity(1.0, e, order=order))(-0.1)
    with pytest.raises(eqx.EquinoxRuntimeError, match="eps must be finite"):
        eqx.filter_jit(
            lambda e: es.mean_velocity(
                es.SwimmerParams(e, 10.0, es.Sinusoid(10.0)), "closed", es.SwimmerConfig(order=order)
            )
        )(-1.0)


def test_huge_but_finite_inputs_give_finite_values_or_a_clear_error():
    far = es.fluid_velocity(jnp.array([0.0, 0.0, 1e200]), 1.0, 0.1)  # |z| >= 1e77 overflowed z^n r^-k before
    assert np.all(np.isfinite(far)) and 0 < float(far[2]) < 1e-199
    assert float(es.sphere_velocity(1e160, 0.0)) == 1e160  # eps = 0: the rigid velocity, not 0 * inf
    np.testing.assert_allclose(
        es.fluid_velocity(jnp.array([0.0, 0.0, 3.0]), 1e160, 0.0)[2],
        1e160 * float(es.fluid_velocity(jnp.array([0.0, 0.0, 3.0]), 1.0, 0.0)[2]),
        rtol=1e-14,
    )
    with pytest.raises(es.ModelError, match="overflows float64"):
        es.sphere_velocity(1e160, 1.0)


def test_expansion_warning_of_an_absurd_eps_f_does_not_overflow():
    with pytest.warns(es.ExpansionWarning, match=r"eps\*\|f\| = 1e\+80 .* ~1e320"):
        es.aspect_ratio(1.0, 1e80, order=3)  # (1e80)^4 overflowed the estimate (OverflowError) before


@pytest.mark.parametrize(
    "changes, message",
    [
        (dict(quadrature_points=1), "quadrature_points must be an integer >= 5"),
        (dict(quadrature_points=4), "quadrature_points must be an integer >= 5"),
        (dict(cycles=2.5), "cycles, steps_per_cycle"),
        (dict(cycles=True), "cycles, steps_per_cycle"),
        (dict(steps_per_cycle=0), "cycles, steps_per_cycle"),
        (dict(order=True), "order must be an integer"),
        (dict(orientation=True), "orientation"),
        (dict(faxen=1), "must be True or False"),
        (dict(rtol=float("nan")), "rtol and atol"),
        (dict(atol=float("inf")), "rtol and atol"),
        (
            dict(solver="kvaerno5", step="constant"),
            "implicit: its Newton iteration",
        ),  # diffrax failed deep inside
    ],
)
def test_bad_configuration_is_refused(changes, message):
    with pytest.raises(ValueError, match=message):
        es.SwimmerConfig(**changes)


def test_forcing_shapes_and_lists():
    np.testing.assert_array_equal(es.Fourier(10.0, [0.0, 0.1], [1.0, 0.0]).cos, jnp.array([0.0, 0.1]))
    with pytest.raises(ValueError, match="must both have shape"):
        es.Fourier(10.0, jnp.zeros((2, 3)), jnp.ones((2, 3)))
    with pytest.raises(ValueError, match="must both have shape"):
        es.Fourier(10.0, jnp.zeros(3), jnp.ones(4))
    with pytest.raises(ValueError, match="at least one harmonic"):
        es.Fourier(10.0, jnp.zeros(0), jnp.zeros(0))
    with pytest.raises(ValueError, match="scalar"):
        es.fluid_velocity(jnp.zeros((2, 3)) + 2.0, jnp.ones(2), 0.1)


def test_a_periodic_forcing_that_captures_a_traced_value_is_refused():
    """fn is static: a closure over a differentiated value is named, with Fourier as the way out."""

    def ubar(amplitude):
        forcing = es.Periodic(lambda t: amplitude * jnp.sin(10.0 * t), 10.0)
        return es.mean_velocity(es.SwimmerParams(0.1, 10.0, forcing), "quadrature")

    with pytest.raises(TypeError, match=r"captures a traced value.*Use Fourier"):
        jax.grad(ubar)(1.0)
    assert np.isfinite(float(ubar(1.0)))  # a concrete capture is fine


def test_warnings_follow_the_result_never_precede_an_error():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning before the error would surface instead of it
        with pytest.raises(es.ModelError, match="eps must be finite"):
            es.mean_velocity(es.SwimmerParams(jnp.inf, 10.0, es.Sinusoid(10.0)), "closed")
        with pytest.raises(es.ModelError, match="contact"):
            es.mean_velocity(es.SwimmerParams(0.1, 2.01, es.Sinusoid(10.0)), "ode")
