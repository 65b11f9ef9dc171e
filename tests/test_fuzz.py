"""Property-based tests of the public API (hypothesis), valid and invalid regions alike.

Every call either returns finite float64 values or raises the documented error (``ModelError``,
``ValueError``/``TypeError`` for static arguments): never a NaN, an inf, or a foreign exception. Beyond
finiteness, invariants: the mirror image, parity in f, linearity where the model is linear, gradients
against finite differences, and the methods' agreement. ``make test`` runs the small "ci" profile;
``make fuzz`` the "fuzz" profile (over 10,000 examples; see tests/conftest.py).
"""

from __future__ import annotations

import math
import warnings

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import elastoswim as es

pytestmark = pytest.mark.filterwarnings("ignore::elastoswim.ModelWarning")

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
anything = st.floats(width=64)  # NaN and inf included
moderate = st.floats(-3.0, 3.0, allow_nan=False)
small_eps = st.floats(0.0, 0.3, allow_nan=False)
variants = st.sampled_from(es.VARIANTS)
orders = st.integers(0, 3)


def nonnegative(x) -> bool:
    """``x >= 0`` as XLA sees it: subnormal numbers are flushed to zero on CPU, so -1e-313 counts as 0."""
    return x >= 0 or abs(x) < np.finfo(np.float64).tiny


def finite_or_refused(call):
    """The value of ``call()`` as NumPy, or None if it raised a documented error; fails on anything else."""
    try:
        value = call()
    except (es.ModelError, ValueError, TypeError, eqx.EquinoxRuntimeError):  # the last: inside a caller's jit
        return None
    leaves = [np.asarray(x) for x in jax.tree.leaves(value)]
    for leaf in leaves:
        assert leaf.dtype == np.float64 or leaf.dtype == bool, leaf.dtype
        assert np.all(np.isfinite(leaf)), leaf
    return value


points = (
    st.tuples(anything, anything, anything)
    | st.tuples(moderate, moderate, moderate)
    | st.tuples(st.integers(-5, 5), st.integers(-5, 5), st.integers(-5, 5))
)


@given(points, anything, anything, variants, orders)
def test_fluid_fields_are_finite_or_refused(x, f, eps, variant, order):
    x = jnp.asarray(x)
    for fn in (es.fluid_velocity, es.fluid_pressure):
        value = finite_or_refused(lambda: fn(x, f, eps, variant=variant, order=order))
        if value is not None:  # then the input was in the domain
            assert float(jnp.sum(x.astype(float) ** 2)) >= (1 - 1e-9) ** 2 and nonnegative(eps)


@given(points, anything, anything, variants, orders)
def test_solid_fields_are_finite_or_refused(X, f, eps, variant, order):
    X = jnp.asarray(X)
    for fn in (es.solid_displacement, es.solid_pressure):
        value = finite_or_refused(lambda: fn(X, f, eps, variant=variant, order=order))
        if value is not None:
            assert float(jnp.sum(X.astype(float) ** 2)) <= (1 + 1e-9) ** 2


@given(st.tuples(moderate, moderate, st.floats(1.1, 50.0)), st.floats(-2.0, 2.0), small_eps, variants)
def test_fluid_field_mirror_parity(x, f, eps, variant):
    """The mirror z -> -z (M = diag(1, 1, -1)) maps the sphere driven by f to the sphere driven by -f:
    v(M x, -f) = M v(x, f)."""
    x = jnp.asarray(x)
    mirror = jnp.array([1.0, 1.0, -1.0])
    v = es.fluid_velocity(x, f, eps, variant=variant)
    image = es.fluid_velocity(x * mirror, -f, eps, variant=variant)
    np.testing.assert_allclose(image, v * mirror, rtol=1e-12, atol=1e-14)


@given(
    st.tuples(moderate, moderate, st.floats(1.1, 50.0)), st.floats(-2.0, 2.0), st.floats(0.1, 5.0), variants
)
def test_rigid_field_is_linear_in_the_force(x, f, scale, variant):
    x = jnp.asarray(x)
    np.testing.assert_allclose(
        es.fluid_velocity(x, scale * f, 0.0, variant=variant),
        scale * es.fluid_velocity(x, f, 0.0, variant=variant),
        rtol=1e-12,
        atol=1e-15,
    )


@given(anything, anything, anything, variants, orders)
def test_sphere_and_shape_are_finite_or_refused(f, eps, theta, variant, order):
    u = finite_or_refused(lambda: es.sphere_velocity(f, eps, variant=variant, order=order))
    finite_or_refused(lambda: es.surface_radius(theta, f, eps, variant=variant, order=order))
    finite_or_refused(lambda: es.aspect_ratio(f, eps, variant=variant, order=order))
    if u is not None:
        minus = es.sphere_velocity(-f, eps, variant=variant, order=order)
        np.testing.assert_array_equal(minus, -u)  # odd in f, exactly


def _flow(y):
    return es.fluid_velocity_term(y, 1.0, 0)


_X0 = (0.0, 0.0, 4.0)
# Compiled once (an eager Faxen law is nested autodiff dispatched op by op: ~0.1 s a call).
_FAXEN = eqx.filter_jit(lambda c: es.faxen(_flow, jnp.asarray(_X0), c))
_DEFORMED = eqx.filter_jit(lambda d: es.faxen_deformed(_flow, jnp.asarray(_X0), d))
_PAPER = eqx.filter_jit(lambda f_b: es.faxen_paper_elastic(_flow, jnp.asarray(_X0), f_b, 0.1))


# Every new shape or dtype ``anything`` draws compiles the three laws again (~1-2 s): a quarter of the
# profile's examples here keeps `make fuzz` within its 10 minutes.
@settings(max_examples=max(10, settings.default.max_examples // 4))
@given(anything, anything, anything)
def test_faxen_laws_are_finite_or_refused(coeff, delta, f_b):
    """In a rigid sphere's flow at z = 4: Lap v_z = -3/z^3, d_zz v_z = 3/z^3 - 6/z^5, d_zz Lap v_z = -36/z^5
    (exact axial forms)."""
    z = _X0[2]
    v, lap, dzz, dzz_lap = 3 / (2 * z) - 1 / (2 * z**3), -3 / z**3, 3 / z**3 - 6 / z**5, -36 / z**5
    for fn, x, expected in (
        (_FAXEN, coeff, lambda c: v + c * lap),
        (_DEFORMED, delta, lambda d: v + (1 - d) * lap / 6 + d * dzz / 2 + d * dzz_lap / 20),
        (_PAPER, f_b, lambda f: v + (1 / 6 + 31 / 228 * 0.01 * f**2) * lap),
    ):
        value = finite_or_refused(lambda: fn(x))
        if value is not None:
            value = np.asarray(value).reshape(-1)[-1]
            assert abs(value - expected(x)) <= 1e-12 * (1 + abs(expected(x)))


# One compiled program per (method, config): the configurations are drawn from a fixed set.
CONFIGS = [es.SwimmerConfig(variant=v, actuation=a) for v in es.VARIANTS for a in ("force", "length")]
FAST = ("closed", "quadrature", "stroke")


def forcings():
    sinusoid = st.builds(es.Sinusoid, st.floats(0.2, 60.0), st.floats(-1.5, 1.5))
    fourier = st.builds(
        lambda nu, c, s: es.Fourier(nu, c, s),
        st.floats(0.2, 60.0),
        st.lists(st.floats(-0.8, 0.8), min_size=3, max_size=3),
        st.lists(st.floats(-0.8, 0.8), min_size=3, max_size=3),
    )
    return sinusoid | fourier


@given(anything, anything, anything, st.sampled_from((*FAST, "ode")), st.sampled_from(CONFIGS))
def test_mean_velocity_is_finite_or_refused_anywhere(eps, L, nu, method, config):
    def call():
        return es.mean_rates(es.SwimmerParams(eps, L, es.Sinusoid(nu)), method, config)

    rates = finite_or_refused(call)
    if rates is not None:
        assert nonnegative(eps) and L > 2 and nu > 0


@given(small_eps, st.floats(2.5, 60.0), forcings(), st.sampled_from(FAST), st.sampled_from(CONFIGS))
def test_mirror_image_of_any_swimmer(eps, L, forcing, method, config):
    p = es.SwimmerParams(eps, L, forcing)
    flipped = (
        es.Sinusoid(forcing.nu, -forcing.amplitude)
        if isinstance(forcing, es.Sinusoid)
        else es.Fourier(forcing.nu, -forcing.cos, -forcing.sin)
    )
    image = es.SwimmerParams(eps, L, flipped)
    rates = finite_or_refused(lambda: es.mean_rates(p, method, config))
    assume(rates is not None)  # contact: refused, nothing to compare
    mirrored = es.mean_rates(image, method, config.replace(orientation=-1))
    scale = 1e-12 * (1 + abs(float(rates.velocity))) * max(1.0, eps) ** 4
    assert abs(float(mirrored.velocity) + float(rates.velocity)) <= 1e-9 * abs(float(rates.velocity)) + scale
    assert (
        abs(float(mirrored.separation) - float(rates.separation))
        <= 1e-9 * abs(float(rates.separation)) + scale
    )


@given(st.floats(2.5, 60.0), forcings(), st.sampled_from((*FAST, "ode")), st.sampled_from(CONFIGS))
def test_rigid_spheres_do_not_swim(L, forcing, method, config):
    """eps = 0: identical rigid spheres; no method may report a velocity (the scallop theorem)."""
    rates = finite_or_refused(lambda: es.mean_rates(es.SwimmerParams(0.0, L, forcing), method, config))
    assume(rates is not None)
    assert abs(float(rates.velocity)) < 1e-15


@given(
    st.floats(0.01, 0.2),
    st.floats(8.0, 60.0),
    st.floats(2.0, 40.0),
    st.sampled_from(FAST),
    st.sampled_from(CONFIGS),
)
def test_gradients_match_finite_differences(eps, L, nu, method, config):
    assume(L - 4 / nu > 2.5)

    def fn(e, separation):
        return es.mean_velocity(es.SwimmerParams(e, separation, es.Sinusoid(nu)), method, config)

    def central(g, x, h):  # Richardson-extrapolated central difference: O(h^4), round-off ~1e-17 / h
        d = [(g(x + k) - g(x - k)) / (2 * k) for k in (h, h / 2)]
        return (4 * float(d[1]) - float(d[0])) / 3

    for mode in ("forward", "reverse"):  # each compiled once per (method, config): no retrace per example
        _, grad = es.mean_velocity_grad(
            es.SwimmerParams(eps, L, es.Sinusoid(nu)), method, config, mode=mode, wrt=("eps", "L")
        )
    fd = (central(lambda e: fn(e, L), eps, 1e-2 * eps), central(lambda x: fn(eps, x), L, 1e-2 * L))
    # Ubar carries an absolute round-off ~1e-17 (its O(f) parts cancel): the difference quotient ~1e-17 / h.
    for g, d, h in zip((grad["eps"], grad["L"]), fd, (1e-2 * eps, 1e-2 * L), strict=True):
        assert abs(float(g) - d) <= 1e-6 * abs(d) + 1e-16 / h


@given(st.floats(0.01, 0.2), st.floats(10.0, 60.0), st.floats(10.0, 40.0), st.sampled_from(CONFIGS))
def test_methods_agree_within_their_model_errors(eps, L, nu, config):
    """ "stroke" is the best cheap estimate of the ODE: within its second-order remainder; the fixed-L
    quadrature within the first order of stroke/L (the stroke ~ 2/nu), plus the eps^2 terms it drops."""
    p = es.SwimmerParams(eps, L, es.Sinusoid(nu))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ode, stroke, quadrature = (
            float(es.mean_velocity(p, m, config)) for m in ("ode", "stroke", "quadrature")
        )
    d = 4 / nu / L  # the stroke relative to L
    assert abs(stroke - ode) <= (d**2 + 1e-3 * eps) * abs(ode) + 1e-15
    # the fixed-L quadrature drops the stroke at first order, and with it the sliding surface's rate term
    # (O(eps nu)) meeting the stroke: 2.3 % of Ubar at eps nu = 4.25, d = 0.012 (found by `make fuzz`)
    sliding = eps * nu * d if config.sliding and config.variant == "consistent" else 0.0
    assert abs(quadrature - ode) <= (3 * d + sliding) * abs(ode) + 1e-15


@given(
    st.floats(1.5, 3.0),
    st.floats(0.0, 1.0),
    st.floats(0.3, 5.0),
    st.floats(-0.3, 0.3),
    st.sampled_from(FAST),
    st.sampled_from(["paper", "consistent"]),
)
def test_contact_between_samples_is_never_missed(closest, offset, nu, second, method, variant):
    """A length stroke whose closest approach lies anywhere between the quadrature's samples, with a second
    harmonic to move it off the symmetric points: the closest approach found is the stroke's own (within
    a dense grid's resolution), and the fast methods refuse exactly the strokes that reach contact."""
    from elastoswim.forcing import closest_approach

    L, points = 10.0, 64
    phi = offset * 2 * np.pi / points
    a = (L - closest) * nu / (2 * (np.cos(phi) + 1))
    forcing = es.Fourier(nu, jnp.array([a * np.sin(phi), 0.0]), jnp.array([a * np.cos(phi), second]))
    dense = jnp.linspace(0.0, float(forcing.period), 20001)
    dense_min = float(jnp.min(L - 2 * forcing.integral(dense)))
    found = float(closest_approach(forcing, L, 1.0, points))
    assert dense_min - 1e-6 <= found <= dense_min + 1e-12
    config = es.SwimmerConfig(variant=variant, actuation="length")
    value = finite_or_refused(lambda: es.mean_velocity(es.SwimmerParams(0.05, L, forcing), method, config))
    assert (value is None) == (found <= 2.0 + 1e-9)


@given(st.floats(1.0, 6.0), st.floats(5.0, 50.0), st.sampled_from(["paper", "consistent"]))
def test_huge_separations_are_resolved_or_warned(log_L, nu, variant):
    """Up to L = 1e6 the default adaptive ODE either agrees with "stroke" (the ODE's own model under length
    actuation, with no time steps) to 1e-3, or warns that its absolute tolerance cannot resolve Ubar."""
    p = es.SwimmerParams(0.1, 10.0**log_L, es.Sinusoid(nu))
    config = es.SwimmerConfig(variant=variant, actuation="length")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ode = float(es.mean_velocity(p, "ode", config))
    exact = float(es.mean_velocity(p, "stroke", config))
    warned = any(issubclass(w.category, es.ResolutionWarning) for w in caught)
    assert warned or abs(ode - exact) <= 1e-3 * abs(exact), (ode, exact)


@given(st.floats(2.6, 12.0), st.floats(0.4, 20.0), st.sampled_from(["paper", "consistent"]))
def test_first_reflection_warning_is_judged_over_the_stroke(L, nu, variant):
    """Under length actuation the spheres come to ``L - 4/nu``: the warning fires exactly when that closest
    approach (not the rest separation) is below the first reflection's 1 % limit."""
    from elastoswim.rigid_pair import REFLECTION_LIMIT

    closest = L - 4 / nu
    assume(closest > 2.05 and abs(closest - REFLECTION_LIMIT) > 1e-6)
    p = es.SwimmerParams(0.05, L, es.Sinusoid(nu))
    config = es.SwimmerConfig(variant=variant, actuation="length")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        es.mean_velocity(p, "closed", config)
    warned = any(issubclass(w.category, es.FirstReflectionWarning) for w in caught)
    assert warned == (closest < REFLECTION_LIMIT), (L, nu, closest)


def test_the_fuzz_profiles_are_registered():
    assert settings.get_profile("ci").max_examples < settings.get_profile("fuzz").max_examples
    assert math.isfinite(settings.get_profile("fuzz").max_examples)
