"""B's shape at finite frequency (``SwimmerConfig(dynamics="relaxing")``; docs/physics.md section 2.6).

Checked: the filter against the harmonic response it stands for, the derived frequency response of the
swimming ``G(nu eps) = 1/(1 + (3/2 nu eps)^2)`` and of the drift, the quasi-static limit (to round-off, and
the approach to it fitted: second order in nu eps, no first-order term), every method against the ODE,
gradients against finite differences, and the warnings.
"""

import warnings

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim.constants import RELAXATION_P2, RELAXATION_SLIDING
from elastoswim.relaxation import relax, shape_gain

RELAXING = es.SwimmerConfig(variant="consistent", dynamics="relaxing")
QUASI_STATIC = RELAXING.replace(dynamics="quasi-static")
# the leading O(eps/L^2) term alone: order 1 and the far field
LEADING = dict(order=1, far_field=True)
pytestmark = pytest.mark.filterwarnings("ignore::elastoswim.ModelWarning")


def test_the_filter_is_the_harmonic_response_of_each_harmonic():
    nu, eps = 1.7, 0.3
    forcing = es.Fourier(nu, jnp.array([0.3, -0.2, 0.1]), jnp.array([1.0, 0.4, -0.25]))
    n = 32
    relaxed = relax(forcing(jnp.arange(n) * (forcing.period / n)), nu, eps)
    t = jnp.linspace(0.0, 3.0, 7)
    tau2, tau1 = float(RELAXATION_P2) * eps, float(RELAXATION_SLIDING) * eps
    k = np.arange(1, 4)
    complex_amplitude = np.asarray(forcing.cos) - 1j * np.asarray(forcing.sin)  # f = Re(F e^{i k nu t})
    phase = np.exp(1j * np.outer(np.asarray(t), k * nu))
    shape = np.real(phase @ (complex_amplitude / (1 + 1j * k * nu * tau2)))
    rate = np.real(phase @ (complex_amplitude * 1j * k * nu / (1 + 1j * k * nu * tau1)))
    phi, r = jax.vmap(relaxed)(t)
    np.testing.assert_allclose(phi, shape, atol=1e-14)
    np.testing.assert_allclose(r, rate, atol=1e-13)
    # eps = 0: the force itself and its derivative, exactly
    still = relax(forcing(jnp.arange(n) * (forcing.period / n)), nu, 0.0)
    phi0, r0 = jax.vmap(still)(t)
    np.testing.assert_allclose(phi0, forcing(t), atol=1e-14)
    np.testing.assert_allclose(r0, forcing.derivative(t), atol=1e-13)
    # the sliding displacement is the rate's integral
    shift = jax.vmap(relaxed.rate_integral)(t)
    assert float(shift[0]) == 0.0
    fine = jnp.linspace(0.0, float(t[-1]), 4001)
    rate = np.asarray(jax.vmap(relaxed)(fine)[1])
    trapezoid = float(np.sum(rate[1:] + rate[:-1]) / 2 * (fine[1] - fine[0]))  # (np.trapezoid needs numpy 2)
    np.testing.assert_allclose(float(shift[-1]), trapezoid, atol=1e-6)


@pytest.mark.parametrize("nu_eps", [0.05, 0.3, 1.0, 3.0])
def test_leading_swimming_falls_as_the_derived_frequency_response(nu_eps):
    """``Ubar = (3/16)(eps/L^2) G(nu eps)`` for the sinusoid, exactly at the leading order in eps and 1/L."""
    eps = 0.05
    p = es.SwimmerParams(eps, 40.0, es.Sinusoid(nu_eps / eps))
    relaxing = float(es.mean_velocity(p, "closed", RELAXING.replace(**LEADING)))
    quasi_static = float(es.mean_velocity(p, "closed", QUASI_STATIC.replace(**LEADING)))
    np.testing.assert_allclose(quasi_static, 3 / 16 * eps / 40.0**2, rtol=1e-13)
    np.testing.assert_allclose(relaxing / quasi_static, shape_gain(nu_eps), rtol=1e-12)
    # and by harmonics: each filtered alone
    forcing = es.Fourier(nu_eps / eps, jnp.array([0.2, 0.0, 0.5]), jnp.array([1.0, -0.6, 0.0]))
    q = es.SwimmerParams(eps, 40.0, forcing)
    power = np.asarray(forcing.cos) ** 2 + np.asarray(forcing.sin) ** 2
    expected = 3 / 8 * eps / 40.0**2 * np.sum(power / 2 * shape_gain(np.arange(1, 4) * nu_eps))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        value = float(es.mean_velocity(q, "closed", RELAXING.replace(**LEADING)))
    # B's O(eps^2) self drift <f^3> is not in the leading order: order=1
    np.testing.assert_allclose(value, expected, rtol=1e-12)


def test_drift_falls_as_both_relaxations():
    """Force actuation: ``d<L>/dt = (eps/L^2) sum (a^2 + b^2)/2 [(3/4) G_2 + G_1]``, the deformation's
    share relaxing with tau_2 and the sliding surface's with tau_1 (at nu eps -> 0, (7/8) eps/L^2)."""
    eps, L = 0.05, 1000.0  # far enough for the slowest frequency's stroke, 4/nu = 20
    for nu_eps in (0.01, 0.5, 2.0):
        p = es.SwimmerParams(eps, L, es.Sinusoid(nu_eps / eps))
        drift = float(es.mean_rates(p, "closed", RELAXING.replace(**LEADING)).separation)
        g2 = 1 / (1 + (float(RELAXATION_P2) * nu_eps) ** 2)
        g1 = 1 / (1 + (float(RELAXATION_SLIDING) * nu_eps) ** 2)
        np.testing.assert_allclose(drift, eps / L**2 / 2 * (0.75 * g2 + g1), rtol=1e-10)


@pytest.mark.parametrize("actuation", ["force", "length"])
def test_quasi_static_limit_is_reached_at_second_order(actuation):
    """The relaxing model equals the quasi-static one to round-off as nu eps -> 0, and approaches it as
    (nu eps)^2 (fitted slope): no first-order term, the sliding term being already the first Taylor term
    of the sliding surface's relaxation. (nu eps falls with eps at a fixed stroke.)"""
    config = RELAXING.replace(actuation=actuation)
    nu, L = 5.0, 20.0

    def relative(eps):
        p = es.SwimmerParams(eps, L, es.Sinusoid(nu))
        return (
            float(es.mean_velocity(p, "quadrature", config))
            / float(es.mean_velocity(p, "quadrature", config.replace(dynamics="quasi-static")))
            - 1
        )

    assert abs(relative(1e-9)) < 1e-12
    eps = np.array([0.008, 0.016, 0.032])
    slope = np.polyfit(np.log(eps), np.log(np.abs([relative(e) for e in eps])), 1)[0]
    assert 1.9 < slope < 2.1, slope


@pytest.mark.parametrize("actuation", [pytest.param("force", marks=pytest.mark.slow), "length"])
def test_every_method_agrees_with_the_ode_at_finite_frequency(actuation):
    """Each method's relaxed Ubar over its quasi-static one is the ODE's (the methods' own stroke and far-field
    approximations cancel in the ratio), and under length actuation "stroke" is the ODE's model exactly."""
    config = RELAXING.replace(actuation=actuation)
    p = es.SwimmerParams(0.1, 20.0, es.Sinusoid(5.0))  # nu eps = 0.5: G = 0.64

    def ratio(method):
        value = float(es.mean_velocity(p, method, config))
        return value, value / float(es.mean_velocity(p, method, config.replace(dynamics="quasi-static")))

    ode, ode_ratio = ratio("ode")
    assert abs(ode_ratio - shape_gain(0.5)) < 0.02
    for method in ("closed", "quadrature", "stroke"):
        value, method_ratio = ratio(method)
        np.testing.assert_allclose(method_ratio, ode_ratio, rtol=1e-2)
        if method == "stroke" and actuation == "length":
            np.testing.assert_allclose(value, ode, rtol=1e-8)


def test_calibrated_variant_relaxes_too():
    config = es.SwimmerConfig(variant="calibrated", dynamics="relaxing")
    p = es.SwimmerParams(0.1, 8.0, es.Sinusoid(10.0))
    ratio = float(es.mean_velocity(p, "closed", config)) / float(
        es.mean_velocity(p, "closed", config.replace(dynamics="quasi-static"))
    )
    assert abs(ratio - shape_gain(1.0)) < 0.05


@pytest.mark.parametrize("method", ["closed", "ode"])
def test_gradients_match_finite_differences(method):
    p = es.SwimmerParams(0.1, 12.0, es.Sinusoid(5.0))
    value, grad = es.mean_velocity_grad(p, method, RELAXING, wrt=("eps", "forcing.nu"))
    reverse = jax.grad(lambda q: es.mean_velocity(q, method, RELAXING))(p)
    for path, h in (("eps", 1e-6), ("forcing.nu", 1e-5)):
        leaf = es.params.params_leaf(p, path)
        up, down = (
            float(es.mean_velocity(es.params.with_leaves(p, [path], [leaf + d]), method, RELAXING))
            for d in (h, -h)
        )
        np.testing.assert_allclose(float(grad[path]), (up - down) / (2 * h), rtol=1e-6)
    np.testing.assert_allclose(float(reverse.eps), float(grad["eps"]), rtol=1e-10)
    assert float(value) > 0


def test_frequency_warnings_give_the_estimated_error():
    fast = es.SwimmerParams(0.1, 20.0, es.Sinusoid(10.0))  # nu eps = 1
    with pytest.warns(es.FrequencyWarning, match=r"nu eps = 1 .* ~6\.9e-01"):
        es.mean_velocity(fast, "closed", QUASI_STATIC)
    with pytest.warns(es.FrequencyWarning, match="quasi-static"):
        es.mean_velocity(fast, "closed", es.SwimmerConfig(variant="paper"))
    # the relaxing model at nu eps = 1: its quasi-static higher orders, (eps f)^2 (1/G - 1) = 2.25e-2
    with pytest.warns(es.FrequencyWarning, match=r"~2\.[23]e-02"):
        es.mean_velocity(fast, "closed", RELAXING)
    slow = es.SwimmerParams(0.1, 20.0, es.Sinusoid(0.5))  # nu eps = 0.05
    with warnings.catch_warnings():
        warnings.simplefilter("error", es.FrequencyWarning)
        es.mean_velocity(slow, "closed", QUASI_STATIC)
        es.mean_velocity(fast, "closed", RELAXING.replace(order=1))


def test_choose_method_reports_the_quasi_static_error():
    p = es.SwimmerParams(0.1, 20.0, es.Sinusoid(10.0))
    with pytest.warns(es.ModelWarning, match="quasi-static solid"):
        choice = es.choose_method(p, 1e-2, QUASI_STATIC.replace(actuation="length"))
    np.testing.assert_allclose(choice.model_errors["quasi-static solid"], 1 - shape_gain(1.0), rtol=1e-6)
    relaxing = es.choose_method(p, 1e-1, RELAXING.replace(actuation="length"))
    assert relaxing.model_errors["quasi-static solid"] < 0.03


def test_bad_configurations_are_refused():
    with pytest.raises(ValueError, match="relaxing"):
        es.SwimmerConfig(variant="paper", dynamics="relaxing")
    with pytest.raises(ValueError, match="dynamics must be"):
        es.SwimmerConfig(dynamics="viscoelastic")
    from elastoswim.scene import Scene

    with pytest.raises(ValueError, match="relaxing"):
        Scene(("rigid", "rigid", "elastic"), ("length", "length"), RELAXING)
