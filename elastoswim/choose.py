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

Candidates are tried in order of cost (``METHODS``, then the ODE's tolerances from loose to tight),
each at the lowest order that suffices.

What the estimate does not cover, because the reference is the model itself: its own modelling errors.
``MethodChoice.model_errors`` names them with their sizes where the package can measure them, and
``choose_method`` warns when one of them exceeds ``tol`` (no method of this model can then promise it):

- ``"first reflection"``: the first reflection's pair-mobility error at the stroke's closest approach,
  against the exact two-sphere mobility (``rigid_pair.first_reflection_error``): 1 % at L = 4.8,
  2.3 % at L = 4, 9.5 % at L = 3; its effect on Ubar is of that relative order;
- ``"eps expansion"``: the first neglected order, ``(eps max|f|)^(order + 1)`` relative (the estimate of
  ``ExpansionWarning``);
- ``"full order"``: where the stored full-order table reaches (its separations, ``eps max|f|`` within its
  loads), the variant's measured error against the full solution at fixed L (``full_order.model_error``):
  the model's own error, all of it, as far as the quasi-static full problem goes;
- variant "calibrated" (fitted to the full solution, ``elastoswim.calibrated``) has one instead:
  ``"calibration"``, its cross-validated error inside the fitted range, ``inf`` outside it; where an
  asymptotic variant's errors exceed ``tol`` and the calibrated one's does not, the warning says so;
- the quasi-static solid (``nu eps << 1``) is assumed and not estimated.
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass, field

import jax
import jax.numpy as jnp

from . import full_order
from ._validate import ModelWarning
from .cycle import METHODS, mean_velocity
from .dynamics import prescribed_separation
from .params import MIN_QUADRATURE_POINTS, SwimmerConfig, SwimmerParams
from .rigid_pair import first_reflection_error_near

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
    params: SwimmerParams, tol: float, config: SwimmerConfig = SwimmerConfig(), *, relative: bool = True
) -> MethodChoice:
    """The cheapest ``(method, order)`` whose *estimated* error against the reference is <= ``tol``
    (relative to |Ubar| by default). The estimates bound the actual errors (tested over a grid); with
    force actuation the bound on what method "stroke" leaves overstates by up to ~50x (module
    docstring), so a cheaper candidate whose actual error is within that factor below ``tol`` can be
    passed over; with length actuation the estimates are tight. Eager: call it for a representative
    (worst) point of a sweep, then sweep with the returned ``method`` and ``config``. If no candidate
    meets ``tol``, the most accurate is returned with a warning; ``model_errors`` (and a warning where
    one exceeds ``tol``) covers what the reference itself leaves out."""
    if not tol > 0:
        raise ValueError(f"tol must be > 0, got {tol!r}")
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

    model_errors = _model_errors(params, config)

    def chosen(method, changes, estimate, value):
        large = {name: error for name, error in model_errors.items() if error > tol}
        if large:
            calibrated = _calibrated_error(params, config)
            advice = (
                f"; variant 'calibrated' is within ~{calibrated:.1e} of the full solution here"
                if config.variant != "calibrated" and calibrated <= tol
                else ""
            )
            warnings.warn(
                f"choose_method: the estimate ({estimate:.1e}) is against the model itself; its own "
                + ", ".join(f"{name} error (~{error:.1e})" for name, error in large.items())
                + f" exceeds tol = {tol:.1e}: no method of this model can promise it"
                + advice,
                ModelWarning,
                stacklevel=3,
            )
        return MethodChoice(method, config.replace(**changes), estimate, value, estimates, model_errors)

    values = {method: {top: ubar(method)} for method in METHODS[:-1]}
    _closed, quadrature, stroke = (values[m][top] for m in METHODS[:-1])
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
    for method in METHODS[:-1]:
        for k in orders:
            if k not in values[method]:
                values[method][k] = ubar(method, order=k)
            estimate = (abs(values[method][k] - stroke) + remainder) / scale
            estimates[(method, k)] = estimate
            if estimate <= tol:
                return chosen(method, dict(order=k), estimate, values[method][k])
    # The ODE with constant tsit5 steps (cheapest below the quadratures on the accuracy-cost chart):
    # its error by step doubling; then adaptive, by tightening the tolerance.
    constant = {}
    for n in CONSTANT_STEPS:
        for m in (n, 2 * n):
            if m not in constant:
                constant[m] = ubar("ode", **_constant(m))
        estimate = ODE_SAFETY * abs(constant[n] - constant[2 * n]) / scale
        estimates[("ode", top, "constant", n)] = estimate
        if estimate <= tol:
            return chosen("ode", _constant(n), estimate, constant[n])
    ode = {r: ubar("ode", rtol=r, atol=r * ODE_ATOL_RATIO) for r in ODE_RTOLS}
    ode[REFERENCE["rtol"]] = reference_velocity(params, config)
    rtols = [*ODE_RTOLS, REFERENCE["rtol"]]
    for r, tighter in itertools.pairwise(rtols):
        estimate = ODE_SAFETY * abs(ode[r] - ode[tighter]) / scale
        estimates[("ode", top, r)] = estimate
        if estimate <= tol:
            return chosen("ode", dict(rtol=r, atol=r * ODE_ATOL_RATIO), estimate, ode[r])
    best = min(estimates, key=estimates.get)
    warnings.warn(
        f"choose_method: no candidate meets tol = {tol:.1e}; the most accurate, {best}, has an "
        f"estimated error of {estimates[best]:.1e}",
        stacklevel=2,
    )
    changes = candidate_changes(best)
    return chosen(best[0], changes, estimates[best], ubar(best[0], **changes))


def _closest_approach(params: SwimmerParams, config: SwimmerConfig) -> float:
    """The smallest separation of the leading-order stroke over a period (256 samples)."""
    t = jnp.arange(256) * (params.forcing.period / 256)
    return float(jnp.min(jax.vmap(lambda t: prescribed_separation(t, params.L, params.forcing, config))(t)))


def _calibrated_error(params: SwimmerParams, config: SwimmerConfig) -> float:
    """Variant "calibrated"'s error against the full solution: its cross-validated error inside the
    fitted range (``calibrated.cross_validation``, interior separations), ``inf`` outside it (the fitted
    powers extrapolate), where the stroke's closest approach counts as the separation."""
    from .calibrated import calibrated_range, cross_validated_error, reach_at

    forcing = params.forcing
    closest = _closest_approach(params, config)
    if closest < calibrated_range()[0][0] or float(params.eps) * forcing.peak() > reach_at(closest):
        return math.inf
    return cross_validated_error()


def _model_errors(params: SwimmerParams, config: SwimmerConfig) -> dict:
    """The model's own errors that the estimates leave out, relative (module docstring)."""
    forcing = params.forcing
    if config.variant == "calibrated":
        return {"calibration": _calibrated_error(params, config)}
    closest = _closest_approach(params, config)
    errors = {
        "first reflection": first_reflection_error_near(closest),
        "eps expansion": (float(params.eps) * forcing.peak()) ** (config.order + 1),
    }
    measured = full_order.model_error(config.variant, float(params.eps) * forcing.peak(), float(params.L))
    if measured is not None:  # the full solution's verdict, where its table reaches
        errors["full order"] = measured
    return errors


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
