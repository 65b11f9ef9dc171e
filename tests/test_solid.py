"""Solid fields: the paper's own equations hold; the correct finite-strain balance does not (docs/physics.md section 1.2)."""

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from calculus import (
    cofactor,
    gradient_tensor,
    on_points,
    random_points,
    sphere_point,
    spherical_basis,
    taylor,
    tensor_divergence,
)

import elastoswim as es
from elastoswim import constants as c

F = 0.7
# Polynomial fields of O(1) size differentiated twice (and in eps up to three times): round-off ~1e-13.
TOL = 1e-11
E_Z = jnp.array([0.0, 0.0, 1.0])


def displacement(X, eps, order=3):
    return es.solid_displacement(X, F, eps, order=order)


def deformation_gradient(X, eps):
    return jnp.eye(3) + gradient_tensor(lambda Y: displacement(Y, eps), X)


def cauchy_stress(X, eps):
    """Solid stress in the solid's scaling, ``-p I + F F^T - I`` (paper section 2)."""
    Fg = deformation_gradient(X, eps)
    return -es.solid_pressure(X, F, eps) * jnp.eye(3) + Fg @ Fg.T - jnp.eye(3)


def body_force(eps):
    return float(c.BODY_FORCE) * eps * F * E_Z


def paper_balance(X, eps):
    """The paper's balance: material divergence of the Cauchy stress plus the body force."""
    return tensor_divergence(lambda Y: cauchy_stress(Y, eps), X) + body_force(eps)


def piola_balance(X, eps):
    """The correct balance: ``Div_X(sigma . cof F) + b`` (docs/physics.md section 1.2)."""

    def piola(Y):
        Fg = deformation_gradient(Y, eps)
        return cauchy_stress(Y, eps) @ cofactor(Fg)

    return tensor_divergence(piola, X) + body_force(eps)


@pytest.fixture
def material_points(rng):
    return jnp.asarray(random_points(rng, 6, 0.05, 1.0))


@pytest.mark.parametrize("n", [1, 2, 3])
def test_paper_momentum_balance_holds_at_each_order(material_points, n):
    residual = on_points(lambda X: taylor(lambda e: paper_balance(X, e), n)(), material_points)
    assert np.max(np.abs(residual)) < TOL


@pytest.mark.parametrize("n", [1, 2, 3])
def test_incompressible_to_third_order(material_points, n):
    """``det F = 1 + O(eps^4)``: the paper's incompressibility conditions at orders 1-3."""
    coefficient = on_points(
        lambda X: taylor(lambda e: jnp.linalg.det(deformation_gradient(X, e)), n)(), material_points
    )
    assert np.max(np.abs(coefficient)) < TOL


def test_piola_balance_fails_at_second_order_with_the_notes_residual(material_points):
    first = on_points(lambda X: taylor(lambda e: piola_balance(X, e), 1)(), material_points)
    second = on_points(lambda X: taylor(lambda e: piola_balance(X, e), 2)(), material_points)
    assert np.max(np.abs(first)) < TOL  # at O(eps) both balances are linear elasticity
    expected = float(c.PIOLA_RESIDUAL2_PAPER) * F**2 * material_points * jnp.array([[1.0, 1.0, 0.0]])
    np.testing.assert_allclose(second, expected, atol=TOL)


def _solid_stress_term(n):
    """The paper's sigma_s^(n) as the eps^n coefficient of -p I + F F^T - I."""
    return lambda X: taylor(lambda e: cauchy_stress(X, e), n)()


def _fluid_stress_term(n):
    def sigma(x):
        grad = gradient_tensor(lambda y: es.fluid_velocity_term(y, F, n), x)
        return -es.fluid_pressure_term(x, F, n) * jnp.eye(3) + grad + grad.T

    return sigma


def _components(sigma, x):
    e_r, e_th = spherical_basis(x)
    s = sigma(x)
    return jnp.array([e_r @ s @ e_r, e_r @ s @ e_th, e_th @ s @ e_th])


def _radial_derivative(sigma, x):
    e_r, e_th = spherical_basis(x)
    ds = jax.jvp(sigma, (x,), (e_r,))[1]
    return jnp.array([e_r @ ds @ e_r, e_r @ ds @ e_th])


THETAS = jnp.linspace(0.1, np.pi - 0.1, 7)


@pytest.mark.parametrize("n", [1, 2])
def test_paper_interface_conditions_orders_one_and_two(n):
    """``sigma_s^(n) . e_r = sigma_f^(n-1) . e_r`` on r = 1 (rr and r-theta components)."""

    def mismatch(theta):
        x = sphere_point(theta)
        return _components(_solid_stress_term(n), x)[:2] - _components(_fluid_stress_term(n - 1), x)[:2]

    assert np.max(np.abs(on_points(mismatch, THETAS))) < TOL


def test_paper_interface_conditions_order_three():
    """The paper's O(eps^3) traction conditions, perturbed by s^(2) (paper section 2)."""

    def side(lower, upper, theta):
        x = sphere_point(theta)
        s2 = es.surface_shape_term(theta, F, 2)
        ds2 = jax.grad(lambda t: es.surface_shape_term(t, F, 2))(theta)
        _rr, rt, tt = _components(lower, x)
        d_rr, d_rt = _radial_derivative(lower, x)
        top = _components(upper, x)
        return jnp.array([top[0] + s2 * d_rr - ds2 * rt, top[1] + s2 * d_rt - ds2 * tt])

    def mismatch(theta):
        solid = side(_solid_stress_term(1), _solid_stress_term(3), theta)
        fluid = side(_fluid_stress_term(0), _fluid_stress_term(2), theta)
        return solid - fluid

    assert np.max(np.abs(on_points(mismatch, THETAS))) < TOL


def test_paper_gauge_of_the_third_order_displacement():
    """``u^(3)(0) = -(45/38) f^3 e_z`` (docs/physics.md section 1.3)."""
    centre = es.solid_displacement_term(jnp.zeros(3), F, 3)
    np.testing.assert_allclose(centre, float(c.CENTRE_DISPLACEMENT3_PAPER) * F**3 * E_Z, atol=1e-15)


# ----------------------------------------------------------------------------- variant "consistent"


def consistent_deformation_gradient(X, eps):
    u = lambda Y: es.solid_displacement(Y, F, eps, variant="consistent")  # noqa: E731
    return jnp.eye(3) + gradient_tensor(u, X)


def consistent_piola(X, eps):
    """``P = sigma cof F`` with ``sigma = -p I + F F^T - I``."""
    Fg = consistent_deformation_gradient(X, eps)
    sigma = -es.solid_pressure(X, F, eps, variant="consistent") * jnp.eye(3) + Fg @ Fg.T - jnp.eye(3)
    return sigma @ cofactor(Fg)


def consistent_fluid_stress(x, eps):
    grad = gradient_tensor(lambda y: es.fluid_velocity(y, F, eps, variant="consistent"), x)
    return -es.fluid_pressure(x, F, eps, variant="consistent") * jnp.eye(3) + grad + grad.T


@pytest.mark.parametrize("n", [1, 2, 3])
def test_consistent_piola_balance_holds_at_each_order(material_points, n):
    residual = on_points(
        lambda X: taylor(
            lambda e: tensor_divergence(lambda Y: consistent_piola(Y, e), X) + body_force(e), n
        )(),
        material_points,
    )
    assert np.max(np.abs(residual)) < TOL


@pytest.mark.parametrize("n", [1, 2, 3])
def test_consistent_incompressible(material_points, n):
    det = on_points(
        lambda X: taylor(lambda e: jnp.linalg.det(consistent_deformation_gradient(X, e)), n)(),
        material_points,
    )
    assert np.max(np.abs(det)) < TOL


@pytest.mark.parametrize("n", [1, 2, 3])
def test_consistent_traction_continuity_per_reference_area(n):
    """``P N = eps sigma_f(X + u) cof(F) N`` on |X| = 1 (Nanson), order by order."""

    def mismatch(theta):
        N = sphere_point(theta)

        def residual(e):
            Fg = consistent_deformation_gradient(N, e)
            x = N + es.solid_displacement(N, F, e, variant="consistent")
            cof = cofactor(Fg)
            return consistent_piola(N, e) @ N - e * consistent_fluid_stress(x, e) @ cof @ N

        return taylor(residual, n)()

    assert np.max(np.abs(on_points(mismatch, THETAS))) < TOL


@pytest.mark.parametrize("n", [1, 2, 3])
def test_consistent_no_slip_at_the_material_surface(n):
    """``v(X + u(X)) = U e_z`` on |X| = 1: the fluid sticks to the material surface, order by order."""

    def mismatch(theta):
        N = sphere_point(theta)

        def residual(e):
            x = N + es.solid_displacement(N, F, e, variant="consistent")
            return (
                es.fluid_velocity(x, F, e, variant="consistent")
                - es.sphere_velocity(F, e, variant="consistent") * E_Z
            )

        return taylor(residual, n)()

    assert np.max(np.abs(on_points(mismatch, THETAS))) < TOL


def test_paper_fields_fail_the_consistent_traction_condition():
    """The paper's O(eps^2) fields violate the Nanson traction condition (docs/physics.md section 1.2)."""

    def residual2(theta):
        N = sphere_point(theta)

        def residual(e):
            Fg = deformation_gradient(N, e)
            cof = cofactor(Fg)
            P = cauchy_stress(N, e) @ cof
            x = N + displacement(N, e)
            grad = gradient_tensor(lambda y: es.fluid_velocity(y, F, e), x)
            sigma_f = -es.fluid_pressure(x, F, e) * jnp.eye(3) + grad + grad.T
            return P @ N - e * sigma_f @ cof @ N

        return taylor(residual, 2)()

    assert np.max(np.abs(on_points(residual2, THETAS))) > 0.1


def test_consistent_centroid_gauge():
    """``int_ball u dV = 0`` at each order (Gauss-Legendre in r and cos theta, exact for polynomials)."""
    nodes, weights = np.polynomial.legendre.leggauss(8)
    r, w_r = (nodes + 1) / 2, weights / 2
    for n in (1, 2, 3):
        total = 0.0
        for ri, wi in zip(r, w_r, strict=True):
            for ci, wc in zip(nodes, weights, strict=True):
                X = jnp.array([ri * np.sqrt(1 - ci**2), 0.0, ri * ci])
                total += wi * wc * ri**2 * float(es.solid_displacement_term(X, F, n, variant="consistent")[2])
        assert abs(total) < 1e-14


def test_solid_fields_reject_points_outside_the_reference_sphere():
    with pytest.raises(es.ModelError, match="reference sphere"):
        es.solid_displacement(jnp.array([0.0, 0.0, 1.5]), F, 0.1)
    with pytest.raises(eqx.EquinoxRuntimeError, match="reference sphere"):  # inside the caller's jit
        eqx.filter_jit(lambda X: es.solid_pressure(X, F, 0.1))(jnp.array([1.2, 0.0, 0.0]))
