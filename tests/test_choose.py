"""choose_method over a grid: the chosen model meets tol against the reference, its estimate is an
upper bound of its actual error, and no cheaper candidate that meets tol is passed over."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest

import elastoswim as es
from elastoswim.choose import candidate_changes, choose_method, reference_velocity

GRID = [
    (variant, actuation, eps, L, nu)
    for variant, actuation in (("paper", "force"), ("consistent", "force"), ("consistent", "length"))
    for eps, L, nu in itertools.product((0.02, 0.2), (4.0, 40.0), (2.0, 10.0))
    if L - 4 / nu > 2.3
]
TOLS = (1e-1, 1e-3, 1e-6)
# The reference ODE's own relative round-off (the two spheres' O(1) velocities cancel in Ubar): an actual
# error below it is not measured (seen: 2e-14 against an estimate of 1.5e-14 on the dependency floors).
REFERENCE_ROUNDOFF = 1e-13
# How far the bound on what method "stroke" leaves may overstate it with force actuation (choose.py).
OVERSTATEMENT = 50.0


def actual_error(params, method, config, reference):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", es.ExpansionWarning)
        return abs(float(es.mean_velocity(params, method, config)) / reference - 1)


def candidate_config(config, key):
    return config.replace(**candidate_changes(key))


@pytest.mark.parametrize("variant, actuation, eps, L, nu", GRID)
def test_choice_meets_tol_and_is_the_cheapest(variant, actuation, eps, L, nu):
    config = es.SwimmerConfig(variant=variant, actuation=actuation)
    params = es.SwimmerParams(eps, L, es.Sinusoid(nu))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", es.ExpansionWarning)
        reference = reference_velocity(params, config)
        choices = [choose_method(params, tol, config) for tol in TOLS]
    for tol, choice in zip(TOLS, choices, strict=True):
        error = actual_error(params, choice.method, choice.config, reference)
        assert error <= tol, (tol, choice.method, choice.config.order, error)
        # the estimate bounds the actual error, down to the reference ODE's own round-off
        assert error <= max(choice.estimate, REFERENCE_ROUNDOFF) * (1 + 1e-9)
        np.testing.assert_allclose(
            choice.value, es.mean_velocity(params, choice.method, choice.config), rtol=1e-12
        )
        # every candidate tried before the chosen one (cheaper) was rejected rightly: it misses tol,
        # up to the stated overstatement of the "stroke" remainder bound with force actuation
        slack = OVERSTATEMENT if actuation == "force" else 1 + 1e-6
        for key, estimate in choice.estimates.items():
            if estimate <= tol:  # the chosen one
                continue
            cheaper = actual_error(params, key[0], candidate_config(config, key), reference)
            assert estimate >= cheaper * (1 - 1e-9), key
            assert cheaper > tol / slack, (tol, key, cheaper, estimate)


def test_tighter_tolerances_never_choose_cheaper_methods():
    params = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    ranks = []
    for tol in (0.5, 1e-1, 1e-2, 1e-3, 1e-5, 1e-7):
        choice = choose_method(params, tol)
        ode_rank = (
            (
                choice.config.step == "adaptive",
                -choice.config.rtol if choice.config.step == "adaptive" else choice.config.steps_per_cycle,
            )
            if choice.method == "ode"
            else (False, 0)
        )
        ranks.append((es.METHODS.index(choice.method), *ode_rank))
    assert ranks == sorted(ranks)
    assert ranks[0][0] == 0 and ranks[-1][0] == es.METHODS.index("ode")  # closed form at 50 %, ODE at 1e-7


def test_paper_variant_needs_order_three_and_consistent_order_one():
    """The paper's sinusoid swimmer moves only at O(eps^3); the consistent one already at O(eps)."""
    p = es.SwimmerParams(0.05, 40.0, es.Sinusoid(10.0))
    assert choose_method(p, 0.1, es.SwimmerConfig(variant="paper")).config.order == 3
    assert choose_method(p, 0.1).config.order == 1  # the default variant, "consistent"


def test_unreachable_tolerance_warns_and_bad_tol_raises():
    p = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    with pytest.warns(UserWarning, match="no candidate meets tol"):
        choice = choose_method(p, 1e-30)
    assert choice.method == "ode"
    with pytest.raises(ValueError, match="tol must be a number > 0"):
        choose_method(p, 0.0)


@pytest.mark.slow
def test_constant_step_configurations_are_judged_with_adaptive_odes():
    """With constant steps rtol would not matter and U(r) - U(r/100) would vanish: the ODE candidates
    and the reference are adaptive whatever config.step says."""
    p = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    choice = choose_method(p, 1e-6, es.SwimmerConfig(step="constant", steps_per_cycle=4))
    assert choice.method == "ode" and choice.estimate > 0
    assert choice.config.step == "adaptive" or choice.config.steps_per_cycle >= 8


def test_model_errors_name_what_the_estimate_leaves_out():
    """The estimate is against the model itself; its own first-reflection error (at the stroke's closest
    approach, L - 4/nu for the sinusoid) and the first neglected eps order come with the choice, and a
    tolerance below them is flagged: no method of this model can promise it."""
    import elastoswim.rigid_pair as ts

    config = es.SwimmerConfig(variant="consistent", actuation="length")
    near = es.SwimmerParams(0.1, 4.0, es.Sinusoid(10.0))
    with pytest.warns(es.ModelWarning, match=r"first reflection error \(~3\.\de-02\).* exceeds tol"):
        choice = choose_method(near, 1e-3, config)
    # the full solution's table reaches L = 4: the model's measured error there (1.1e-2) comes with it
    assert 1e-3 < choice.model_errors["full order"] < 3e-2
    np.testing.assert_allclose(
        choice.model_errors["first reflection"], float(ts.first_reflection_error(3.6)), rtol=1e-6
    )
    np.testing.assert_allclose(choice.model_errors["eps expansion"], 0.1**4, rtol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error", es.ModelWarning)
        # far apart, and slow enough (nu eps = 0.02) for the quasi-static solid to be within tol too
        far = choose_method(es.SwimmerParams(0.1, 40.0, es.Sinusoid(0.2, 0.05)), 1e-3, config)
    assert far.model_errors["first reflection"] < 1e-3


def _scene_reference(params, scene):
    tight = scene.replace(model=scene.model.replace(**es.choose.REFERENCE, order=3))
    return float(es.scene_mean_velocity(params, tight))


@pytest.mark.slow
def test_the_swimmers_scene_is_chosen_for_as_the_swimmer():
    """The two-sphere scene gets the swimmer's own choice (its closed forms and quadratures), the config
    returned as the scene's."""
    scene = es.Scene(("elastic", "rigid"), ("length",), es.SwimmerConfig(variant="consistent"))
    params = es.SceneParams(0.1, [10.0], [es.Sinusoid(2.0)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", es.ModelWarning)
        choice = choose_method(params, 1e-3, scene)
        swimmer, config = es.as_swimmer(params, scene)
        alone = choose_method(swimmer, 1e-3, config)
    assert (choice.method, choice.estimate, choice.value) == (alone.method, alone.estimate, alone.value)
    assert isinstance(choice.config, es.Scene) and choice.config.spheres == scene.spheres
    assert float(es.scene_mean_velocity(params, choice.config, choice.method)) == choice.value


@pytest.mark.parametrize(
    "links, tol",
    [
        pytest.param(("length", "length"), 1e-6, marks=pytest.mark.slow),
        (("length", "length"), 1e-9),
        pytest.param(("length", "spring"), 1e-6, marks=pytest.mark.slow),
        pytest.param(("length", "spring"), 1e-9, marks=pytest.mark.slow),
    ],
)
def test_a_scenes_choice_meets_tol(links, tol):
    """Three rigid spheres: prescribed lengths by the quadrature, a spring arm by the ODE; the choice's
    actual error against the reference (dopri8 at rtol 1e-13) is within tol and its estimate."""
    scene = es.Scene(("rigid",) * 3, links, es.SwimmerConfig(variant="consistent"))
    second = es.arm_stroke(1.0, 0.7, 0.2) if links[1] == "length" else es.Spring(0.5, 8.0)
    params = es.SceneParams(0.0, [6.0 + np.cos(1.0), 8.0], [es.arm_stroke(1.0, 1.0, 1.0), second])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", es.ModelWarning)
        choice = choose_method(params, tol, scene)
    assert choice.method == ("quadrature" if links[1] == "length" else "ode")
    actual = abs(choice.value / _scene_reference(params, scene) - 1)
    assert actual <= max(tol, REFERENCE_ROUNDOFF), (choice.estimates, actual)
    assert actual <= max(choice.estimate, REFERENCE_ROUNDOFF)
    assert float(es.scene_mean_velocity(params, choice.config, choice.method)) == choice.value
    assert "first reflection" in choice.model_errors


@pytest.mark.slow  # 25 s of compiles: one per quadrature and order
def test_an_elastic_scene_is_chosen_the_lowest_order_that_fits():
    """An elastic middle sphere: a loose tol takes a lower order than the model's, a tight one the top
    order; both within tol of the reference."""
    model = es.SwimmerConfig(variant="consistent", sliding=False)
    scene = es.Scene(("rigid", "elastic", "rigid"), ("length", "length"), model)
    params = es.SceneParams(
        0.05, [6.0 + np.cos(1.0), 8.0], [es.arm_stroke(1.0, 1.0, 1.0), es.arm_stroke(1.0, 0.7, 0.2)]
    )
    # the reference: the quadrature at 512 points, the model's exact cycle mean to round-off
    # (test_scene.py::test_scenes_of_prescribed_lengths_are_a_quadrature), cheaper than compiling an ODE
    exact = scene.replace(model=model.replace(quadrature_points=512))
    reference = float(es.scene_mean_velocity(params, exact, "quadrature"))
    orders = []
    for tol in (1e-2, 1e-6):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", es.ModelWarning)
            choice = choose_method(params, tol, scene)
        assert abs(choice.value / reference - 1) <= tol, choice.estimates
        orders.append(choice.config.model.order)
    assert orders[0] < 3 and orders[1] == 3, orders
    assert "eps expansion" in choice.model_errors
