"""The edges a sweep reaches: contact between samples, huge separations, warnings judged over the stroke,
errors that say what was wrong before anything else runs, and the full-order reference's own inputs.

Each case was found by an independent fuzz run against the package; ``tests/test_fuzz.py`` keeps the
families (strokes whose minimum lies between samples, separations up to 1e6, warnings over the stroke).
"""

import math
import warnings

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim.cycle import stroke_closest_approach
from elastoswim.forcing import closest_approach
from elastoswim.scene import Scene, SceneParams, arm_stroke, exact_method, scene_mean_velocity

LENGTH = es.SwimmerConfig(actuation="length")


def between_samples(closest: float, L: float = 10.0, nu: float = 1.0, offset: float = 0.3, points: int = 64):
    """A one-harmonic profile whose length stroke from ``L`` has its minimum ``closest`` a fraction
    ``offset`` of a sample spacing away from every one of ``points`` samples: ``f = a sin(nu t + phi)``,
    ``L(t) = L - 2 a (cos phi - cos(nu t + phi))/nu``, least at ``nu t = pi - phi``."""
    phi = offset * 2 * np.pi / points
    a = (L - closest) * nu / (2 * (np.cos(phi) + 1))
    return es.Fourier(nu, jnp.array([a * np.sin(phi)]), jnp.array([a * np.cos(phi)]))


@pytest.mark.parametrize("offset", [0.1, 0.3, 0.5])
def test_closest_approach_between_samples_is_found(offset):
    forcing = between_samples(2.5, offset=offset)
    samples = jnp.arange(64) * (forcing.period / 64)
    sampled = float(jnp.min(10.0 - 2 * forcing.integral(samples)))
    assert sampled - 2.5 > 1e-4  # the samples alone miss it
    np.testing.assert_allclose(float(closest_approach(forcing, 10.0, 1.0, 64)), 2.5, atol=1e-12)


@pytest.mark.filterwarnings("ignore::elastoswim.ModelWarning")
@pytest.mark.parametrize("method", es.METHODS)
def test_contact_between_samples_is_refused_by_every_method(method):
    """A closest approach of 1.998 between the quadrature's points: 'closed', 'quadrature' and 'stroke'
    returned numbers ('stroke' 10x the closed form) where only the ODE refused."""
    p = es.SwimmerParams(0.1, 10.0, between_samples(1.998))
    assert float(stroke_closest_approach(p, LENGTH)) < 2.0
    with pytest.raises(es.ModelError, match="contact"):
        es.mean_velocity(p, method, LENGTH)
    # just clear of contact, every method returns a number
    clear = es.SwimmerParams(0.1, 10.0, between_samples(2.2))
    assert math.isfinite(float(es.mean_velocity(clear, method, LENGTH)))


@pytest.mark.filterwarnings("ignore::elastoswim.ModelWarning")
@pytest.mark.parametrize("method", ["closed", "stroke", "ode"])
def test_a_stroke_that_exactly_touches_is_refused(method):
    # L(t) = 6 - 2 (1 - cos t): exactly 2 at t = pi
    p = es.SwimmerParams(0.1, 6.0, es.Sinusoid(1.0))
    with pytest.raises(es.ModelError, match="contact"):
        es.mean_velocity(p, method, LENGTH)


@pytest.mark.filterwarnings("ignore::elastoswim.ModelWarning")
def test_scene_quadrature_refuses_contact_between_samples_and_exact_touch():
    scene = Scene(("rigid",) * 3, ("length", "length"))
    between = SceneParams(0.0, [10.0, 8.0], [between_samples(1.998), arm_stroke(1.0, 1.0)])
    touching = SceneParams(0.0, [8.0, 8.0], [arm_stroke(1.0, 3.0), arm_stroke(1.0, 1.0)])
    for params in (between, touching):
        for method in ("quadrature", "ode"):
            with pytest.raises(es.ModelError, match="contact"):
                scene_mean_velocity(params, scene, method)


@pytest.mark.parametrize(
    "lengths, message",
    [([math.nan, 8.0], "must be finite"), ([math.inf, 8.0], "must be finite"), ([2.0, 8.0], "overlap")],
)
def test_scene_lengths_non_finite_is_not_called_an_overlap(lengths, message):
    scene = Scene(("rigid",) * 3, ("length", "length"))
    params = SceneParams(0.0, lengths, [arm_stroke(1.0, 0.5), arm_stroke(1.0, 0.5)])
    with pytest.raises(es.ModelError, match=message):
        scene_mean_velocity(params, scene, "quadrature")


@pytest.mark.parametrize(
    "L, message", [(math.nan, "must be finite"), (math.inf, "must be finite"), (1.5, "overlap")]
)
def test_swimmer_separation_non_finite_is_not_called_an_overlap(L, message):
    with pytest.raises(es.ModelError, match=message):
        es.mean_velocity(es.SwimmerParams(0.1, L), "closed")


def test_scene_default_is_the_cheapest_exact_method():
    rigid3 = Scene(("rigid",) * 3, ("length", "length"))
    assert exact_method(rigid3) == "quadrature"
    assert exact_method(Scene(("rigid", "rigid", "elastic"), ("length", "force"))) == "ode"
    assert exact_method(Scene(("rigid", "elastic"), ("length",))) == "stroke"
    assert exact_method(Scene(("rigid", "elastic"), ("force",))) == "ode"
    params = SceneParams(0.0, [8.0, 8.0], [arm_stroke(1.0, 1.0), arm_stroke(1.0, 1.0, 1.0)])
    assert float(scene_mean_velocity(params, rigid3)) == float(
        scene_mean_velocity(params, rigid3, "quadrature")
    )


@pytest.mark.parametrize("variant", ["paper", pytest.param("consistent", marks=pytest.mark.slow)])
def test_huge_separation_warns_where_atol_cannot_resolve_ubar(variant):
    """The default adaptive ODE (atol 1e-12) lost Ubar at L = 1e4 (4 % low, paper) and had its sign wrong at
    L = 1e5, silently: it now warns there, and an absolute tolerance scaled to Ubar (with a high-order
    solver) agrees with the closed form."""
    config = es.SwimmerConfig(variant=variant)
    p = es.SwimmerParams(0.1, 1e5, es.Sinusoid(10.0))
    with pytest.warns(es.ResolutionWarning, match="atol"):
        es.mean_velocity(p, "ode", config)
    closed = float(es.mean_velocity(p, "closed", config))
    with warnings.catch_warnings():
        warnings.simplefilter("error", es.ResolutionWarning)
        warnings.simplefilter("ignore", es.DriftWarning)
        tight = config.replace(solver="dopri8", rtol=1e-13, atol=1e-4 * abs(closed))
        scaled = float(es.mean_velocity(p, "ode", tight))
    np.testing.assert_allclose(scaled, closed, rtol=1e-3)
    # at L = 10 the default resolves Ubar: no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", es.ResolutionWarning)
        warnings.simplefilter("ignore", es.DriftWarning)
        es.mean_velocity(es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0)), "ode", config)


@pytest.mark.filterwarnings("ignore::elastoswim.DriftWarning")
def test_first_reflection_warning_is_judged_at_the_closest_approach():
    """L = 6 under length actuation comes to 2.36 every cycle, where the first reflection is ~45 % off:
    the warning used to look at the rest separation alone and stayed silent."""
    p = es.SwimmerParams(0.1, 6.0, es.Sinusoid(1.0 / 0.91))
    closest = float(stroke_closest_approach(p, LENGTH))
    assert 2.3 < closest < 2.4
    with pytest.warns(es.FirstReflectionWarning, match=f"L = {closest:.6g}"):
        es.mean_velocity(p, "closed", LENGTH)
    # a small stroke far apart: silent
    with warnings.catch_warnings():
        warnings.simplefilter("error", es.FirstReflectionWarning)
        es.mean_velocity(es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0)), "closed", LENGTH)


@pytest.mark.filterwarnings("ignore::elastoswim.DriftWarning")
def test_calibrated_range_warning_is_judged_at_the_closest_approach():
    from elastoswim.calibrated import calibrated_range

    L_min = float(calibrated_range()[0][0])
    config = es.SwimmerConfig(variant="calibrated", actuation="length")
    # rest inside the range, the stroke (amplitude 4/nu = 1.5) reaching below it
    p = es.SwimmerParams(0.05, L_min + 1.0, es.Sinusoid(8.0 / 3.0))
    assert float(stroke_closest_approach(p, config)) < L_min
    with pytest.warns(es.ModelWarning, match="extrapolate"):
        es.mean_velocity(p, "closed", config)


def test_warnings_name_the_callers_line():
    p = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    with pytest.warns(es.DriftWarning) as record:
        es.mean_velocity(p, "closed")  # force actuation drifts
    assert all(w.filename == __file__ for w in record), [w.filename for w in record]


@pytest.mark.parametrize(
    "params",
    [
        es.SwimmerParams(0.1, 6.0, es.Sinusoid(1.0)),  # exactly touching at leading order
        es.SwimmerParams(0.1, 2.0, es.Sinusoid(1.0)),  # overlap
        es.SwimmerParams(0.1, 4.0, es.Sinusoid(2.0)),  # the CLI's L = 4, nu = 2
    ],
)
def test_choose_method_checks_its_inputs_before_the_model_errors(params):
    """It computed the model's errors first: "float division by zero" at a touching stroke, "cannot
    convert float NaN to integer" at L <= 2."""
    with pytest.raises(es.ModelError):
        es.choose_method(params, 1e-3, LENGTH)


def test_cli_reports_contact_in_one_line(cli):
    result = cli("ubar", "--L", "4", "--nu", "2", "--method", "auto")
    assert result.returncode == 2, result.stderr
    assert "contact" in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize(
    "call, message",
    [
        (
            lambda: es.mean_velocity(es.SwimmerParams(jnp.array([0.1, 0.2]), 10.0), "closed"),
            "one parameter point",
        ),
        (lambda: es.mean_velocity_grad(es.SwimmerParams(0.1, jnp.array([8.0, 9.0])), "ode"), "jax.vmap"),
        (
            lambda: es.mean_velocity(es.SwimmerParams(0.1, 10.0, es.Sinusoid(jnp.array([1.0, 2.0]))), "ode"),
            "forcing",
        ),
        (lambda: es.choose_method(es.SwimmerParams(), "1e-3"), "tol must be a number"),
        (lambda: es.choose_method(es.SwimmerParams(), math.nan), "tol must be a number"),
        (
            lambda: es.sweep_mean_velocity(es.SwimmerParams(), {"eps": [], "L": [10.0]}, 1e-3),
            "at least one value",
        ),
        (lambda: es.mean_velocity_grad(es.SwimmerParams(), "closed", wrt=()), "wrt is empty"),
    ],
)
def test_plausible_mistakes_get_one_line_that_says_what_to_do(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_one_point_check_does_not_refuse_vmap():
    eps = jnp.array([0.05, 0.1])
    ubar = jax.vmap(lambda e: es.mean_velocity(es.SwimmerParams(e, 10.0, es.Sinusoid(10.0)), "closed"))(eps)
    assert ubar.shape == (2,)


@pytest.mark.parametrize(
    "options, message",
    [
        (dict(max_iterations=0), "max_iterations"),
        (dict(max_iterations=2.5), "max_iterations"),
        (dict(tol=-1.0), "tol must be > 0"),
        (dict(tol=math.nan), "tol must be finite"),
        (dict(tol="x"), "tol must be a real number"),
        (dict(resolution=0.0), "resolution"),
        (dict(resolution=5.0), "resolution"),
    ],
)
def test_reference_refuses_bad_solver_settings_before_meshing(options, message):
    """``max_iterations=0`` with a tolerance it cannot meet never returned; ``tol < 0`` or NaN ran all 60
    iterations (80-90 s) and reported "did not converge (residual 0.000e+00)"."""
    pytest.importorskip("skfem")
    import time

    from elastoswim.reference.cycle import even_part
    from elastoswim.reference.pair import solve_pair

    start = time.perf_counter()
    with pytest.raises(ValueError, match=message):
        solve_pair(0.1, 4.0, 1.0, **options)
    if "tol" in options:
        with pytest.raises(ValueError, match=message):
            even_part(0.1, 4.0, 1.0, resolution=0.4, **options)
    assert time.perf_counter() - start < 1.0  # refused before any mesh is built
