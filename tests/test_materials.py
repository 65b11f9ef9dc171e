"""Spheres as values (elastoswim.materials): the two records carry the constants' numbers, scenes take them
and the old names alike, and a new material defined here, as docs/howto/new-material.md does, runs in a
scene with the effect its record says."""

from dataclasses import dataclass, replace
from fractions import Fraction

import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim import constants as K
from elastoswim import pair_tables
from elastoswim import scene as scene_module
from elastoswim.materials import Material, NeoHookean, Rigid
from elastoswim.scene import Scene, SceneParams, scene_mean_velocity


@dataclass(frozen=True, repr=False)
class Stiffening(NeoHookean):
    """A test-only material: the neo-Hookean sphere with a mobility that falls faster,
    ``U = f (1 - (1/5)(eps f)^2)``, everything else the same."""

    name: str = "stiffening"
    mobility: tuple = ((2, Fraction(-1, 5)),)


MU = Fraction(-1, 5) - K.CONSISTENT.velocity2  # the new material's mobility less the neo-Hookean's
MODEL = es.SwimmerConfig(variant="consistent", sliding=False)


def test_the_records_carry_the_constants():
    neo = NeoHookean()
    assert neo.mobility == ((2, K.CONSISTENT.velocity2),)
    assert neo.shape(2) == {2: -Fraction(37, 76)} and neo.shape(3) == {3: -Fraction(1213, 50160)}
    assert (neo.strain_shape, neo.cubic_shape) == (K.STRAIN_SHAPE2, K.CUBIC_SHAPE2)
    assert neo.strain_response == ((3, K.STRAIN_RESPONSE3),) and neo.sliding == Fraction(1, 2)
    assert neo.stresslet == Rigid().stresslet == (K.STRESSLET_SPHERE, K.STRAINED_STRESSLET_P2)
    assert neo.shape_faxen == (K.FAXEN_P2_LAPLACIAN, K.FAXEN_P2_AXIAL, K.FAXEN_P2_QUARTIC)
    # the stored shape of B in A's rigid flow is the deformation law applied to it
    pair = pair_tables.Pair(Rigid(), neo)
    assert pair_tables.deformation_by_rigid(pair, 1) == {
        (0, 1, 1, 0, m): c for m, c in K.AMBIENT_SHAPE2.items()
    }
    assert neo.deformable and not Rigid().deformable and not Material(name="inert").deformable
    assert (repr(neo), repr(Rigid()), repr(Stiffening())) == ("NeoHookean()", "Rigid()", "Stiffening()")
    assert "mobility=((2, Fraction(-1, 5)),)" in repr(replace(neo, mobility=((2, Fraction(-1, 5)),)))
    assert len({NeoHookean(), NeoHookean(), Rigid(), Stiffening()}) == 3  # values: equal records are one
    with pytest.raises(TypeError, match="exact"):
        Material(strain_shape=2.5)
    with pytest.raises(ValueError, match="orders"):
        Material(shapes=((4, ((2, Fraction(1)),)),))


def test_scenes_take_records_and_names():
    """The names "rigid" and "elastic" are the two records; a scene of them is the same scene (its
    compiled programs and its swimmer); a rigid-like record takes no eps."""
    assert Scene(("rigid", "elastic")) == Scene((Rigid(), NeoHookean()))
    assert Scene(("rigid", "elastic")).spheres == (Rigid(), NeoHookean())
    assert scene_module.is_swimmer(Scene((NeoHookean(), "rigid")))
    assert not scene_module.is_swimmer(Scene(("rigid", Stiffening())))
    inert = Scene(("rigid", Material(name="inert"), "rigid"), ("length", "length"))
    assert inert.elastic == () and "spheres=(Rigid(), NeoHookean())" in repr(Scene())
    with pytest.raises(ValueError, match="paper"):
        Scene(("rigid", Stiffening()), ("force",), es.SwimmerConfig(variant="paper"))


def test_a_new_material_runs_in_a_scene():
    """The how-to's path: a record with another mobility series. Its isolated table differs from the
    neo-Hookean's in that one term, its couplings not at all; in a scene its velocity differs by
    ``Delta mu eps^2 f^3`` exactly; under a length link with ``<f^3> != 0`` its self drift changes Ubar by
    ``-(Delta mu/2) eps^2 <f^3>`` (docs/physics.md section 2.3), approached as 1/L (fitted)."""
    new, neo = Stiffening(), NeoHookean()
    (forces, rates), (neo_forces, neo_rates) = (pair_tables.self_monomials(m, MODEL) for m in (new, neo))
    assert {k: c - neo_forces.get(k, 0) for k, c in forces.items() if c != neo_forces.get(k)} == {
        (2, 0, 3, 0, 0): MU
    }
    assert rates == neo_rates
    for side in (1, -1):
        for pair in ((new, Rigid()), (Rigid(), new), (new, new)):
            swapped = tuple(neo if m == new else m for m in pair)
            assert pair_tables.pair_monomials(*pair, side, MODEL) == pair_tables.pair_monomials(
                *swapped, side, MODEL
            )
    scenes = [Scene(("rigid", m, "rigid"), ("length", "length"), MODEL) for m in (new, neo)]
    tension, lengths, eps = jnp.array([0.7, -0.4]), jnp.array([6.0, 7.5]), 0.1
    u_new, u_neo = (scene_module.velocities(tension, lengths, eps, s) for s in scenes)
    force = float(tension[1] - tension[0])  # the middle sphere's: +t_1 - t_0
    np.testing.assert_allclose(u_new - u_neo, [0.0, float(MU) * eps**2 * force**3, 0.0], atol=1e-16)

    stroke = es.Fourier(2.0, [0.0, 0.5], [1.0, 0.0])  # f = sin(2t) + cos(4t)/2: <f^3> = -3/8
    two = [Scene(("rigid", m), ("length",), MODEL) for m in (new, neo)]
    assert es.scene_methods(two[0]) == ("quadrature", "ode")  # not the swimmer: the scene engine
    ls, errors = np.array([30.0, 60.0, 120.0]), []
    expected = -float(MU) / 2 * 0.1**2 * (-3 / 8)
    for l in ls:
        params = SceneParams(0.1, [l], [stroke])
        drift = scene_mean_velocity(params, two[0]) - es.scene_means(params, two[1], "quadrature").velocity
        errors.append(float(drift) / expected - 1)
    assert abs(errors[-1]) < 0.1 and -1.1 < np.polyfit(np.log(ls), np.log(np.abs(errors)), 1)[0] < -0.9
