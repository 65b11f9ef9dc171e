"""Variant "consistent" of the swimmer: reciprocity, the (3/16) eps/L^2 law, the drift of L, length actuation."""

from fractions import Fraction

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim.axial import axial_of
from elastoswim.constants import CONSISTENT as CONSISTENT_COEFFICIENTS
from elastoswim.constants import SHAPE_MODES, STRAIN_RESPONSE3, STRAIN_TRANSLATION, SWIM_A3
from elastoswim.couplings import velocity_monomials
from elastoswim.cycle import closed_form_monomials

C = es.SwimmerConfig
CONSISTENT = C(variant="consistent")


def params(eps=0.05, L=20.0, nu=10.0, amplitude=1.0):
    return es.SwimmerParams(eps, L, es.Sinusoid(nu, amplitude))


def slope(x, y):
    return np.polyfit(np.log(x), np.log(np.abs(y)), 1)[0]


@pytest.mark.parametrize("n", [1, 2, 3])
def test_reciprocity_of_each_shape_mode(n):
    """B of fixed shape ``1 + a P_n``: A's velocity in B's mode flow (its 1/L^2 stresslet) and B's
    translation ``G_n a E_zz`` in A's strain cancel in U_A + U_B, for any a, f (exact rationals)."""
    mode = axial_of(SHAPE_MODES[n].velocity_r, SHAPE_MODES[n].velocity_theta, -1)  # at A, behind B
    stresslet = mode.value.laurent().get(-2, Fraction(0))  # per a f_B
    rigid = axial_of(es.constants.RIGID_VR, es.constants.RIGID_VTH, 1)  # A's unit field at B
    strain = -1 * rigid.value.laurent()[-1]  # d/dL of (3/2)/L: E_zz per f_A, 1/L^2 part
    # f_A = -f_B: U_A + U_B at O(a/L^2) = a f_B (stresslet - G_n strain).
    assert stresslet - STRAIN_TRANSLATION[n] * strain == 0
    assert n == 2 or stresslet != 0  # P1 and P3 do carry a stresslet; P2 (fore-aft symmetric) none


def test_the_papers_mechanism_cancels_and_the_strain_response_swims():
    """At O(eps^3/L^2) B's self-induced stresslet at A cancels the translation of B's frozen odd shape
    modes in A's strain (reciprocity, per mode above); what swims is the rest of B's translation in the
    strain, the response of its prestressed, deformed body: U_mid = (3/4) (gamma_3 - sum_n G_n a_n)."""
    table_a, table_b = velocity_monomials(CONSISTENT)
    frozen = sum(STRAIN_TRANSLATION[n] * a for n, a in CONSISTENT_COEFFICIENTS.shape[3].legendre().items())
    assert frozen != 0 and table_a[(3, 4, -2)] == -Fraction(3, 2) * frozen  # E_zz f_A = -(3/2) s f/L^2
    assert table_b[(3, 4, -2)] == Fraction(3, 2) * STRAIN_RESPONSE3
    assert (
        (table_a[(3, 4, -2)] + table_b[(3, 4, -2)]) / 2
        == Fraction(3, 4) * (STRAIN_RESPONSE3 - frozen)
        == SWIM_A3
    )
    velocity, drift = closed_form_monomials(CONSISTENT)
    assert velocity == {(1, 2, -2): Fraction(3, 8), (2, 3, 0): Fraction(37, 760), (3, 4, -2): SWIM_A3}
    # d<L>/dt: 3/4 from B's deformation by A, 1 from the sliding surface's shift of L (times <f^2>), and the
    # O(eps^3) strain terms, whose A part cancels in U_A + U_B but doubles in U_B - U_A.
    assert drift[(1, 2, -2)] == Fraction(7, 4)
    assert drift[(3, 4, -2)] == table_b[(3, 4, -2)] - table_a[(3, 4, -2)]


def test_closed_form_is_three_sixteenths_and_the_cubic_term():
    """Sinusoid: <f^2> = 1/2, <f^4> = 3/8, <f^3> = 0."""
    for eps, L in [(0.05, 20.0), (0.01, 50.0)]:
        expected = 3 / 16 * eps / L**2 + 3 / 8 * float(SWIM_A3) * eps**3 / L**2
        np.testing.assert_allclose(
            es.mean_velocity(params(eps, L), "closed", CONSISTENT), expected, rtol=1e-14
        )


def test_consistent_mean_velocity_scaling_in_eps_and_L():
    """Quadrature and ODE (small stroke) follow eps^1 and L^-2 and tend to the closed form."""
    eps = np.array([0.005, 0.01, 0.02, 0.04])
    ode_eps = [float(es.mean_velocity(params(e, 40.0, 40.0), "ode", CONSISTENT)) for e in eps]
    assert abs(slope(eps, ode_eps) - 1) < 0.02
    Ls = np.array([20.0, 40.0, 80.0, 160.0])
    quad = np.array([float(es.mean_velocity(params(0.02, L), "quadrature", CONSISTENT)) for L in Ls])
    ode = np.array([float(es.mean_velocity(params(0.02, L, 40.0), "ode", CONSISTENT)) for L in Ls])
    closed = np.array([float(es.mean_velocity(params(0.02, L), "closed", CONSISTENT)) for L in Ls])
    assert abs(slope(Ls, quad) + 2) < 0.02 and abs(slope(Ls, ode) + 2) < 0.05
    assert abs(slope(Ls, quad / closed - 1) + 2) < 0.1  # full fields: O(1/L^2) corrections
    assert abs(ode[-1] / closed[-1] - 1) < 0.01


def test_force_actuation_drift_of_L():
    """d<L>/dt = (7/8) eps / Lbar^2 (docs/physics.md section 2.4): 3/8 from B's deformation by A, 1/2 from sliding."""

    def drift(eps, L, **switches):
        p = params(eps, L, 5.0)
        tr = es.simulate(p, CONSISTENT.replace(cycles=2, **switches))
        Lbar = float(jnp.mean(tr.separation[:-1]))
        return float(tr.cycle_separation_change[-1]) / float(p.forcing.period) / (eps / Lbar**2)

    ratios = [drift(0.02, L) for L in (20.0, 40.0, 80.0)]
    assert abs(ratios[-1] - 7 / 8) < 0.01 * 7 / 8
    assert abs(ratios[0] - 7 / 8) > abs(ratios[1] - 7 / 8) > abs(ratios[2] - 7 / 8)  # converging
    assert abs(drift(0.02, 80.0, sliding=False) - 3 / 8) < 0.01
    assert abs(drift(0.02, 80.0, deformation=False) - 1 / 2) < 0.01
    assert abs(drift(0.01, 80.0) / ratios[-1] - 1) < 0.01  # linear in eps


@pytest.mark.filterwarnings("ignore::elastoswim.DriftWarning")
def test_switches_remove_their_terms():
    """Without B's deformation by A there is no O(eps/L^2) swimming (only the strain's O(eps^3/L^2)); without sliding the fixed-L drift of L
    loses the sliding shift's eps g'(L)/3 (for the sinusoid; (1/2) eps/L^2 far apart), g'(L) = 3/(2L^2) (1 - 2/L^2)
    the slope of the pair mobility (the shift's own 1/L^3 part enters at relative O(1/L^3))."""
    p = params()
    without = float(es.mean_velocity(p, "closed", CONSISTENT.replace(deformation=False)))
    np.testing.assert_allclose(
        without, 3 / 8 * float(SWIM_A3) * 0.05**3 / 20.0**2, rtol=1e-14
    )  # the strain's eps^3
    # without the strain the paper's mechanism is left: B's own O(eps^3) stresslet at A, uncancelled
    paper_mechanism = velocity_monomials(CONSISTENT)[0][(3, 4, -2)] / 2
    bare = float(es.mean_velocity(p, "closed", CONSISTENT.replace(deformation=False, strain=False)))
    np.testing.assert_allclose(bare, 3 / 8 * float(paper_mechanism) * 0.05**3 / 20.0**2, rtol=1e-14)
    for L in (20.0, 80.0):
        with_slide = es.mean_rates(params(L=L), "quadrature", CONSISTENT).separation
        without = es.mean_rates(params(L=L), "quadrature", CONSISTENT.replace(sliding=False)).separation
        relative = float(with_slide - without) / (0.05 / L**2) / 0.5 - 1
        assert abs(relative + 2 / L**2) < 0.05 * 2 / L**2


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_length_actuation_force_holds_the_prescribed_stroke(variant):
    """Under length actuation L(t) is prescribed (periodic by construction); what can fail is the internal
    force: it must make the pair's stroke rate the prescribed one, and for rigid spheres it is exactly
    profile / g(L) (g the first-reflection pair mobility)."""
    from elastoswim.actuation import internal_force
    from elastoswim.couplings import sphere_velocities

    config = C(variant=variant, actuation="length", sliding=False)
    for eps, L, profile in [(0.1, 10.0, 0.7), (0.3, 4.0, -0.9), (0.0, 6.0, 0.5)]:
        f = internal_force(
            jnp.asarray(profile), jnp.asarray(L), jnp.asarray(eps), jnp.asarray(profile), config
        )
        u_a, u_b = sphere_velocities(f, L, eps, config)
        np.testing.assert_allclose(float(u_b - u_a), -2 * profile, rtol=1e-13)
        if eps == 0.0:
            np.testing.assert_allclose(float(f), profile / (1 - 3 / (2 * L) + 1 / L**3), rtol=1e-14)
    trajectory = es.simulate(params(0.05, 10.0), CONSISTENT.replace(actuation="length", cycles=3))
    assert float(jnp.min(trajectory.cycle_displacement)) > 0  # it swims towards B every cycle


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_length_actuation_agrees_with_force_actuation_at_leading_order(variant):
    """Length actuation of profile f needs the force f/g(L), g = 1 - 3/(2L) + 1/L^3 (Rotne-Prager): it
    matches force actuation of amplitude 1/g(L) up to the eps corrections of the force, which change
    Ubar at relative O(eps^2) (fitted slope 2; 1e-6 to 3e-5 at eps = 0.01)."""
    config = C(variant=variant)
    eps = np.array([0.005, 0.01, 0.02, 0.04])
    for L in (10.0, 20.0):
        g = 1 - 3 / (2 * L) + 1 / L**3
        mismatch = []
        for e in eps:
            length = es.mean_velocity(params(e, L), "quadrature", config.replace(actuation="length"))
            force = es.mean_velocity(params(e, L, amplitude=1 / g), "quadrature", config)
            mismatch.append(float(length / force) - 1)
        assert abs(slope(eps, mismatch) - 2) < 0.05
        assert abs(mismatch[1]) < 5e-5


@pytest.mark.parametrize("actuation, method", [("force", "ode"), ("length", "quadrature")])
def test_consistent_variant_under_jit_vmap_grad(actuation, method):
    config = CONSISTENT.replace(actuation=actuation)
    fn = lambda e, L: es.mean_velocity(es.SwimmerParams(e, L, es.Sinusoid(10.0)), method, config)  # noqa: E731
    batched = jax.jit(jax.vmap(fn))(jnp.array([0.02, 0.04]), jnp.array([15.0, 20.0]))
    np.testing.assert_allclose(batched, [fn(0.02, 15.0), fn(0.04, 20.0)], rtol=1e-10)
    g = jax.grad(fn, argnums=(0, 1))(0.02, 15.0)
    h = 1e-6
    np.testing.assert_allclose(g[0], (fn(0.02 + h, 15.0) - fn(0.02 - h, 15.0)) / (2 * h), rtol=1e-5)
    np.testing.assert_allclose(g[1], (fn(0.02, 15.0 + 1e-4) - fn(0.02, 15.0 - 1e-4)) / 2e-4, rtol=1e-5)


@pytest.mark.parametrize("variant", ["paper", "consistent"])
@pytest.mark.parametrize("actuation", ["force", "length"])
def test_every_variant_and_actuation_under_jit_vmap_grad(variant, actuation):
    config = C(variant=variant, actuation=actuation)
    fn = lambda e: es.mean_velocity(es.SwimmerParams(e, 12.0, es.Sinusoid(10.0)), "quadrature", config)  # noqa: E731
    eps = jnp.array([0.02, 0.05])
    np.testing.assert_allclose(jax.jit(jax.vmap(fn))(eps), [fn(0.02), fn(0.05)], rtol=1e-12)
    grad = jax.grad(fn)(0.05)
    np.testing.assert_allclose(grad, (fn(0.05 + 1e-6) - fn(0.05 - 1e-6)) / 2e-6, rtol=1e-6)
