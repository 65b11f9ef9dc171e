"""Scenes with two elastic spheres, each with its own eps (elastoswim.scene with elastoswim.pair_tables):
the scene evaluates the pair's exact tables (derivation/two_elastic.py), the elastic dumbbell swims by its
closed-form law at large L, not at all when its spheres are alike, the other way when their eps are
swapped, and as today's rigid-elastic swimmer when one eps is zero; a three-sphere scene with two soft
ends runs under jit, vmap and grad; bad eps are refused by name."""

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from derivations import load

import elastoswim as es
from elastoswim import scene as scene_module
from elastoswim.materials import NeoHookean
from elastoswim.scene import Scene, SceneParams, arm_stroke, scene_mean_velocity

te = load("two_elastic")
# without the sliding surface, whose programs take ~10 s more to compile (test_one_eps_zero_is_the_swimmer
# keeps it)
MODEL = es.SwimmerConfig(variant="consistent", sliding=False)
DUMBBELL = Scene(("elastic", "elastic"), ("length",), MODEL)
SOFT_ENDS = Scene(("elastic", "rigid", "elastic"), ("length", "length"), MODEL)
D, NU = 1.0, 2.0  # arm L(t) = l + D cos(nu t): the link's force is sin(nu t) at leading order


def slope(x, y):
    return np.polyfit(np.log(x), np.log(np.abs(y)), 1)[0]


def dumbbell(eps, l, scene=DUMBBELL, method="quadrature"):
    return scene_mean_velocity(SceneParams(eps, jnp.stack([l + D]), [arm_stroke(NU, D)]), scene, method)


def table_sum(table, e_a, e_b, x_a, x_b, l):
    return sum(
        float(c) * e_a**na * e_b**nb * x_a**a * x_b**b * l**m for (na, nb, a, b, m), c in table.items()
    )


@pytest.mark.parametrize("spheres", [("elastic", "elastic"), ("rigid", "elastic"), ("elastic", "rigid")])
def test_the_scene_evaluates_the_pairs_tables(spheres):
    """At fixed L, for random forces, rates and eps: the scene's velocities are the derivation's tables
    ``velocity_tables(Pair(A, B))`` summed (sphere 0 is A, behind; the tension t gives f_A = t, f_B = -t),
    rates included, every switch on."""
    scene = Scene(spheres, ("force",), es.SwimmerConfig(variant="consistent"))
    a, b = scene.spheres
    (u_a, u_b), (r_a, r_b) = te.velocity_tables(te.Pair(a, b))
    rng = np.random.default_rng(0)
    for _ in range(5):
        t, rate, l = rng.uniform(-1.5, 1.5), rng.uniform(-3, 3), rng.uniform(3, 12)
        e_a, e_b = (rng.uniform(0, 0.2) if sphere.deformable else 0.0 for sphere in scene.spheres)
        eps = [e for e, sphere in zip((e_a, e_b), scene.spheres, strict=True) if sphere.deformable]
        eps = eps[0] if len(eps) == 1 else eps
        got = scene_module.velocities(
            jnp.array([t]), jnp.array([l]), jnp.asarray(eps), scene, jnp.array([rate])
        )
        expected = [
            table_sum(u, e_a, e_b, t, -t, l) + table_sum(r, e_a, e_b, rate, -rate, l)
            for u, r in ((u_a, r_a), (u_b, r_b))
        ]
        np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-16)


def test_the_elastic_dumbbell_swims_by_the_law():
    """Two elastic spheres under a length link: Ubar approaches ``ubar_law`` (for f = sin, at fixed L) as
    1/L (fitted), the length link's 1/g(L)^2 = 1 + 3/L + ... over force actuation (docs/physics.md
    section 2.3), with the pair swimming towards its softer sphere."""
    law = te.ubar_law()
    e_a, e_b = 0.01, 0.03
    ls = np.array([20.0, 40.0, 80.0, 160.0])
    ubar = jax.jit(lambda l: dumbbell(jnp.array([e_a, e_b]), l))
    errors = []
    for l in ls:
        expected = sum(float(c) * e_a**na * e_b**nb * l**m for (na, nb, m), c in law.items())
        got = float(ubar(l))
        assert got > 0  # towards B, the softer
        errors.append(got / expected - 1)
    assert -1.1 < slope(ls, errors) < -0.9, errors
    assert 2.8 < ls[-1] * errors[-1] < 3.4, errors


def test_alike_spheres_do_not_swim_and_swapped_eps_swim_back():
    """The scallop theorem for the symmetric stroke of identical spheres, Ubar = 0 to round-off at
    eps_A = eps_B; Ubar(eps_A, eps_B) = -Ubar(eps_B, eps_A) (the mirror image); under vmap inside jit, as
    one at a time; the ODE agrees with the quadrature; grad in the two eps against central differences."""
    pairs = jnp.array([[0.05, 0.05], [0.02, 0.08], [0.08, 0.02], [0.0, 0.05], [0.05, 0.0]])
    batched = jax.jit(jax.vmap(lambda e: dumbbell(e, 8.0)))(pairs)
    np.testing.assert_allclose(batched, [dumbbell(e, 8.0) for e in pairs], rtol=1e-13, atol=1e-20)
    scale = float(abs(batched[3]))
    assert scale > 1e-5
    assert abs(float(batched[0])) < 1e-14 * scale
    np.testing.assert_allclose(batched[1], -batched[2], rtol=1e-13)
    np.testing.assert_allclose(batched[3], -batched[4], rtol=1e-13)
    ode = dumbbell(pairs[1], 8.0, DUMBBELL.replace(model=MODEL.replace(step="constant")), "ode")
    np.testing.assert_allclose(ode, batched[1], rtol=1e-8)
    grad = jax.grad(lambda e: dumbbell(e, 8.0))(pairs[1])
    h = 1e-6
    for i in range(2):
        step = jnp.zeros(2).at[i].set(h)
        fd = (dumbbell(pairs[1] + step, 8.0) - dumbbell(pairs[1] - step, 8.0)) / (2 * h)
        np.testing.assert_allclose(grad[i], fd, rtol=1e-6)


def test_one_eps_zero_is_the_swimmer():
    """eps_A = 0 (or eps_B = 0) is today's rigid-elastic swimmer's scene (the swimmer's own "stroke"
    quadrature; the mirror image for the elastic sphere behind), the sliding surface included."""
    model = es.SwimmerConfig(variant="consistent")
    both = Scene(("elastic", "elastic"), ("length",), model)
    for eps, spheres in (([0.0, 0.06], ("rigid", "elastic")), ([0.06, 0.0], ("elastic", "rigid"))):
        swimmer = dumbbell(0.06, 8.0, Scene(spheres, ("length",), model), "stroke")
        np.testing.assert_allclose(dumbbell(jnp.array(eps), 8.0, both), swimmer, rtol=1e-10)


@pytest.mark.slow
def test_a_three_sphere_scene_with_two_soft_ends():
    """(elastic, rigid, elastic) with equal arms in phase: a reciprocal stroke of rigid spheres, so only
    the two ends' eps make it swim: not at all when they are equal (the scene is its own mirror image),
    the other way when they are swapped, at O(eps) (fitted slope 1); quadrature and ODE agree; vmap."""

    def ubar(eps, scene=SOFT_ENDS, method="quadrature"):
        lengths = jnp.array([8.0 + D * np.cos(0.3)] * 2)
        return scene_mean_velocity(
            SceneParams(eps, lengths, [arm_stroke(NU, D, 0.3), arm_stroke(NU, D, 0.3)]), scene, method
        )

    scales = np.array([0.0125, 0.025, 0.05])
    eps = jnp.array([[0.0, s] for s in scales] + [[s, 0.0] for s in scales] + [[0.03, 0.03]])
    values = jax.jit(jax.vmap(ubar))(eps)
    assert 0.95 < slope(scales, values[:3]) < 1.05
    np.testing.assert_allclose(values[:3], -values[3:6], rtol=1e-12)
    assert abs(float(values[6])) < 1e-13 * float(abs(values[2]))
    ode = ubar(eps[2], SOFT_ENDS.replace(model=MODEL.replace(step="constant")), "ode")
    np.testing.assert_allclose(ode, values[2], rtol=1e-8)


def test_bad_eps_are_refused_by_name():
    """The wrong number of eps values, a negative or non-finite eps: a ValueError naming the sphere,
    eagerly; under the caller's jit the compiled program's check names it too."""
    params = SceneParams(0.05, [8.0 + D, 8.0 + D], [arm_stroke(NU, D), arm_stroke(NU, D)])
    with pytest.raises(ValueError, match=r"one eps per elastic sphere, shape \(2,\).*0 \(neo-Hookean\), 2"):
        scene_mean_velocity(params, SOFT_ENDS)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        scene_mean_velocity(SceneParams([0.1, 0.1, 0.1], params.lengths, params.drives), SOFT_ENDS)
    for bad, message in ((-0.1, "sphere 2 .*>= 0"), (float("nan"), "sphere 2 .*finite")):
        eps = jnp.array([0.05, bad])
        with pytest.raises(ValueError, match=message):
            scene_mean_velocity(SceneParams(eps, params.lengths, params.drives), SOFT_ENDS)
        with pytest.raises(
            eqx.EquinoxRuntimeError, match=r"sphere 2 \(neo-Hookean\) must be finite and >= 0"
        ):
            eqx.filter_jit(
                lambda e: scene_mean_velocity(SceneParams(e, params.lengths, params.drives), SOFT_ENDS)
            )(eps)  # inside the caller's jit
    # one elastic sphere: a scalar as before, or a vector of one
    one = Scene(("rigid", "elastic", "rigid"), ("length", "length"), MODEL)
    np.testing.assert_allclose(
        scene_mean_velocity(params, one),
        scene_mean_velocity(SceneParams([0.05], params.lengths, params.drives), one),
        rtol=1e-15,
    )
    assert SOFT_ENDS.elastic == (0, 2) and SOFT_ENDS.spheres[0] == NeoHookean()
