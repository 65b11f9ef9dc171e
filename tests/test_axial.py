"""The exact axial forms used by the swimmer equal autodiff Faxen operators of the full 3-D fields."""

from fractions import Fraction

import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim import SwimmerConfig
from elastoswim.axial import axial_field
from elastoswim.couplings import sphere_velocities, velocity_monomials


@pytest.mark.parametrize("variant", ["paper", "consistent"])
@pytest.mark.parametrize("n", [0, 2, 3])
@pytest.mark.parametrize("side", [1, -1])
def test_axial_faxen_equals_autodiff(variant, n, side, rng):
    for r in rng.uniform(1.5, 30.0, 4):
        x0 = jnp.array([0.0, 0.0, side * r])
        u = lambda x: es.fluid_velocity_term(x, 1.0, n, variant=variant)  # noqa: E731
        c = rng.uniform(0.0, 0.5)
        expected = es.faxen(u, x0, c)
        field = axial_field(variant, n, side)
        laurent = lambda poly: sum(float(k) * r**m for m, k in poly.laurent().items())  # noqa: E731
        got = laurent(field.value) + c * laurent(field.laplacian)
        # Exact polynomial vs forward-over-forward autodiff: round-off only.
        np.testing.assert_allclose(got, expected[2], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(expected[:2], 0.0, atol=1e-15)  # axisymmetric: no transverse part


def test_far_field_keeps_the_slowest_power():
    """A in B's field: the Stokeslet -3/(2L) (f_B = -f) and the O(eps^3) stresslet (8331/8512)/L^2."""
    table_a, table_b = velocity_monomials(SwimmerConfig(far_field=True, variant="paper"))
    assert table_a[(0, 1, -1)] == -Fraction(3, 2) and table_b[(0, 1, -1)] == Fraction(3, 2)
    assert table_a[(3, 4, -2)] == 2 * es.constants.STRESSLET3_PAPER  # v_z = -v_r at C = -1
    assert {m for (n, k, m) in table_a if (n, k) == (3, 4)} == {-2}


def test_sphere_velocities_match_the_paper_recipe(rng):
    """U_A = f_A + F_A[v_B](x_A), U_B = U(f_B) + F_B[v_A](x_B), assembled from the 3-D autodiff operators."""
    for f, L, eps in zip(rng.uniform(-1, 1, 3), rng.uniform(3, 20, 3), rng.uniform(0, 0.3, 3), strict=True):
        f_a, f_b = f, -f
        x_a, x_b = jnp.zeros(3), jnp.array([0.0, 0.0, L])
        v_b = lambda x: es.fluid_velocity(x - x_b, f_b, eps)  # noqa: E731
        v_a = lambda x: es.fluid_velocity(x - x_a, f_a, eps, order=0)  # noqa: E731
        u_a = f_a + es.faxen_rigid(v_b, x_a)[2]
        u_b = es.sphere_velocity(f_b, eps) + es.faxen_paper_elastic(v_a, x_b, f_b, eps)[2]
        got = sphere_velocities(
            jnp.asarray(f), jnp.asarray(L), jnp.asarray(eps), SwimmerConfig(variant="paper")
        )
        np.testing.assert_allclose(got, (u_a, u_b), rtol=1e-12, atol=1e-15)


def test_consistent_velocities_match_the_autodiff_operators(rng):
    """Variant "consistent" to O(eps^2) without the A-induced couplings: A in B's consistent field with
    Faxen's law, B in A's rigid field with the Faxen law of its own P2 shape (``faxen_deformed``)."""
    config = SwimmerConfig(variant="consistent", order=2, deformation=False, strain=False, sliding=False)
    for f, L, eps in zip(rng.uniform(-1, 1, 3), rng.uniform(3, 20, 3), rng.uniform(0, 0.3, 3), strict=True):
        f_a, f_b = f, -f
        x_a, x_b = jnp.zeros(3), jnp.array([0.0, 0.0, L])
        v_b = lambda x: es.fluid_velocity(x - x_b, f_b, eps, variant="consistent", order=2)  # noqa: E731
        v_a = lambda x: es.fluid_velocity(x - x_a, f_a, eps, order=0)  # noqa: E731
        delta = -37 / 76 * eps**2 * f_b**2  # s^(2) = delta P2
        u_a = f_a + es.faxen_rigid(v_b, x_a)[2]
        u_b = es.sphere_velocity(f_b, eps, variant="consistent") + es.faxen_deformed(v_a, x_b, delta)
        got = sphere_velocities(jnp.asarray(f), jnp.asarray(L), jnp.asarray(eps), config)
        np.testing.assert_allclose(got, (u_a, u_b), rtol=1e-12, atol=1e-15)
