"""Model no more than a scene needs: the cheapest method and model order that meet an error tolerance.

The reference is the full model of ``config`` (its ``order``, full first-reflection fields, finite
stroke), integrated by the ODE at a tight tolerance. The best estimate of the reference that costs
no more than a quadrature is method "stroke" at the full order; the error of a cheaper model
(truncation at order k, the far field of "closed", the small stroke of "closed" and "quadrature") is
its signed distance from it, ``|U_(method, k) - U_stroke|`` (the far-field and stroke errors of
"closed" have opposite signs and partly cancel), plus what "stroke" itself leaves:

- with force actuation, the second order in stroke/L and the O(eps) drift of L, bounded by
  ``STROKE_REMAINDER * d^2 |Ubar|`` with ``d = |stroke/quadrature - 1|`` (on a grid of eps, L, nu and
  both variants the remainder is 0.01-0.2 d^2 |Ubar|: the bound holds and overstates it by 2.5-50x,
  most at large L where the remainder falls as d^2/L); with length actuation, nothing: "stroke" is
  the ODE's model;
- round-off: ``ROUNDOFF * max|f|`` absolute (the O(f) velocities of the two spheres cancel in Ubar).

- the quadrature's resolution: ``|U_stroke(N/2) - U_stroke(N)|`` (N = ``config.quadrature_points``).

The ODE with n constant tsit5 steps per cycle (n = 8 ... 64; on the accuracy-cost chart they beat
every adaptive setting) is estimated by step doubling, ``ODE_SAFETY |U(n) - U(2n)|``; the adaptive ODE
at rtol r by ``ODE_SAFETY |U(r) - U(r')|`` with r' the next
tighter tolerance (the last, 1e-12, against the reference), computed only if nothing cheaper meets tol.
If |Ubar| = 0 the tolerance is absolute.

Candidates are tried in order of cost (``methods.REGISTRY``, then the ODE's tolerances from loose to tight),
each at the lowest order that suffices.

Scenes (``SceneParams`` and a ``Scene`` in place of the swimmer's params and config): the swimmer's scene
is chosen for as the swimmer (``scene.as_swimmer``); any other scene by its quadrature (all links length
links: points doubled, ``SCENE_QUADRATURE_POINTS``) or the ODE's candidates above, at the top order, then
the lowest order whose difference from the top order, added to the estimate, still meets tol. Its
``model_errors`` are the first reflection at the closest approach of any neighbours over one period of the
chosen run, and the eps expansion at the largest ``eps_i |f_i|`` of its elastic spheres (``scene.expansion_size``).

What the estimate does not cover, because the reference is the model itself: its own modelling errors.
``MethodChoice.model_errors`` names them with their sizes where the package can measure them, and
``choose_method`` warns when one of them exceeds ``tol`` (no method of this model can then promise it):

- ``"first reflection"``: the first reflection's pair-mobility error at the stroke's closest approach,
  against the exact two-sphere mobility (``rigid_pair.first_reflection_error``): 1 % at L = 4.8,
  2.3 % at L = 4, 9.5 % at L = 3; its effect on Ubar is of that relative order;
- ``"eps expansion"``: the first neglected order, ``(eps max|f|)^(order + 1)`` relative (the estimate of
  ``ExpansionWarning``);
- ``"full order"``: where the stored full-order table reaches (its separations, ``eps max|f|`` within its
  loads), the variant's measured error against the full solution at fixed L (``comparison.model_error``):
  the model's own error, all of it, as far as the quasi-static full problem goes;
- variant "calibrated" (fitted to the full solution, ``elastoswim.calibrated``) has one instead:
  ``"calibration"``, its cross-validated error inside the fitted range, ``inf`` outside it; where an
  asymptotic variant's errors exceed ``tol`` and the calibrated one's does not, the warning says so;
- ``"quasi-static solid"``: what the solid model's treatment of time leaves (``cycle.frequency_error``):
  with ``dynamics="quasi-static"`` the relaxation of B's O(eps) P2 shape it misses, ``1 - <f phi>/<f^2>``
  (0.022 at nu eps = 0.1, 0.69 at nu eps = 1 for the sinusoid); with ``dynamics="relaxing"`` the share of
  its higher-order shapes, which stay quasi-static. Where it exceeds tol under the quasi-static model,
  the warning says what the relaxing one estimates.
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass, field, replace
from functools import partial

import jax.numpy as jnp
import numpy as np

from ._validate import ModelWarning, warn_user
from .calibrated import calibrated_range, cross_validated_error, reach_at
from .comparison import model_error
from .cycle import frequency_error, mean_velocity, stroke_closest_approach
from .methods import QUADRATURES, cost_rank
from .params import MIN_QUADRATURE_POINTS, SwimmerConfig, SwimmerParams, params_leaf, with_leaves
from .rigid_pair import first_reflection_error_near
from .scene import (
    Scene,
    SceneParams,
    as_swimmer,
    expansion_size,
    is_swimmer,
    scene_mean_velocity,
    scene_methods,
    simulate_scene,
)

# Bound on what the "stroke" quadrature leaves, per d^2 |Ubar| (module docstring).
STROKE_REMAINDER = 0.5
# Absolute round-off of a cycle mean of O(f) velocities whose O(f) parts cancel, per max|f|.
ROUNDOFF = 1e-16
# Constant tsit5 steps per cycle tried before the adaptive ODE (each judged against twice as many).
CONSTANT_STEPS = (8, 16, 32, 64)
# The ODE's tolerances, loosest first (atol = rtol * ODE_ATOL_RATIO), and the reference's.
ODE_RTOLS = (1e-6, 1e-8, 1e-10, 1e-12)
ODE_ATOL_RATIO = 1e-3
# |U(r) - U(r/100)| estimates the error at r up to the error at r/100 (~1 %): a factor 2 covers it.
ODE_SAFETY = 2.0
REFERENCE = dict(solver="dopri8", rtol=1e-13, atol=1e-16)
# A scene's quadrature points per period tried (each judged against twice as many).
SCENE_QUADRATURE_POINTS = (16, 32, 64, 128, 256)


@dataclass(frozen=True)
class MethodChoice:
    """``method`` and ``config`` to pass to ``mean_velocity``; ``estimate`` its estimated error against
    the reference (relative to |Ubar| unless ``relative=False`` was asked); ``value`` the Ubar it gave;
    ``estimates`` every candidate tried, ``{(method, order[, rtol | "constant", steps]): estimate}``
    (``candidate_changes`` turns a key into its config changes); ``model_errors`` the model's own errors
    that ``estimate`` leaves out (module docstring), relative to |Ubar|."""

    method: str
    config: SwimmerConfig
    estimate: float
    value: float
    estimates: dict
    model_errors: dict = field(default_factory=dict)


def reference_velocity(params: SwimmerParams, config: SwimmerConfig = SwimmerConfig()) -> float:
    """The reference Ubar: the ODE of the full model of ``config``, dopri8 at rtol 1e-13."""
    return float(mean_velocity(params, "ode", config.replace(**REFERENCE)))


def choose_method(
    params: SwimmerParams | SceneParams,
    tol: float,
    config: SwimmerConfig | Scene = SwimmerConfig(),
    *,
    relative: bool = True,
    at_least: tuple | None = None,
) -> MethodChoice:
    """The cheapest ``(method, order)`` whose *estimated* error against the reference is <= ``tol``
    (relative to |Ubar| by default); for a scene, ``params`` a ``SceneParams`` and ``config`` its ``Scene``
    (then ``MethodChoice.config`` is the chosen ``Scene``). ``at_least`` (a key of ``estimates``, the
    swimmer's): candidates before it in the search order (``candidate_rank``) are passed over, as
    ``choose_for_grid`` needs. The estimates bound the actual errors (tested over a grid); with
    force actuation the bound on what method "stroke" leaves overstates by up to ~50x (module
    docstring), so a cheaper candidate whose actual error is within that factor below ``tol`` can be
    passed over; with length actuation the estimates are tight. Eager: call it for a representative
    (worst) point of a sweep, then sweep with the returned ``method`` and ``config``. If no candidate
    meets ``tol``, the most accurate is returned with a warning; ``model_errors`` (and a warning where
    one exceeds ``tol``) covers what the reference itself leaves out."""
    check_tolerance(tol, "choose_method")
    if isinstance(params, SceneParams):
        if at_least is not None:
            raise ValueError("choose_method: at_least is the swimmer's (a scene's candidates differ)")
        return _choose_for_scene(params, tol, config, relative)
    floor = candidate_rank(at_least) if at_least is not None else ()  # () precedes every rank
    if not isinstance(config, SwimmerConfig):
        raise TypeError("config must be a SwimmerConfig")
    top = config.order

    if config.step != "adaptive":  # the ODE candidates and the reference are adaptive (rtol must matter)
        config = config.replace(step="adaptive")

    def ubar(method, **changes):
        with (
            warnings.catch_warnings()
        ):  # candidates are tried on purpose; the choice reports the model's errors
            warnings.simplefilter("ignore", ModelWarning)
            return float(mean_velocity(params, method, config.replace(**changes)))

    def chosen(method, changes, estimate, value):
        if any(error > tol for error in model_errors.values()):
            calibrated = _calibrated_error(params, config)
            advice = (
                f"; variant 'calibrated' is within ~{calibrated:.1e} of the full solution here"
                if config.variant != "calibrated" and calibrated <= tol
                else ""
            )
            if model_errors.get("quasi-static solid", 0) > tol and config.dynamics == "quasi-static":
                relaxing = frequency_error(params, config, dynamics="relaxing")
                advice += (
                    f"; dynamics='relaxing'{' (variant consistent)' if config.variant == 'paper' else ''} "
                    f"leaves ~{relaxing:.1e} of the solid's time dependence"
                )
            _warn_model_errors(estimate, model_errors, tol, advice)
        return MethodChoice(method, config.replace(**changes), estimate, value, estimates, model_errors)

    # The model first: it checks the inputs (contact, L <= 2, ...) with its own errors, which the model
    # errors' host arithmetic below would turn into a ZeroDivisionError or a NaN.
    values = {method: {top: ubar(method)} for method in QUADRATURES}
    model_errors = _model_errors(params, config)
    quadrature, stroke = values["quadrature"][top], values["stroke"][top]
    scale = abs(stroke) if relative else 1.0
    if scale == 0.0:  # Ubar = 0 (e.g. a rigid or symmetric swimmer): only an absolute tolerance is meaningful
        scale = 1.0
    # The best cheap estimate of the reference is "stroke" at the full order, uncertain by `remainder`;
    # errors are measured from it with their signs (the far-field and stroke errors of "closed" may cancel).
    remainder = ROUNDOFF * params.forcing.peak()
    # the quadrature's own resolution: halving its points (spectral for smooth forcing, so an upper bound)
    coarse = ubar("stroke", quadrature_points=max(config.quadrature_points // 2, MIN_QUADRATURE_POINTS))
    remainder += abs(coarse - stroke)
    if config.actuation == "force":
        d = abs(stroke / quadrature - 1) if quadrature else 1.0
        remainder += STROKE_REMAINDER * d**2 * abs(stroke)
    estimates = {}
    orders = (top,) if config.variant == "calibrated" else range(top + 1)  # fitted at order 3 only
    for method in QUADRATURES:
        for k in orders:
            if candidate_rank((method, k)) < floor:
                continue
            if k not in values[method]:
                values[method][k] = ubar(method, order=k)
            estimate = (abs(values[method][k] - stroke) + remainder) / scale
            estimates[(method, k)] = estimate
            if estimate <= tol:
                return chosen(method, dict(order=k), estimate, values[method][k])
    for setting, changes, error, value in _ode_candidates(
        partial(ubar, "ode"), lambda: reference_velocity(params, config)
    ):
        key = ("ode", top, *setting)
        estimates[key] = error / scale
        if error / scale <= tol and candidate_rank(key) >= floor:
            return chosen("ode", changes, error / scale, value)
    best = _most_accurate(estimates, tol)
    changes = candidate_changes(best)
    return chosen(best[0], changes, estimates[best], ubar(best[0], **changes))


def check_tolerance(tol, where: str) -> None:
    """``ValueError`` unless ``tol`` is a real number > 0 (a string from a command line, NaN, 0 or less
    would otherwise fail far from here, or meet no candidate silently)."""
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.floating, np.integer)) or not tol > 0:
        raise ValueError(f"{where}: tol must be a number > 0, got {tol!r}")


def candidate_rank(key: tuple) -> tuple:
    """A swimmer candidate's place in ``choose_method``'s search order, cheapest first: the three cheap
    methods by cost (``methods.REGISTRY``) and order, then the ODE's constant steps by their count, then its
    adaptive tolerances from loose to tight."""
    method, order, *rest = key
    if not rest:
        return (cost_rank(method), order, 0.0)
    if rest[0] == "constant":
        return (cost_rank("ode"), 0, float(rest[1]))
    return (cost_rank("ode") + 1, 0, -math.log10(rest[0]))


def grid_corners(params: SwimmerParams, grid) -> list[SwimmerParams]:
    """``params`` at every corner of a sweep's grid (``sweep.grid_params``): each scalar axis at its
    smallest and largest value, an array axis (such as ``"forcing.sin"``) at its first and last entry."""
    ends = []
    for name, values in grid.items():
        values = np.asarray(values, dtype=params_leaf(params, name).dtype)
        if values.ndim == 0 or values.shape[0] == 0:
            raise ValueError(f"grid axis {name!r} must hold at least one value, got {values.tolist()!r}")
        pair = (values.min(), values.max()) if values.ndim == 1 else (values[0], values[-1])
        # one end where they coincide (a single value): keyed by their bytes, so arrays compare too
        ends.append([(name, v) for v in {np.asarray(v).tobytes(): v for v in pair}.values()])
    corners = []
    for corner in itertools.product(*ends):
        names = [name for name, _ in corner]
        corners.append(with_leaves(params, names, [jnp.asarray(v) for _, v in corner]))
    return corners


def choose_for_grid(
    params: SwimmerParams, grid, tol: float, config: SwimmerConfig = SwimmerConfig(), *, relative: bool = True
) -> MethodChoice:
    """One ``(method, config)`` for a whole sweep: ``choose_method`` at every corner of the grid
    (``grid_corners``), each corner asked again for at least the most demanding choice so far
    (``candidate_rank``), until every corner accepts the same candidate, so its estimate meets ``tol``
    at each corner. The returned choice is the worst corner's (its ``estimate``, ``value`` and
    ``estimates``), with each model error the largest over the corners. Assumes the corners are the
    hardest points (the errors are monotone along each axis), as they are over eps, L and nu."""
    corners = grid_corners(params, grid)
    key = None
    while True:
        with warnings.catch_warnings():  # the model errors are reported once, from the final choice
            warnings.simplefilter("ignore", ModelWarning)
            choices = [choose_method(p, tol, config, relative=relative, at_least=key) for p in corners]
        keys = [choice_key(choice) for choice in choices]
        demanding = max(keys, key=candidate_rank)
        if all(k == demanding for k in keys):
            break
        key = demanding
    worst = max(choices, key=lambda choice: choice.estimate)
    model_errors = {
        name: max(choice.model_errors.get(name, 0.0) for choice in choices) for name in worst.model_errors
    }
    _warn_model_errors(worst.estimate, model_errors, tol)
    return replace(worst, model_errors=model_errors)


def choice_key(choice: MethodChoice) -> tuple:
    """The ``estimates`` key of a swimmer choice."""
    config = choice.config
    if choice.method != "ode":
        return (choice.method, config.order)
    if config.step == "constant":
        return ("ode", config.order, "constant", config.steps_per_cycle)
    return ("ode", config.order, config.rtol)


def _most_accurate(estimates: dict, tol: float):
    """The key of the smallest estimate, with a warning that none meets ``tol``."""
    best = min(estimates, key=estimates.get)
    warn_user(
        f"choose_method: no candidate meets tol = {tol:.1e}; the most accurate, {best}, has an "
        f"estimated error of {estimates[best]:.1e}",
        ModelWarning,
    )
    return best


def _warn_model_errors(estimate: float, model_errors: dict, tol: float, advice: str = "") -> None:
    large = {name: error for name, error in model_errors.items() if error > tol}
    if large:
        warn_user(
            f"choose_method: the estimate ({estimate:.1e}) is against the model itself; its own "
            + ", ".join(f"{name} error (~{error:.1e})" for name, error in large.items())
            + f" exceeds tol = {tol:.1e}: no method of this model can promise it"
            + advice,
            ModelWarning,
        )


def _ode_candidates(ubar, reference):
    """``(setting, changes, error, value)`` of the ODE's candidates, cheapest first, each computed when
    asked for: constant tsit5 steps (cheapest below the quadratures on the accuracy-cost chart) by step
    doubling, then the adaptive tolerances by tightening (the last against ``reference()``).
    ``ubar(**changes)`` is the ODE's Ubar with the config changes; ``error`` is absolute."""
    for (n,), changes, error, value in _by_doubling(ubar, CONSTANT_STEPS, _constant):
        yield ("constant", n), changes, error, value
    ode = {r: ubar(rtol=r, atol=r * ODE_ATOL_RATIO) for r in ODE_RTOLS}
    ode[REFERENCE["rtol"]] = reference()
    for r, tighter in itertools.pairwise([*ODE_RTOLS, REFERENCE["rtol"]]):
        yield (r,), dict(rtol=r, atol=r * ODE_ATOL_RATIO), ODE_SAFETY * abs(ode[r] - ode[tighter]), ode[r]


def _by_doubling(ubar, counts, changes_of):
    """``((n,), changes, error, value)`` for each resolution n of ``counts`` (steps or points per period),
    cheapest first and computed when asked for: ``ubar(**changes_of(n))`` with its error by doubling n,
    ``ODE_SAFETY |U(n) - U(2n)|`` (absolute)."""
    values = {}
    for n in counts:
        for m in (n, 2 * n):
            if m not in values:
                values[m] = ubar(**changes_of(m))
        yield (n,), changes_of(n), ODE_SAFETY * abs(values[n] - values[2 * n]), values[n]


def _choose_for_scene(params: SceneParams, tol: float, scene: Scene, relative: bool) -> MethodChoice:
    """``choose_method`` for a scene: the swimmer's scene by the swimmer's own choice (its closed forms and
    quadratures), its config turned back into the scene's; any other scene by the cheapest of its
    quadrature (all links length links) or the ODE's candidates at the top order, then the lowest order
    whose difference from the top order still fits (``estimates`` keys ``(method, order, setting)``)."""
    if not isinstance(scene, Scene):
        raise TypeError("choose_method: for SceneParams, config must be the Scene")
    if is_swimmer(scene):
        swimmer, config = as_swimmer(params, scene)
        choice = choose_method(swimmer, tol, config, relative=relative)
        model = choice.config.replace(actuation="force", orientation=1)
        return replace(choice, config=scene.replace(model=model))
    top, model = scene.model.order, scene.model.replace(step="adaptive")

    def ubar(method, **changes):
        with warnings.catch_warnings():  # candidates are tried on purpose
            warnings.simplefilter("ignore", ModelWarning)
            return float(scene_mean_velocity(params, scene.replace(model=model.replace(**changes)), method))

    if "quadrature" in scene_methods(scene):
        # spectral: the difference of n and 2n points bounds the error of n
        candidates = _by_doubling(partial(ubar, "quadrature"), SCENE_QUADRATURE_POINTS, _points)
        method = "quadrature"
    else:
        method = "ode"
        candidates = _ode_candidates(partial(ubar, "ode"), lambda: ubar("ode", **REFERENCE))
    estimates, tried = {}, {}
    for setting, changes, error, value in candidates:
        scale = abs(value) if relative and value else 1.0
        key = (method, top, *setting)
        estimates[key], tried[key] = error / scale, (changes, error, value, scale)
        if error / scale <= tol:
            break
    else:
        key = _most_accurate(estimates, tol)
    changes, error, value, scale = tried[key]
    # the lowest order that still fits: its difference from the top order (same method and setting) added
    chosen_order, estimate = top, estimates[key]
    if scene.elastic:  # a rigid scene's tables do not depend on the order
        for k in range(top):
            lower = ubar(method, order=k, **changes)
            candidate = (error + abs(lower - value)) / scale
            estimates[(method, k, *key[2:])] = candidate
            if candidate <= tol:
                chosen_order, estimate, value = k, candidate, lower
                break
    chosen = scene.replace(model=model.replace(order=chosen_order, **changes))
    model_errors = _scene_model_errors(params, chosen)
    _warn_model_errors(estimate, model_errors, tol)
    return MethodChoice(method, chosen, estimate, value, estimates, model_errors)


def _scene_model_errors(params: SceneParams, scene: Scene) -> dict:
    """A scene's own errors that the estimates leave out, relative: the first reflection at the closest
    approach of any neighbours over the chosen run, and the eps expansion at the largest eps_i |f_i| of its
    elastic spheres (module docstring)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelWarning)
        closest = float(
            jnp.min(simulate_scene(params, scene.replace(model=scene.model.replace(cycles=1))).lengths)
        )
    errors = {"first reflection": first_reflection_error_near(closest)}
    if scene.elastic:
        errors["eps expansion"] = expansion_size(params, scene) ** (scene.model.order + 1)
    return errors


def _closest_approach(params: SwimmerParams, config: SwimmerConfig) -> float:
    """The smallest separation of the leading-order stroke over a period (``cycle.stroke_closest_approach``)."""
    return float(stroke_closest_approach(params, config))


def _calibrated_error(params: SwimmerParams, config: SwimmerConfig) -> float:
    """Variant "calibrated"'s error against the full solution: its cross-validated error inside the
    fitted range (``calibration.cross_validation``, interior separations), ``inf`` outside it (the fitted
    powers extrapolate), where the stroke's closest approach counts as the separation."""
    forcing = params.forcing
    closest = _closest_approach(params, config)
    if closest < calibrated_range()[0][0] or float(params.eps) * forcing.peak() > reach_at(closest):
        return math.inf
    return cross_validated_error()


def _model_errors(params: SwimmerParams, config: SwimmerConfig) -> dict:
    """The model's own errors that the estimates leave out, relative (module docstring)."""
    forcing = params.forcing
    solid = {"quasi-static solid": frequency_error(params, config)} if config.order >= 1 else {}
    if config.variant == "calibrated":
        return {"calibration": _calibrated_error(params, config), **solid}
    closest = _closest_approach(params, config)
    errors = {
        "first reflection": first_reflection_error_near(closest),
        "eps expansion": (float(params.eps) * forcing.peak()) ** (config.order + 1),
        **solid,
    }
    measured = model_error(config.variant, float(params.eps) * forcing.peak(), float(params.L))
    if measured is not None:  # the full solution's verdict, where its table reaches
        errors["full order"] = measured
    return errors


def _points(points: int) -> dict:
    return dict(quadrature_points=points)


def _constant(steps: int) -> dict:
    return dict(solver="tsit5", step="constant", steps_per_cycle=steps)


def candidate_changes(key: tuple) -> dict:
    """The ``SwimmerConfig`` changes of a candidate key of ``MethodChoice.estimates``."""
    _method, order, *rest = key
    if not rest:
        return dict(order=order)
    if rest[0] == "constant":
        return _constant(rest[1])
    return dict(rtol=rest[0], atol=rest[0] * ODE_ATOL_RATIO)
