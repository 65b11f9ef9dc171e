"""Scenes of N spheres (elastoswim.scene): the two-sphere scene is the swimmer, the rigid three-sphere
swimmer converges to Golestanian & Ajdari's law, the passive-spring arm to Montino & DeSimone's, the
scallop theorem for rigid spheres, what one elastic sphere adds, gradients, and bad input."""

from fractions import Fraction

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim import scene as scene_module
from elastoswim.couplings import opposite_forces, pair_monomials, self_monomials, velocity_monomials
from elastoswim.scene import Scene, SceneParams, Spring, arm_stroke, as_swimmer, scene_mean_velocity

NU = 1.0
RIGID3 = Scene(("rigid",) * 3, ("length", "length"))
CONSTANT = es.SwimmerConfig(variant="consistent", step="constant", steps_per_cycle=256)


def slope(x, y):
    return np.polyfit(np.log(x), np.log(np.abs(y)), 1)[0]


@pytest.mark.parametrize("variant", ["paper", "consistent"])
@pytest.mark.parametrize("orientation", [1, -1])
def test_pair_tables_sum_to_the_swimmers_tables(variant, orientation):
    """Exactly: each sphere's own table plus its pair table at f_A = f, f_B = -f is the swimmer's."""
    config = es.SwimmerConfig(variant=variant, orientation=orientation)
    kinds = {"A": "rigid", "B": "elastic"}
    side = {"A": -orientation, "B": orientation}  # sign(z_receiver - z_source)
    other = {"A": "B", "B": "A"}
    swimmer = dict(zip("AB", velocity_monomials(config), strict=True))
    for sphere in "AB":
        own, _ = self_monomials(config, kinds[sphere])
        pair, _ = pair_monomials(config, kinds[sphere], kinds[other[sphere]], side[sphere])
        # (receiver, source) powers -> (f_A, f_B) powers, then f_A = f, f_B = -f.
        as_ab = {}
        for (n, a, _, m), c in own.items():
            key = (n, a, 0, m) if sphere == "A" else (n, 0, a, m)
            as_ab[key] = as_ab.get(key, 0) + c
        for (n, a, b, m), c in pair.items():
            key = (n, a, b, m) if sphere == "A" else (n, b, a, m)
            as_ab[key] = as_ab.get(key, 0) + c
        assert opposite_forces(as_ab) == swimmer[sphere]


def test_a_rigid_pair_is_rotne_prager():
    """Two rigid unit spheres on the first reflection: ``3/(2d) - 1/d^3``, the axial Rotne-Prager mobility."""
    for side in (1, -1):
        forces, rates = pair_monomials(es.SwimmerConfig(variant="consistent"), "rigid", "rigid", side)
        assert forces == {(0, 0, 1, -1): Fraction(3, 2), (0, 0, 1, -3): Fraction(-1)} and rates == {}


def test_rigid_tensions_solve_the_prescribed_rates():
    """Rigid spheres, mixed links: the assembled stroke matrix is the Jacobian of the link rates in the
    tensions (by autodiff), and the solved tensions give each length link its rate ``-2 f_i(t)``."""
    scene = Scene(("rigid",) * 5, ("length", "force", "length", "spring"))
    drives = [arm_stroke(NU, 1.0), es.Sinusoid(NU, 0.3), arm_stroke(NU, 0.7, 1.0), Spring(0.4, 6.0)]
    params = SceneParams(0.0, [5.5, 7.0, 3.1, 6.5], drives)
    lengths, t = params.lengths, 0.8

    def rates(link_tensions):
        return jnp.diff(scene_module.velocities(link_tensions, lengths, params.eps, scene))

    tension = scene_module.tensions(t, lengths, params, scene)
    np.testing.assert_allclose(
        scene_module._stroke_matrix(lengths, params.eps, scene), jax.jacfwd(rates)(tension), rtol=1e-13
    )
    solved = np.array([0, 2])
    np.testing.assert_allclose(
        rates(tension)[solved], [-2 * drives[i](t) for i in solved], rtol=1e-12, atol=1e-14
    )
    assert float(tension[1]) == float(drives[1](t))  # a force link keeps its profile


@pytest.mark.parametrize(
    "variant,actuation,orientation",
    [
        ("paper", "force", 1),
        ("consistent", "force", 1),
        pytest.param("consistent", "force", -1, marks=pytest.mark.slow),
        ("consistent", "length", -1),
        pytest.param("consistent", "length", 1, marks=pytest.mark.slow),
        pytest.param("calibrated", "length", 1, marks=pytest.mark.slow),
    ],
)
def test_the_two_sphere_scene_is_the_swimmer(variant, actuation, orientation):
    """Bit for bit, by every method of the swimmer and through jax.grad: the scene runs the swimmer's
    programs (as_swimmer). The mirrored swimmer is the scene (elastic, rigid) with the tension -f, equal
    to the swimmer with the forcing's amplitude negated to round-off."""
    config = CONSTANT.replace(variant=variant)
    spheres = ("rigid", "elastic") if orientation == 1 else ("elastic", "rigid")
    scene = Scene(spheres, (actuation,), config)

    def scene_params(amplitude):
        return SceneParams(0.1, [6.0], [es.Sinusoid(2.0, amplitude)])

    swimmer, swimmer_config = as_swimmer(scene_params(1.0), scene)
    assert swimmer_config == config.replace(actuation=actuation, orientation=orientation)
    for method in es.METHODS:
        got = scene_mean_velocity(scene_params(1.0), scene, method)
        assert got == es.mean_velocity(swimmer, method, swimmer_config)
        natural = es.mean_velocity(
            es.SwimmerParams(0.1, 6.0, es.Sinusoid(2.0, float(orientation))), method, swimmer_config
        )
        np.testing.assert_allclose(got, natural, rtol=1e-13 if orientation == 1 else 1e-12)
        if orientation == 1:
            assert got == natural
    if actuation == "force":  # through the negated forcing and the derivative rule (length: slow compiles)
        grad = jax.grad(lambda a: scene_mean_velocity(scene_params(a), scene))(1.0)
        signed = orientation * jax.grad(
            lambda a: es.mean_velocity(es.SwimmerParams(0.1, 6.0, es.Sinusoid(2.0, a)), "ode", swimmer_config)
        )(float(orientation))
        np.testing.assert_allclose(grad, signed, rtol=1e-12)
    if actuation == "force":  # the scene engine's own evaluation of the same two spheres
        engine = es.scene_means(scene_params(1.0), scene).velocity
        np.testing.assert_allclose(engine, scene_mean_velocity(scene_params(1.0), scene), rtol=1e-11)
    run, alone = es.simulate_scene(scene_params(1.0), scene), es.simulate(swimmer, swimmer_config)
    rear, front = (alone.z_a, alone.z_b) if orientation == 1 else (alone.z_b + 6.0, alone.z_a + 6.0)
    assert jnp.array_equal(run.positions, jnp.stack([rear, front], axis=1))
    assert jnp.array_equal(run.lengths[:, 0], alone.separation)


def test_scenes_of_prescribed_lengths_are_a_quadrature():
    """With every link a length link the centroid's velocity is a function of time alone: the quadrature
    equals the ODE (512 constant tsit5 steps: ~1e-13), its error falls geometrically with the points (spectral), and the
    other scenes refuse it."""
    # without the sliding term, whose programs take ~10 s more to compile (the ODE's and the
    # quadrature's velocities are one function, _motion, with or without it)
    tight = es.SwimmerConfig(variant="consistent", sliding=False, step="constant", steps_per_cycle=512)
    for spheres in (("rigid",) * 3, ("rigid", "elastic", "rigid")):
        scene = Scene(spheres, ("length", "length"), tight)
        params = SceneParams(
            0.05,
            [6.0 + np.cos(1.0), 8.0 + 0.7 * np.cos(0.2)],
            [arm_stroke(NU, 1.0, 1.0), arm_stroke(NU, 0.7, 0.2)],
        )
        ode = float(scene_mean_velocity(params, scene))
        errors = []
        # the rate on the rigid scene; the elastic one's rule is the same code, so one point count there
        for points in (6, 12, 24) if "elastic" not in spheres else (24,):
            rule = scene.replace(model=tight.replace(quadrature_points=points))
            errors.append(abs(float(scene_mean_velocity(params, rule, "quadrature")) / ode - 1))
        assert errors[-1] < 1e-11, (spheres, errors)
        if len(errors) > 1:
            assert errors[1] < 1e-2 * errors[0], (spheres, errors)  # geometric, not algebraic
    assert es.scene_methods(RIGID3) == ("quadrature", "ode")
    spring = Scene(("rigid",) * 3, ("length", "spring"))
    with pytest.raises(ValueError, match="method must be one of"):
        scene_mean_velocity(
            SceneParams(0.0, [8.0, 8.0], [arm_stroke(1.0, 1.0), Spring(1.0, 8.0)]), spring, "quadrature"
        )
    with pytest.raises(es.ModelError, match="contact"):
        scene_mean_velocity(
            SceneParams(0.0, [4.0, 8.0], [arm_stroke(1.0, 3.0), arm_stroke(1.0, 1.0)]), RIGID3, "quadrature"
        )


def _ga(l1, l2, d1, d2, phi1, phi2):
    """Golestanian & Ajdari (2008), equal spheres of radius a = 1, leading order in a/l and d/l:
    ``V = (a/6) [1/l1^2 + 1/l2^2 - 1/(l1 + l2)^2] d1 d2 nu sin(phi1 - phi2)`` (towards sphere 3 when
    arm 1 leads); for equal arms ``(7/24) a d1 d2 nu sin(phi1 - phi2)/l^2``."""
    return (1 / l1**2 + 1 / l2**2 - 1 / (l1 + l2) ** 2) / 6 * d1 * d2 * NU * np.sin(phi1 - phi2)


def _three_sphere(l1, l2, d1, d2, phi1, phi2, scene=RIGID3, eps=0.0):
    lengths = [l1 + d1 * np.cos(phi1), l2 + d2 * np.cos(phi2)]
    drives = [arm_stroke(NU, d1, phi1), arm_stroke(NU, d2, phi2)]
    return float(scene_mean_velocity(SceneParams(eps, lengths, drives), scene))


def test_rigid_three_sphere_converges_to_golestanian_ajdari():
    """The error is ``alpha a/l + beta (d/l)^2``: fitted, each amplitude doubling quadruples the
    amplitude part, and the small-amplitude limit's error falls as 1/l."""
    ls, deltas = np.array([20.0, 40.0, 80.0, 160.0]), (0.02, 0.04, 0.08)
    limit = []
    for l in ls:
        error = []
        for delta in deltas:
            args = (l, 1.5 * l, delta * l, 0.7 * delta * l, 1.0, 0.2)
            error.append(_three_sphere(*args) / _ga(*args) - 1)
        ratio = (error[2] - error[1]) / (error[1] - error[0])
        assert 3.7 < ratio < 4.3, (l, error)  # (d/l)^2
        limit.append(error[0] - (error[1] - error[0]) / 3)  # d -> 0
    assert abs(limit[-1]) < 3e-3
    assert -1.2 < slope(ls, limit) < -0.8


def test_rigid_reciprocal_stroke_does_not_swim_and_one_elastic_sphere_does():
    """Scallop theorem: arms in phase retrace their path, so three rigid spheres do not move; with the
    middle or an end sphere elastic the same stroke swims at O(eps) (fitted slope 1)."""
    args = (10.0, 12.0, 1.0, 1.0, 0.3, 0.3)
    assert abs(_three_sphere(*args)) < 1e-12
    model = es.SwimmerConfig(
        variant="consistent", sliding=False
    )  # sliding: test_the_two_sphere_scene_is_the_swimmer
    for spheres in (("rigid", "elastic", "rigid"), ("elastic", "rigid", "rigid")):
        scene = Scene(spheres, ("length", "length"), model)
        eps = np.array([0.0125, 0.025, 0.05])
        ubar = [_three_sphere(*args, scene=scene, eps=e) for e in eps]
        assert all(abs(u) > 1e-8 for u in ubar)
        assert 0.95 < slope(eps, ubar) < 1.05


def _montino_desimone(l1, l2, d, nu, omega_tau):
    """Montino & DeSimone (2015), leading order in a/l and d/l: arm 1 ``l1 + d cos(nu t)``, arm 2 a spring
    relaxing in ``tau = 4 pi mu a/k`` (``2/(3k)`` in these units):
    ``V = (a/12) [1/l1^2 + 1/l2^2 - 1/(l1 + l2)^2] d^2 nu (nu tau)/(1 + (nu tau)^2)``."""
    return (1 / l1**2 + 1 / l2**2 - 1 / (l1 + l2) ** 2) / 12 * d**2 * nu * omega_tau / (1 + omega_tau**2)


def test_passive_spring_arm_converges_to_montino_desimone():
    """nu tau from 0.1 to 10; started on the leading-order orbit, 16 cycles; the worst error over the
    frequencies falls as a/l (fitted)."""
    nu = 10.0  # tau <= 1: the start's transient dies within the 16 cycles
    scene = Scene(("rigid",) * 3, ("length", "spring"), es.SwimmerConfig(variant="consistent", cycles=16))
    ls, worst = np.array([40.0, 80.0, 160.0]), []
    for l in ls:
        d, errors = 0.01 * l, []
        for omega_tau in (0.1, 0.3, 1.0, 3.0, 10.0):
            tau = omega_tau / nu
            passive = -(d / 2) * 1j * omega_tau / (1 + 1j * omega_tau)  # complex amplitude of arm 2
            params = SceneParams(
                0.0, [l + d, l + passive.real], [arm_stroke(nu, d), Spring(2 / (3 * tau), l)]
            )
            expected = _montino_desimone(l, l, d, nu, omega_tau)
            errors.append(float(scene_mean_velocity(params, scene)) / expected - 1)
        worst.append(max(abs(e) for e in errors))
    assert worst[-1] < 0.03
    assert slope(ls, worst) < -0.8


def test_scenes_work_under_jit_and_vmap():
    """A batch of eps by vmap (inside jit) equals the eager values one by one."""
    scene = Scene(("rigid", "elastic"), ("force",), CONSTANT)

    def ubar(eps):
        return scene_mean_velocity(SceneParams(eps, [6.0], [es.Sinusoid(2.0)]), scene)

    eps = jnp.array([0.05, 0.1])
    batched = jax.jit(jax.vmap(ubar))(eps)
    np.testing.assert_allclose(batched, [ubar(e) for e in eps], rtol=1e-13)


def _scene_ubar(adjoint: str, spheres=("rigid", "rigid", "rigid")):
    """Ubar as a function of (arm amplitude, arm phase, spring stiffness)."""
    model = es.SwimmerConfig(variant="consistent", sliding=False, adjoint=adjoint)
    scene = Scene(spheres, ("length", "spring"), model)

    def ubar(theta):
        amplitude, phase, stiffness = theta
        lengths = [8.0 + amplitude * jnp.cos(phase), 8.0]
        drives = [arm_stroke(2.0, amplitude, phase), Spring(stiffness, 8.0)]
        return scene_mean_velocity(SceneParams(0.05, lengths, drives), scene)

    return ubar


def _check_gradient(ubar, grad):
    theta, h = jnp.array([0.8, 0.4, 0.5]), 1e-5
    got = grad(ubar)(theta)
    for i in range(3):
        step = jnp.zeros(3).at[i].set(h)
        fd = (ubar(theta + step) - ubar(theta - step)) / (2 * h)
        np.testing.assert_allclose(got[i], fd, rtol=1e-5, atol=1e-12)


def test_forward_gradients_match_finite_differences():
    """d Ubar / d(amplitude, phase, stiffness) by jax.jacfwd (adjoint "forward") against central differences."""
    _check_gradient(_scene_ubar("forward"), jax.jacfwd)


@pytest.mark.slow
def test_reverse_gradients_match_finite_differences():
    """The same by jax.grad (reverse mode, checkpointed adjoint), with an elastic middle sphere: about 30 s
    of compilation."""
    _check_gradient(_scene_ubar("recursive", ("rigid", "elastic", "rigid")), jax.grad)


def test_bad_scenes_and_parameters_raise():
    soft_ends = Scene(("elastic", "rigid", "elastic"), ("force", "force"))  # two elastic spheres: an eps each
    with pytest.raises(ValueError, match=r"one eps per elastic sphere, shape \(2,\).*0 \(neo-Hookean\), 2"):
        scene_mean_velocity(SceneParams(0.1, [8.0, 8.0], [es.Sinusoid(), es.Sinusoid()]), soft_ends)
    with pytest.raises(ValueError, match="sphere"):
        Scene(("rigid", "soft"), ("force",))
    with pytest.raises(ValueError, match="one link per pair"):
        Scene(("rigid", "rigid", "rigid"), ("force",))
    with pytest.raises(ValueError, match="springs alone"):
        Scene(("rigid", "rigid"), ("spring",))
    with pytest.raises(ValueError, match="calibrated"):
        Scene(("rigid", "rigid", "elastic"), ("force", "force"), es.SwimmerConfig(variant="calibrated"))
    with pytest.raises(ValueError, match="far_field"):
        Scene(
            ("rigid", "rigid", "elastic"),
            ("force", "force"),
            es.SwimmerConfig(variant="consistent", far_field=True),
        )
    with pytest.raises(ValueError, match="paper"):
        Scene(("rigid", "rigid", "elastic"), ("force", "force"), es.SwimmerConfig(variant="paper"))
    scene = Scene(("rigid", "rigid", "rigid"), ("length", "spring"))
    with pytest.raises(TypeError, match="Spring"):
        scene_mean_velocity(SceneParams(0.0, [8.0, 8.0], [arm_stroke(1.0, 1.0), arm_stroke(1.0, 1.0)]), scene)
    with pytest.raises(es.ModelError, match="stiffness"):
        scene_mean_velocity(SceneParams(0.0, [8.0, 8.0], [arm_stroke(1.0, 1.0), Spring(-1.0, 8.0)]), scene)
    with pytest.raises(es.ModelError, match="> 2"):
        scene_mean_velocity(SceneParams(0.0, [1.5, 8.0], [arm_stroke(1.0, 1.0), Spring(1.0, 8.0)]), scene)
    with pytest.raises(es.ModelError, match="contact"):
        scene_mean_velocity(SceneParams(0.0, [4.0, 8.0], [arm_stroke(1.0, 3.0), Spring(1.0, 8.0)]), scene)
    with pytest.raises(ValueError, match="method must be one of"):
        es.scene_means(
            SceneParams(0.0, [8.0, 8.0], [arm_stroke(1.0, 1.0), Spring(1.0, 8.0)]), scene, "quadrature"
        )
    with pytest.raises(ValueError, match="calibrated"):
        es.scene_means(
            SceneParams(0.1, [8.0], [es.Sinusoid()]), Scene(model=es.SwimmerConfig(variant="calibrated"))
        )
    two = Scene(("rigid", "rigid", "rigid"), ("force", "force"))
    with pytest.raises(es.ModelError, match="same frequency"):
        scene_mean_velocity(SceneParams(0.0, [8.0, 8.0], [es.Sinusoid(1.0), es.Sinusoid(2.0)]), two)
    with pytest.raises(es.ModelError, match="eps"):
        scene_mean_velocity(SceneParams(-0.1, [8.0, 8.0], [es.Sinusoid(1.0), es.Sinusoid(1.0)]), two)


def test_optax_finds_the_quarter_period_phase():
    """Rigid three-sphere stroke at fixed arm amplitudes (the bound): optax on the phase lag of arm 1
    reaches Golestanian & Ajdari's optimum, a quarter period (pi/2), from pi/8."""
    optax = pytest.importorskip("optax")
    model = es.SwimmerConfig(variant="consistent", adjoint="forward", rtol=1e-8, atol=1e-10)
    scene = Scene(("rigid",) * 3, ("length", "length"), model)

    def ubar(lag):
        lengths = jnp.stack([20.0 + jnp.cos(lag), jnp.asarray(21.0)])
        return scene_mean_velocity(
            SceneParams(0.0, lengths, [arm_stroke(NU, 1.0, lag), arm_stroke(NU, 1.0)]), scene
        )

    slope_at = jax.jit(jax.jacfwd(ubar))
    scale = 1 / float(slope_at(0.0))  # Ubar'(0): the gradient in units of its largest value
    optimiser = optax.sgd(0.8)  # on the scaled gradient cos(lag): each step shrinks the error 5-fold
    lag = jnp.asarray(np.pi / 8)
    state = optimiser.init(lag)
    for _ in range(25):
        updates, state = optimiser.update(-scale * slope_at(lag), state)
        lag = optax.apply_updates(lag, updates)
    assert abs(float(lag) - np.pi / 2) < 1e-3


def test_the_links_power_is_the_dissipation():
    """scene_means: the quadrature's power and velocity equal the ODE's; the power is positive; and
    against the power to first order in a/l,
    ``(nu^2/3)[(1 + 1/l)(d1^2 + d2^2) + (1 + 1/(4l)) d1 d2 cos phi]`` (the pair mobility 3/(2d) at the
    neighbours and at 2l), the rest falls as 1/l^2 (fitted)."""
    tight = es.SwimmerConfig(variant="consistent", solver="dopri8", rtol=1e-12, atol=1e-15)
    scene = Scene(("rigid",) * 3, ("length", "length"), tight)
    d1, d2, phi = 1.0, 0.7, 1.2

    def params(l):
        return SceneParams(0.0, [l + d1 * np.cos(phi), l + d2], [arm_stroke(NU, d1, phi), arm_stroke(NU, d2)])

    ls, errors = np.array([20.0, 40.0, 80.0, 160.0]), []
    for l in ls:
        quadrature = es.scene_means(params(l), scene, "quadrature")
        first_order = NU**2 / 3 * ((1 + 1 / l) * (d1**2 + d2**2) + (1 + 1 / (4 * l)) * d1 * d2 * np.cos(phi))
        errors.append(float(quadrature.power) / first_order - 1)
    ode, quadrature = (es.scene_means(params(20.0), scene, method) for method in ("ode", "quadrature"))
    np.testing.assert_allclose([ode.velocity, ode.power], [quadrature.velocity, quadrature.power], rtol=1e-10)
    assert -2.2 < slope(ls, errors) < -1.8, errors
    for lag in np.linspace(-3.0, 3.0, 7):
        p = SceneParams(0.0, [8.0 + np.cos(lag), 8.0], [arm_stroke(NU, 1.0, lag), arm_stroke(NU, 1.0)])
        assert float(es.scene_means(p, scene, "quadrature").power) > 0


def _design_at_power(ls, steps=150):
    """optax.adam over the stroke's shape, theta = (alpha, phi): arms ``l + d_i cos(nu t + phi_i)`` with
    ``(d_1, d_2) = r (cos alpha, sin alpha)``, ``phi_1 - phi_2 = phi``, r set by the power bound; one
    design per arm length l in ``ls`` (one compiled program: l is an argument)."""
    optax = pytest.importorskip("optax")
    scene = Scene(
        ("rigid",) * 3, ("length", "length"), es.SwimmerConfig(variant="consistent", quadrature_points=32)
    )

    def stroke(theta, l):
        def at_scale(r):
            d1, d2 = r * jnp.cos(theta[0]), r * jnp.sin(theta[0])
            lengths = jnp.stack([l + d1 * jnp.cos(theta[1]), l + d2])
            return SceneParams(0.0, lengths, [arm_stroke(NU, d1, theta[1]), arm_stroke(NU, d2)])

        return at_scale

    def velocity(theta, l):
        return es.stroke_at_power(stroke(theta, l), scene, POWER, "quadrature")[1].velocity

    value_and_grad = jax.jit(jax.value_and_grad(velocity))
    optimiser = optax.adam(optax.exponential_decay(0.05, steps // 4, 0.5))  # settles to ~1e-5
    for l in ls:
        theta = jnp.array([0.5, 1.0])
        scale, state = 1 / float(value_and_grad(theta, l)[0]), optimiser.init(theta)
        for _ in range(steps):
            updates, state = optimiser.update(-scale * value_and_grad(theta, l)[1], state)
            theta = optax.apply_updates(theta, updates)
        yield theta, es.stroke_at_power(stroke(theta, l), scene, POWER, "quadrature")[1]


POWER = 0.5  # units of 6 pi mu R0 U_ch^2: arms of amplitude ~1 at nu = 1


def test_optax_under_a_power_bound_finds_two_thirds_of_a_period():
    """Rigid three-sphere stroke at a fixed mean power (stroke_at_power): at leading order the power is
    ``(nu^2/3)(d1^2 + d2^2 + d1 d2 cos phi)`` and Ubar ~ d1 d2 sin phi, so the optimum is d1 = d2 and
    phi = 2 pi/3 (docs/physics.md section 5). optax reaches it, the power held to 1e-6 at every step's
    end, and the optimum's distance from 2 pi/3 falls as a/l (fitted)."""
    ls, offsets = np.array([20.0, 40.0, 80.0]), []
    for theta, means in _design_at_power(ls):
        np.testing.assert_allclose(float(means.power), POWER, rtol=1e-6)
        assert abs(float(theta[0]) - np.pi / 4) < 1e-3  # equal amplitudes (the mirror symmetry)
        offsets.append(float(theta[1]) - 2 * np.pi / 3)
    assert abs(offsets[-1]) < 1e-2
    assert -1.15 < slope(ls, offsets) < -0.85
    # the first correction, from the pair mobility 3/(2l) in the power: phi* = 2 pi/3 - (sqrt(3)/4)/l
    np.testing.assert_allclose(np.array(offsets) * ls, -np.sqrt(3) / 4, rtol=0.1)


def test_doubtful_scenes_warn():
    """Eager calls warn as the swimmer does: the eps expansion at the elastic sphere's peak force, and the
    first reflection between neighbours closer than 4.8."""
    scene = Scene(("rigid", "elastic"), ("force",), CONSTANT)
    with pytest.warns(es.ExpansionWarning):
        scene_mean_velocity(SceneParams(0.6, [8.0], [es.Sinusoid(2.0)]), scene)
    with pytest.warns(es.FirstReflectionWarning):
        scene_mean_velocity(SceneParams(0.05, [4.0], [es.Sinusoid(4.0, 0.1)]), scene)


def test_trajectory_is_the_mean_velocitys_run():
    """simulate_scene: the rearmost sphere starts at 0, positions and lengths agree, the length links
    follow their prescribed stroke, and the centroid's displacement per period is scene_mean_velocity."""
    scene = Scene(
        ("rigid", "rigid", "rigid"), ("length", "spring"), es.SwimmerConfig(variant="consistent", cycles=2)
    )
    params = SceneParams(0.0, [9.0, 8.0], [arm_stroke(1.0, 1.0), Spring(0.5, 8.0)])
    run = es.simulate_scene(params, scene)
    assert abs(float(run.positions[0, 0])) < 1e-12
    np.testing.assert_allclose(jnp.diff(run.positions, axis=1), run.lengths, atol=1e-12)
    np.testing.assert_allclose(run.lengths[:, 0], 8.0 + jnp.cos(run.ts), atol=1e-9)
    ubar = (run.centroid[-1] - run.centroid[0]) / run.ts[-1]
    np.testing.assert_allclose(ubar, scene_mean_velocity(params, scene), rtol=1e-12)
