"""Faxen operators: exact on uniform, linear and quadratic flows; Rotne-Prager on the axis."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim import constants as c
from elastoswim.axial import axial_field
from elastoswim.faxen import laplacian, second_derivative

X0 = jnp.array([0.3, -0.2, 4.0])


def test_uniform_and_linear_flows_are_returned_unchanged():
    a = jnp.array([0.1, -0.4, 0.7])
    B = jnp.array([[0.2, 0.1, -0.3], [0.5, -0.1, 0.2], [0.0, 0.4, -0.1]])
    for flow in (lambda x: a, lambda x: a + B @ x):
        for coeff in (1 / 6, 0.37):
            np.testing.assert_allclose(es.faxen(flow, X0, coeff), flow(X0), rtol=1e-15, atol=1e-15)


def test_quadratic_flow_picks_up_the_laplacian():
    flow = lambda x: jnp.array([-x[0] * x[2], -x[1] * x[2], x[2] ** 2])  # noqa: E731  (Lap = 2 e_z)
    np.testing.assert_allclose(
        es.faxen(flow, X0, 0.25), flow(X0) + 0.25 * jnp.array([0.0, 0.0, 2.0]), rtol=1e-15
    )
    np.testing.assert_allclose(es.laplacian(flow, X0), jnp.array([0.0, 0.0, 2.0]), atol=1e-15)


@pytest.mark.parametrize("L", [2.5, 4.0, 10.0, 31.0])
def test_rigid_first_reflection_is_rotne_prager(L):
    """A rigid sphere with force f moves its neighbour at ``f (3/(2L) - 1/L^3)`` (docs/physics.md section 2.2)."""
    f = 0.8
    flow = lambda x: es.fluid_velocity_term(x, f, 0)  # noqa: E731
    velocity = es.faxen_rigid(flow, jnp.array([0.0, 0.0, L]))
    np.testing.assert_allclose(velocity, [0.0, 0.0, f * (3 / (2 * L) - 1 / L**3)], rtol=1e-14, atol=1e-16)


def test_deformed_law_reduces_to_the_sphere():
    flow = lambda x: es.fluid_velocity_term(x, 1.0, 0)  # noqa: E731
    x0 = jnp.array([0.0, 0.0, 3.0])
    assert es.faxen_deformed(flow, x0, 0.0) == pytest.approx(float(es.faxen_rigid(flow, x0)[2]), rel=1e-15)


def test_deformed_law_on_an_axisymmetric_quadratic_flow():
    # u = (-x z/2, -y z/2, z^2 - (x^2 + y^2)/2): divergence-free, Lap u_z = 0, d_zz u_z = 2.
    flow = lambda x: jnp.array([-x[0] * x[2], -x[1] * x[2], x[2] ** 2 - (x[0] ** 2 + x[1] ** 2) / 2])  # noqa
    x0 = jnp.array([0.0, 0.0, 1.5])
    for delta in (0.0, 0.1, -0.2):
        assert es.faxen_deformed(flow, x0, delta) == pytest.approx(1.5**2 + delta, rel=1e-14)


def _spheroid_faxen(axial, x0, a, b, nodes=24):
    """Axial velocity of a force-free prolate spheroid (semi-axes a along z, b) centred at x0 in an
    axisymmetric flow whose ``(v_z, Lap v_z)`` at points (N, 3) is ``axial``: Faxen's law of the spheroid,
    a line integral over its focal segment,
    ``U = (1/2c) int_-c^c [v_z + b^2 (c^2 - xi^2)/(4 c^2) Lap v_z](x0 + xi e_z) dxi``, ``c^2 = a^2 - b^2``
    (Kim & Karrila 1991, Microhydrodynamics, ch. 3), by Gauss-Legendre quadrature."""
    c = np.sqrt(a**2 - b**2)
    xi, w = np.polynomial.legendre.leggauss(nodes)
    vz, lap = (np.asarray(v) for v in axial(jnp.asarray(x0 + c * xi[:, None] * np.array([0.0, 0.0, 1.0]))))
    return float(w @ (vz + b**2 * (1 - xi**2) / 4 * lap)) / 2


def test_deformed_law_is_the_spheroids_to_first_order_in_delta():
    """r = 1 + delta P2 is, to O(delta), the prolate spheroid of semi-axes 1 + delta and 1 - delta/2: in a
    rigid sphere's flow (every power of the distance, so every derivative counts) the law differs from the
    spheroid's exact Faxen law at O(delta^2) (fitted slope 2); without its quartic term (delta/20) d_zz Lap v
    it would differ at O(delta) (slope 1)."""
    flow = lambda x: es.fluid_velocity_term(x, 1.0, 0)  # noqa: E731
    x0 = jnp.array([0.0, 0.0, 2.5])
    lap_z = lambda x: laplacian(lambda y: flow(y)[2:], x)[0]  # noqa: E731
    # each compiled once, for every delta (op by op, nested autodiff costs ~0.1 s a call)
    axial = jax.jit(jax.vmap(lambda x: (flow(x)[2], lap_z(x))))
    law = jax.jit(lambda delta: es.faxen_deformed(flow, x0, delta))
    quartic = float(second_derivative(lap_z, x0, jnp.array([0.0, 0.0, 1.0])))
    deltas = np.geomspace(1e-3, 2e-2, 5)
    with_term, without = [], []
    for delta in deltas:
        exact = _spheroid_faxen(axial, np.asarray(x0), 1 + delta, 1 - delta / 2)
        value = float(law(delta))
        with_term.append(abs(value - exact))
        without.append(abs(value - float(c.FAXEN_P2_QUARTIC) * delta * quartic - exact))
    assert np.polyfit(np.log(deltas), np.log(with_term), 1)[0] == pytest.approx(2.0, abs=0.1)
    assert np.polyfit(np.log(deltas), np.log(without), 1)[0] == pytest.approx(1.0, abs=0.1)


def test_paper_elastic_coefficient_carries_the_force_squared():
    """In a rigid sphere's flow, on the axis at r: v_z = 3/(2r) - 1/(2r^3) and Lap v_z = -3/r^3 (the exact
    Laplacian of the stored polynomial, not autodiff); the paper's operator adds (31/228) (eps f_B)^2 Lap."""
    flow = lambda x: es.fluid_velocity_term(x, 1.0, 0)  # noqa: E731
    r, eps = 3.0, 0.2
    x0 = jnp.array([0.0, 0.0, r])
    laplacian = axial_field("paper", 0, 1).laplacian.laurent()
    np.testing.assert_allclose(sum(float(c) * r**m for m, c in laplacian.items()), -3 / r**3, rtol=1e-15)
    for f_b in (0.5, -0.5, 0.0):
        expected = 3 / (2 * r) - 1 / (2 * r**3) + (1 / 6 + 31 / 228 * eps**2 * f_b**2) * (-3 / r**3)
        np.testing.assert_allclose(es.faxen_paper_elastic(flow, x0, f_b, eps)[2], expected, rtol=1e-13)


def test_paper_faxen_coefficient_follows_from_neither_shape_term():
    """docs/physics.md section 1.4: 31/228 is neither -delta/6 nor delta/2 per (eps f)^2 of the paper's P2 shape."""
    delta = c.PAPER.shape[2].legendre()[2]
    assert c.PAPER.faxen_b2 not in (c.FAXEN_P2_LAPLACIAN * delta, c.FAXEN_P2_AXIAL * delta)
