"""Surface shape: the paper's geometric relations, the exact geometry, volume and aspect ratio."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from calculus import fitted_slope, on_points, sphere_point, spherical_basis, taylor

import elastoswim as es
from elastoswim import constants as c
from elastoswim._poly import evaluate_in_c

F = 0.7
THETAS = jnp.linspace(0.15, np.pi - 0.15, 9)
TOL = 1e-13  # polynomials of O(1) evaluated and differentiated once or twice


def _spherical_displacement(n, theta):
    """(u_r^(n), u_theta^(n)) at the material point of the unit sphere at polar angle theta."""
    X = sphere_point(theta)
    e_r, e_th = spherical_basis(X)
    u = es.solid_displacement_term(X, F, n)
    return u @ e_r, u @ e_th


def test_paper_second_order_geometric_relation():
    """``s^(2) = u_r^(2) + (u_theta^(1))^2 / 2`` at r = 1 (paper section 2)."""

    def mismatch(theta):
        ur2, _ = _spherical_displacement(2, theta)
        _, ut1 = _spherical_displacement(1, theta)
        return ur2 + ut1**2 / 2 - es.surface_shape_term(theta, F, 2)

    assert np.max(np.abs(on_points(mismatch, THETAS))) < TOL


def test_paper_third_order_geometric_relation():
    """``s^(3) = u_r^(3) + u_theta^(1) u_theta^(2)`` at r = 1 gives the printed -(2777/1824) f^3 C^3."""

    def mismatch(theta):
        ur3, _ = _spherical_displacement(3, theta)
        _, ut1 = _spherical_displacement(1, theta)
        _, ut2 = _spherical_displacement(2, theta)
        return ur3 + ut1 * ut2 - es.surface_shape_term(theta, F, 3)

    assert np.max(np.abs(on_points(mismatch, THETAS))) < TOL


def _radius_error(theta_material, eps, shape3):
    """Exact deformed radius minus ``1 + eps^2 s^(2) + eps^3 s^(3)`` at the spatial angle."""
    X = sphere_point(theta_material)
    x = X + es.solid_displacement(X, F, eps)
    rho = jnp.sqrt(x[0] ** 2 + x[1] ** 2)
    theta = jnp.arctan2(rho, x[2])
    model = (
        1
        + eps**2 * es.surface_shape_term(theta, F, 2)
        + eps**3 * F**3 * evaluate_in_c(shape3, jnp.cos(theta))
    )
    return jnp.linalg.norm(x) - model


def test_exact_geometry_needs_the_angle_shift_at_third_order():
    """The printed s^(3) drops ``-u_theta^(1) ds^(2)/dtheta``; with it the error is O(eps^4) (docs/physics.md section 1.2)."""
    printed, shifted = c.PAPER.shape[3], c.SHAPE3_PAPER_FIELDS_WITH_ANGLE_SHIFT
    for n in range(4):
        coefficient = on_points(lambda t: taylor(lambda e: _radius_error(t, e, shifted), n)(), THETAS)
        assert np.max(np.abs(coefficient)) < 1e-12
    third = on_points(lambda t: taylor(lambda e: _radius_error(t, e, printed), 3)(), THETAS)
    assert np.max(np.abs(third)) > 1e-2  # an O(f^3) slip, not round-off
    for n in range(3):
        lower = on_points(lambda t: taylor(lambda e: _radius_error(t, e, printed), n)(), THETAS)
        assert np.max(np.abs(lower)) < 1e-12


def _volume(eps, variant):
    nodes, weights = np.polynomial.legendre.leggauss(16)  # exact for r_s^3, a polynomial in C
    theta = jnp.arccos(jnp.asarray(nodes))
    radius = es.surface_radius(theta, F, eps, variant=variant)
    return 2 * np.pi / 3 * jnp.sum(jnp.asarray(weights) * radius**3)


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_volume_is_conserved_to_third_order(variant):
    eps = np.geomspace(1e-2, 1e-1, 6)
    deviation = [_volume(e, variant) / (4 * np.pi / 3) - 1 for e in eps]
    # No P0 mode at orders 2, 3: the first volume change is 3 <s2^2> eps^4 (fitted slope 4).
    assert abs(fitted_slope(eps, deviation) - 4) < 0.05


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_aspect_ratio_to_second_order(variant):
    coefficient = float(c.VARIANTS[variant].aspect2)
    eps = np.geomspace(1e-2, 1e-1, 6)
    error = [es.aspect_ratio(F, e, variant=variant) - (1 - coefficient * F**2 * e**2) for e in eps]
    assert abs(fitted_slope(eps, error) - 4) < 0.05  # the next term is O(eps^4)


def test_shape_is_a_pure_legendre_sum_with_the_stated_modes():
    C = jnp.linspace(-1, 1, 11)
    theta = jnp.arccos(C)
    P2, P3 = (3 * C**2 - 1) / 2, (5 * C**3 - 3 * C) / 2
    np.testing.assert_allclose(es.surface_shape_term(theta, F, 2), -31 / 76 * F**2 * P2, atol=TOL)
    np.testing.assert_allclose(es.surface_shape_term(theta, F, 3), -2777 / 1824 * F**3 * C**3, atol=TOL)
    np.testing.assert_allclose(
        es.surface_shape_term(theta, F, 2, variant="consistent"), -37 / 76 * F**2 * P2, atol=TOL
    )
    np.testing.assert_allclose(
        es.surface_shape_term(theta, F, 3, variant="consistent"), -1213 / 50160 * F**3 * P3, atol=TOL
    )
    assert np.all(es.surface_shape_term(theta, F, 1) == 0)
    np.testing.assert_allclose(es.surface_radius(theta, F, 0.3, order=1), 1.0)


def test_paper_figure_one_shape_is_egg_like():
    """f = 1, eps = 0.45: flattened at the front (theta = 0), rounder at the back."""
    front, back = es.surface_radius(jnp.array([0.0, np.pi]), 1.0, 0.45)
    assert front < back
    assert jax.grad(lambda t: es.surface_radius(t, 1.0, 0.45))(0.0) == 0.0
