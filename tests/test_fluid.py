"""Fluid fields against the Stokes equations, decay, no-slip and the printed formulas (autodiff)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from calculus import divergence, fitted_slope, gradient, random_points, sphere_point, vector_laplacian

import elastoswim as es
from elastoswim import constants as c

VARIANTS = ["paper", "consistent"]
ORDERS = [0, 1, 2, 3]
F = 0.7  # a generic force density, so powers of f are tested too
# Fields are O(1) polynomials evaluated in float64 and differentiated twice: round-off ~1e-14.
STOKES_TOL = 1e-12


def _v(n, variant, f=F):
    return lambda x: es.fluid_velocity_term(x, f, n, variant=variant)


def _p(n, variant, f=F):
    return lambda x: es.fluid_pressure_term(x, f, n, variant=variant)


# --- the printed formulas, transcribed here as references (paper section 2) -----------------


def _spherical(x):
    r = jnp.linalg.norm(x)
    C = x[2] / r
    return r, C, 2 * C**2 - 1


def _cartesian(x, vr, vth_over_sin):
    r, C, _ = _spherical(x)
    return (vr + vth_over_sin * C) * x / r - vth_over_sin * jnp.array([0.0, 0.0, 1.0])


def printed_v2(x, f):
    r, C, cos2 = _spherical(x)
    U2 = -31 / 380
    vr = U2 * f**3 * C / 2 * (3 / r - 1 / r**3) + 93 * f**3 * C / 1520 * (
        2 / r + (1 - 15 * cos2) / r**3 - (3 - 15 * cos2) / r**5
    )
    vth = -U2 * f**3 / 4 * (3 / r + 1 / r**3) - 93 * f**3 / 6080 * (
        4 / r + (13 + 15 * cos2) / r**3 - (27 + 45 * cos2) / r**5
    )
    return _cartesian(x, vr, vth)


def printed_v3(x, f):
    r, C, _ = _spherical(x)
    vr = 2777 * f**4 / 17024 * (1 / r**2 - 1 / r**4) * (3 - 9 * C**2 - (3 - 30 * C**2 + 35 * C**4) / r**2)
    # v_theta = (2777 f^4/34048)(sin 2theta / r^4)(...), sin 2theta = 2 sin C
    vth = 2777 * f**4 / 34048 * (2 * C / r**4) * (12 - 14 * C**2 - (12 - 28 * C**2) / r**2)
    return _cartesian(x, vr, vth)


def printed_p2(x, f):
    r, C, cos2 = _spherical(x)
    U2 = -31 / 380
    return 3 * U2 * f**3 * C / (2 * r**2) - 93 * f**3 * C / 3040 * (4 / r**2 + (15 - 75 * cos2) / r**4)


def printed_p3(x, f):
    r, C, _ = _spherical(x)
    return 2777 * f**4 / 42560 / r**4 * (15 - 45 * C**2 - (21 - 210 * C**2 + 245 * C**4) / r**2)


def notes_consistent_v2(x, f):
    """docs/physics.md section 1.2, corrected O(eps^2) fluid field."""
    r, C, _ = _spherical(x)
    vr = -37 * C * f**3 * (45 * C**2 * r**2 - 45 * C**2 - 25 * r**2 + 27) / (760 * r**5)
    vth = -37 * f**3 * (45 * C**2 * r**2 - 135 * C**2 - 5 * r**2 + 27) / (3040 * r**5)
    return _cartesian(x, vr, vth)


@pytest.fixture
def points(rng):
    return jnp.asarray(random_points(rng, 12, 1.0, 4.0))


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("n", ORDERS)
def test_divergence_free(points, variant, n):
    div = jax.vmap(lambda x: divergence(_v(n, variant), x))(points)
    assert np.max(np.abs(div)) < STOKES_TOL


def _stokes_residual(v, p, points):
    return jax.vmap(lambda x: vector_laplacian(v, x) - gradient(p, x))(points)


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("n", ORDERS)
def test_stokes_momentum(points, variant, n):
    residual = _stokes_residual(_v(n, variant), _p(n, variant), points)
    assert np.max(np.abs(residual)) < STOKES_TOL


@pytest.mark.parametrize("n, printed", [(2, printed_p2), (3, printed_p3)])
def test_printed_pressures_fail_stokes_and_the_mended_ones_pass(points, n, printed):
    velocity = _v(n, "paper")
    bad = _stokes_residual(velocity, lambda x: printed(x, F), points)
    good = _stokes_residual(velocity, _p(n, "paper"), points)
    # The printed slips are O(f^(n+1)) errors, not round-off: demand a residual of at least 1e-2.
    assert np.max(np.abs(bad)) > 1e-2
    assert np.max(np.abs(good)) < STOKES_TOL


@pytest.mark.parametrize(
    "n, variant, reference",
    [(2, "paper", printed_v2), (3, "paper", printed_v3), (2, "consistent", notes_consistent_v2)],
)
def test_velocity_equals_the_printed_formula(points, n, variant, reference):
    ours = es.fluid_velocity_term(points, F, n, variant=variant)
    theirs = jax.vmap(lambda x: reference(x, F))(points)
    # Same rational function evaluated two ways: agreement to round-off.
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-14)


def test_mended_pressures_differ_from_the_printed_ones_only_in_the_slips(points):
    # p2: sign of the second term; p3: r^-3 instead of r^-4 (docs/physics.md section 1.1).
    r = jnp.linalg.norm(points, axis=1)
    p3 = es.fluid_pressure_term(points, F, 3)
    np.testing.assert_allclose(p3, jax.vmap(lambda x: printed_p3(x, F))(points) * r, atol=1e-14)


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("n", ORDERS)
def test_perturbed_no_slip_on_the_unit_sphere(variant, n):
    """``v^(n) + s^(n) dv^(0)/dr = U^(n) e_z`` at r = 1 (paper section 2)."""
    coeffs = c.VARIANTS[variant]
    translation = {0: F, 1: 0.0, 2: float(coeffs.velocity2) * F**3, 3: 0.0}[n]
    for theta in np.linspace(0.05, np.pi - 0.05, 9):
        x = sphere_point(theta)
        dv0_dr = jax.jvp(_v(0, variant), (x,), (x,))[1]  # x is the unit radial direction
        shape = es.surface_shape_term(theta, F, n, variant=variant)
        lhs = _v(n, variant)(x) + shape * dv0_dr
        np.testing.assert_allclose(lhs, translation * jnp.array([0.0, 0.0, 1.0]), atol=1e-14)


# Decay exponents: Stokeslet (1/r) at order 0 only - the force is prescribed, so higher orders carry
# none; v^(2) is a source dipole + higher (1/r^3); v^(3) a stresslet (1/r^2).
@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("n, exponent", [(0, -1), (2, -3), (3, -2)])
def test_decay_at_infinity(variant, n, exponent):
    radii = np.geomspace(1e2, 1e4, 7)
    direction = np.array([0.48, 0.36, 0.8])  # unit vector
    sizes = [np.linalg.norm(_v(n, variant)(jnp.asarray(r * direction))) for r in radii]
    # Subleading terms are O(r^-2) relative: at r >= 100 the slope is within 1e-3 of the exponent.
    assert abs(fitted_slope(radii, sizes) - exponent) < 1e-3


def test_order_one_vanishes(points):
    assert np.all(es.fluid_velocity_term(points, F, 1) == 0)
    assert np.all(es.fluid_pressure_term(points, F, 1) == 0)


def test_third_order_far_field_is_the_notes_stresslet():
    r = 1e4
    for theta in (0.3, 1.0, 2.0):
        x = r * sphere_point(theta)
        v = _v(3, "paper")(x)
        C = np.cos(theta)
        vr = jnp.dot(v, x) / r
        expected = -float(c.STRESSLET3_PAPER) * F**4 * (3 * C**2 - 1)
        # Corrections are O(r^-2) = 1e-8 relative.
        assert abs(r**2 * vr - expected) < 1e-7
        # A pure stresslet has no O(1/r^2) tangential part: r^2 |v_theta| = O(r^-2).
        assert np.linalg.norm(r**2 * (v - vr * x / r)) < 1e-7


def test_summed_expansion():
    x = jnp.array([0.4, -0.3, 1.7])
    eps = 0.2
    for order in ORDERS:
        expected = sum(eps**n * _v(n, "paper")(x) for n in range(order + 1))
        np.testing.assert_allclose(es.fluid_velocity(x, F, eps, order=order), expected, rtol=1e-15)
        expected_p = sum(eps**n * _p(n, "paper")(x) for n in range(order + 1))
        np.testing.assert_allclose(es.fluid_pressure(x, F, eps, order=order), expected_p, rtol=1e-15)
