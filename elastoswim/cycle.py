"""The swimmer's cycle-mean velocity ``Ubar`` four ways, and its sensitivities.

- ``"closed"``: the far-field (slowest power of 1/L of every field), small-stroke limit, in terms of
  the forcing's moments: the instantaneous velocity is a polynomial ``sum_k c_k(L, eps) f^k``, so
  ``Ubar = sum_k c_k <f^k>``. In variant "paper" this is
  ``Ubar = (31/760) eps^2 <f^3> + (8331/17024) eps^3 <f^4> / L^2 + (terms of <f^3> decaying in L)``:
  the first term is B's own drift (its mobility falls as ``U_2 eps^2 f^2``), zero for the sinusoid and
  any forcing with ``f(t + tau/2) = -f(t)``; for the sinusoid ``<f^4> = 3/8`` gives the paper's
  ``24993/136192 eps^3/L^2``.
- ``"quadrature"``: ``<(U_A + U_B)/2>`` over one period at fixed L, of the full first-reflection
  velocities (or of their far-field limit, ``config.far_field``), by the trapezoidal rule.
- ``"stroke"``: the same quadrature along the stroke L(t) instead of at fixed L: the prescribed
  ``L(t) = L - 2 s int f`` of length actuation (then it equals the ODE), or for force actuation the
  leading-order stroke ``dL/dt = -2 s f g(L)`` linearised about L (``g`` the relative mobility of
  the pair). It captures the finite-stroke correction to first order in stroke/L at the cost of a
  quadrature; what it leaves (the stroke's second order, and the O(eps) drift of L) is measured in
  ``choose.py``.
- ``"ode"``: the net midpoint displacement over ``config.cycles`` periods of the ODE (finite stroke).

Under length actuation the force is the internal force that holds the prescribed length; "closed"
then takes the moments of that force, from the series reversion (in eps, to the model's order) of the
pair's stroke rate at fixed L with its full first-reflection mobility ``g(L)`` (the far field of the
swimming terms is kept, not of the actuation: ``g(L)`` is O(1/L) from 1 and would be a large error).

Each method also gives the separation's secular rate ``d<L>/dt`` (``mean_rates``): zero under length
actuation (the stroke is prescribed), and generally not zero under force actuation, where the stroke
does not repeat; ``mean_velocity`` warns (``DriftWarning``) when it rivals Ubar.

Ubar is signed along e_z: positive when the swimmer moves to +z (towards B in the paper's layout).
"""

from __future__ import annotations

from functools import cache, partial

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ._validate import (
    DriftWarning,
    FrequencyWarning,
    ResolutionWarning,
    guard,
    is_concrete,
    overflow_failure,
    readable,
    require_float64,
    warn_expansion,
    warn_user,
)
from .actuation import driving_force, prescribed_separation, relaxed_drive, relaxed_velocity_parts
from .calibrated import warn_outside
from .couplings import (
    Monomials,
    SharedPowers,
    evaluate_monomials,
    far_field,
    merge,
    part_monomials,
    shape_part_monomials,
    sliding_shift_monomials,
    sphere_velocities,
    velocity_degree,
)
from .dynamics import cycle_mean_sensitivities, cycle_means
from .forcing import closest_approach, cycle_mean
from .methods import check_method
from .params import SwimmerConfig, SwimmerParams, array_paths, params_leaf, touches, with_leaves
from .rigid_pair import warn_first_reflection

# DriftWarning when |d<L>/dt| under force actuation exceeds this fraction of |Ubar| (plus round-off).
DRIFT_WARN = 1e-2
# FrequencyWarning when the solid model's estimated error in time (``frequency_error``) exceeds this.
FREQUENCY_WARN = 1e-2
# ResolutionWarning when the adaptive ODE's atol exceeds this fraction of |Ubar| (``_warn_resolution``).
RESOLUTION_WARN = 1e-3


class MeanRates(eqx.Module):
    """Cycle means of one run (units of U_ch): ``velocity`` Ubar of the midpoint along e_z, and
    ``separation`` the secular rate ``d<L>/dt`` (zero under length actuation; under force actuation the
    stroke does not repeat when it is not zero)."""

    velocity: jax.Array
    separation: jax.Array


def quadrature_points(params: SwimmerParams, config: SwimmerConfig) -> int:
    """Points per period: the configuration's, or more where the forcing needs them to be exact."""
    return max(config.quadrature_points, params.forcing.quadrature_minimum(velocity_degree(config)))


@eqx.filter_jit  # compiled: the eager warnings of every call take it (op by op it cost ~0.1 s a call)
def stroke_closest_approach(params: SwimmerParams, config: SwimmerConfig):
    """The smallest separation over a period of the leading-order stroke ``L(t) = L - 2 s int_0^t f``
    (between the quadrature's points too: ``forcing.closest_approach``)."""
    return closest_approach(params.forcing, params.L, config.orientation, quadrature_points(params, config))


def _check_stroke(params: SwimmerParams, config: SwimmerConfig):
    """Error if the leading-order stroke reaches contact, at its closest approach."""
    return eqx.error_if(
        params.L,
        touches(stroke_closest_approach(params, config), params.L),
        "the stroke brings the spheres into contact (min L(t) <= 2 at leading order): increase L or nu, "
        "or lower the amplitude",
    )


@cache
def closed_form_monomials(config: SwimmerConfig) -> tuple[Monomials, Monomials]:
    """Exact far-field cycle means ``sum c eps^n <f^k> L^m`` as ``{(n, k, m): c}`` (``f = f_A``): of the
    midpoint velocity and of the stroke rate ``s (U_B - U_A)`` (force actuation: with the drift of the
    sliding surface's displacement, ``<dD_0/dL shift>``, ``D_0`` the rigid stroke rate). Variant
    "calibrated" has no far field to take (its powers of 1/L are fitted together): its closed form is the
    fixed-L cycle mean of its whole tables."""
    midpoint, drift, sliding = _closed_form_parts(config)
    return midpoint, merge(drift, sliding)


@cache
def _closed_form_parts(config: SwimmerConfig) -> tuple[Monomials, Monomials, Monomials]:
    """``(midpoint, drift, sliding)``: ``closed_form_monomials`` with the drift's sliding part apart, its
    ``(1, 2, m)`` terms standing for ``eps <f shift> L^m``, the shift ``f - f(0)`` when B is quasi-static
    (so ``<f^2>``) and the relaxed rate's integral when it relaxes."""
    calibrated = config.variant == "calibrated"
    tables = config if calibrated else config.replace(far_field=True)
    rigid = {key: c for key, c in part_monomials(config, "stroke")[0].items() if key[0] == 0}
    sliding: Monomials = {}
    for (_, _, m1), c1 in rigid.items():  # (0, 1, m1) d/dL times the shift (1, 1, m2): <f (f - f(0))> = <f^2>
        for (_, _, m2), c2 in sliding_shift_monomials(config).items():
            if m1:
                sliding[(1, 2, m1 - 1 + m2)] = sliding.get((1, 2, m1 - 1 + m2), 0) + m1 * c1 * c2
    drift = dict(part_monomials(tables, "stroke")[0])
    if not calibrated:
        drift, sliding = far_field(drift, sliding)
    return part_monomials(tables, "midpoint")[0], merge(drift, {}), merge(sliding, {})


def forcing_moments(params: SwimmerParams, config: SwimmerConfig):
    """``<f^k>`` over a period, k = 0..4 (exact for a sinusoid and for Fourier forcing)."""
    return params.forcing.moments(velocity_degree(config), quadrature_points(params, config))


def _in_powers_of_f(table: Monomials, eps, separation, degree: int):
    """``[d_0, ..., d_degree]`` with ``sum c eps^n f^k L^m = sum_k d_k f^k`` (arrays), each ``d_k`` by
    ``evaluate_monomials`` (Horner in 1/L, the powers of eps and 1/L shared): a table in eps alone, its
    keys ``(n, n, m)`` read at f = 1 as ``(eps f)^n``."""
    powers = SharedPowers(1.0, separation, eps)
    return [
        evaluate_monomials(
            {(n, n, m): c for (n, k, m), c in table.items() if k == j}, 1.0, separation, eps, powers
        )
        for j in range(degree + 1)
    ]


def _internal_force_series(params: SwimmerParams, config: SwimmerConfig):
    """``powers`` with ``powers[k][j] = [y^j] f^k`` (1 <= k <= j <= degree; ``powers[1]`` the series) of
    ``f = sum_j a_j y^j`` solving ``s (U_B - U_A)(f) = y`` at the rest separation: the reversion of the
    stroke-rate polynomial ``y = sum_k d_k f^k`` (``d_0 = 0``; ``d_k = O(eps^(k-1))``, so the truncation at
    the velocity's degree in f, ``order + 1`` of an asymptotic variant, keeps every term of the model's
    order in eps). Order by order in y: ``[y^j] f^k = sum_i a_i [y^(j-i)] f^(k-1)`` (i <= j - k + 1, so
    for k >= 2 only a_1..a_(j-1) enter), then ``a_1 = 1/d_1`` and ``a_j = -sum_(k>=2) d_k [y^j] f^k / d_1``.
    Each power's coefficients are computed once (O(degree^3) products, the structural zeros skipped)."""
    stroke = part_monomials(config, "stroke")[0]
    degree = velocity_degree(config)
    d = _in_powers_of_f(stroke, params.eps, params.L, degree)
    powers = {1: {1: 1 / d[1]}}  # powers[k][j] = [y^j] f^k
    for j in range(2, degree + 1):
        for k in range(2, j + 1):
            terms = [powers[1][i] * powers[k - 1][j - i] for i in range(1, j - k + 2)]
            powers.setdefault(k, {})[j] = sum(terms[1:], terms[0])
        rest = [d[k] * powers[k][j] for k in range(2, j + 1)]
        powers[1][j] = -sum(rest[1:], rest[0]) / d[1]
    return powers


def _moment_sum(table: Monomials, params, degree: int, moments):
    """``sum_k d_k moments[k]`` of a table in powers of f (``_in_powers_of_f``)."""
    terms = _in_powers_of_f(table, params.eps, params.L, degree)
    return sum(d * m for d, m in zip(terms, moments, strict=True))


def _closed(params, config):
    """``(Ubar, d<L>/dt)`` from the forcing's moments (module docstring)."""
    if config.dynamics == "relaxing":
        return _relaxed_closed(params, config)
    midpoint, stroke_rate = closed_form_monomials(config)
    degree, moments = velocity_degree(config), forcing_moments(params, config)
    if config.actuation == "force":  # sum_k d_k <f^k> of each table
        return tuple(_moment_sum(table, params, degree, moments) for table in (midpoint, stroke_rate))
    # Length actuation: the profile p prescribes the stroke rate y = -2 s p; f = sum_j a_j y^j, and the
    # midpoint velocity sum_k w_k f^k = sum_j (sum_k w_k [y^j] f^k) y^j.
    powers = _internal_force_series(params, config)
    w = _in_powers_of_f(midpoint, params.eps, params.L, degree)
    terms = [
        w[k] * powers[k][j] * (-2.0 * config.orientation) ** j * moments[j]
        for j in range(1, degree + 1)
        for k in range(1, j + 1)
    ]
    ubar = sum(terms[1:], terms[0])
    return ubar, jnp.zeros_like(ubar)


def _relaxed_moments(params, config):
    """``(<phi>, <f phi>), <f shift>, <f^2>`` of a relaxing B at fixed L (``actuation.relaxed_drive``): the moments of
    the relaxed shape's force ``phi`` and of the sliding surface's displacement, sampled over one period
    (exact for a band-limited force)."""
    relaxed = relaxed_drive(params, config, stroke=False)
    points = max(quadrature_points(params, config), params.forcing.quadrature_minimum(2))
    quasi_static = config.replace(dynamics="quasi-static")

    def moments(t):
        f = driving_force(t, params, quasi_static, stroke=False)[0]
        shape, _ = relaxed(t)
        return jnp.stack([shape, f * shape, f * relaxed.rate_integral(t), f * f])

    means = cycle_mean(moments, params.forcing.period, points)
    return means[:2], means[2], means[3]


def _relaxed_closed(params, config):
    """The closed form of a relaxing B: the quasi-static tables' moments with B's shape terms taken in
    ``<f^k phi>`` and the sliding drift in ``<f shift>`` (their harmonic response, ``_relaxed_moments``).
    Under length actuation the quasi-static closed form's O(eps) shape part is corrected by
    ``w (<f phi> - <f^2>)`` of the quasi-static internal force at fixed L (its error O(eps^2 nu eps))."""
    quasi_static = config.replace(dynamics="quasi-static")
    shape_moments, shift, f2 = _relaxed_moments(params, config)
    tables = config if config.variant == "calibrated" else config.replace(far_field=True)
    shape_midpoint = shape_part_monomials(tables, "midpoint")
    if config.actuation == "length":
        ubar, drift = _closed(params, quasi_static)
        return ubar + _moment_sum(shape_midpoint, params, 1, (0.0, shape_moments[1] - f2)), drift
    midpoint, drift, sliding = _closed_form_parts(config)
    degree, moments = velocity_degree(config), forcing_moments(params, config)
    ubar = _moment_sum(midpoint, params, degree, moments) + _moment_sum(
        shape_midpoint, params, 1, shape_moments
    )
    shape_stroke = shape_part_monomials(tables, "stroke")
    sliding_moments = jnp.stack([0.0, 0.0, shift])  # the (1, 2, m) terms read <f shift>
    drift = (
        _moment_sum(drift, params, degree, moments)
        + _moment_sum(shape_stroke, params, 1, shape_moments)
        + _moment_sum(sliding, params, 2, sliding_moments)
    )
    return ubar, drift


@eqx.filter_jit
def _relaxed_share(params, config):
    """``<f phi>/<f^2>`` at fixed L: B's relaxed P2 shape's swimming over its quasi-static one."""
    (_, f_phi), _, f2 = _relaxed_moments(params, config)
    return f_phi / f2


def frequency_error(params: SwimmerParams, config: SwimmerConfig, dynamics: str | None = None) -> float:
    """The estimated error, relative to Ubar, of the solid model's treatment of time (host value;
    docs/physics.md section 2.7). Quasi-static: ``1 - <f phi>/<f^2>``, the relaxation its O(eps) P2 shape
    misses (the consistent model's leading swimming; the paper's O(eps^3) mechanism is taken to relax
    alike). Relaxing: the share of the higher orders in eps, whose shapes stay quasi-static,
    ``(eps max|f|)^2 (<f^2>/<f phi> - 1)`` (none below order 2). ``dynamics``: that of ``config`` (None), or
    the other one's estimate (variant "paper" then taken as "consistent")."""
    dynamics = config.dynamics if dynamics is None else dynamics
    variant = "consistent" if config.variant == "paper" else config.variant
    share = float(_relaxed_share(params, config.replace(variant=variant, dynamics="relaxing")))
    if not share > 0:  # no O(eps) shape swimming to compare with (a zero force)
        return 0.0
    if dynamics == "quasi-static":
        return 1 - share
    if config.order < 2:  # no higher-order shape in the model (what it leaves is the eps expansion's)
        return 0.0
    return (float(params.eps) * params.forcing.peak()) ** 2 * (1 / share - 1)


def _warn_frequency(where: str, params, config: SwimmerConfig) -> None:
    error = frequency_error(params, config)
    if not error > FREQUENCY_WARN:
        return
    nu_eps = float(params.forcing.nu * params.eps)
    if config.dynamics == "quasi-static":
        advice = "B's P2 shape relaxes in (3/2) eps and cannot follow a load this fast; " + (
            "dynamics='relaxing' (variant 'consistent') models it"
            if config.variant == "paper"
            else "SwimmerConfig(dynamics='relaxing') models it"
        )
    else:
        advice = "the relaxing model keeps B's O(eps^2) and O(eps^3) shapes quasi-static"
    warn_user(
        f"{where}: at nu eps = {nu_eps:.3g} the {config.dynamics} solid model's error in Ubar is estimated "
        f"at ~{error:.1e} relative: {advice} (docs/physics.md section 2.7).",
        FrequencyWarning,
    )


def stroke_mobility(separation, config: SwimmerConfig):
    """``g(L) = (U_A - U_B)/(2 f)`` at eps = 0: the pair's relative mobility, ``dL/dt = -2 s f g(L)``
    (``1 - 3/(2L) + 1/L^3`` with the Faxen terms: Rotne-Prager on the axis)."""
    u_a, u_b = sphere_velocities(1.0, separation, jnp.zeros_like(separation), config)
    return (u_a - u_b) / 2


def _quadrature(params, config, along_stroke=False):
    forcing, s = params.forcing, config.orientation
    mobility = stroke_mobility(params.L, config)
    shift = sliding_shift_monomials(config)
    relaxed = relaxed_drive(params, config, stroke=along_stroke)

    def rates(t):
        f, rate = driving_force(t, params, config, stroke=along_stroke, relaxed=relaxed)
        if config.actuation == "length":
            separation = prescribed_separation(t, params.L, forcing, config) if along_stroke else params.L
        else:
            # the leading-order stroke linearised about L (or none), and the sliding surface's O(eps) shift,
            # linear in the rate: the integral of the (relaxed) rate
            separation = params.L - 2 * s * mobility * forcing.integral(t) if along_stroke else params.L
            slid = f - forcing(0.0) if relaxed is None else relaxed.rate_integral(t)
            separation = separation + evaluate_monomials(shift, slid, params.L, params.eps)
        parts = ("midpoint", "stroke")
        return relaxed_velocity_parts(t, f, rate, separation, params, config, parts, relaxed)

    ubar, drift = cycle_mean(rates, forcing.period, quadrature_points(params, config))
    return ubar, drift if config.actuation == "force" else jnp.zeros_like(drift)


def _ode(params, config):
    ubar, drift = cycle_means(params, config)
    return ubar, drift if config.actuation == "force" else jnp.zeros_like(drift)


def _rates(params, method, config):
    """``(Ubar, d<L>/dt)``, every parameter check attached to both (none dropped as dead code)."""
    checked = params.validate()
    if method != "ode" or config.actuation == "length":  # the ODE's event sees a free stroke's contact
        checked = SwimmerParams(checked.eps, _check_stroke(checked, config), checked.forcing)
    method_fn = {
        "closed": _closed,
        "quadrature": _quadrature,
        "stroke": partial(_quadrature, along_stroke=True),
        "ode": _ode,
    }[method]
    out = jnp.stack(method_fn(checked, config))
    out = guard(params.guard(out), overflow_failure(out, "mean_velocity"))
    return out[0], out[1]


_rates_jit = eqx.filter_jit(_rates)


def _check_inputs(params, method, config, where: str = "mean_velocity") -> None:
    """Python-level checks (types, precision)."""
    check_method(method, where)
    if not isinstance(config, SwimmerConfig):
        raise TypeError("config must be a SwimmerConfig")
    if not isinstance(params, SwimmerParams):
        raise TypeError("params must be a SwimmerParams")
    require_float64(params.eps, params.L, *jax.tree.leaves(params.forcing), where=where)
    check_one_point(params, where)


def check_one_point(params: SwimmerParams, where: str) -> None:
    """``ValueError`` unless ``params`` is one parameter point (scalar eps, L and forcing numbers; under
    ``jax.vmap`` the mapped values are scalars): a batch passed whole would be broadcast through the
    model's shapes and fail deep inside it."""
    shapes = {"eps": jnp.shape(params.eps), "L": jnp.shape(params.L), "forcing": params.forcing.point_shape()}
    batched = {name: shape for name, shape in shapes.items() if shape != ()}
    if batched:
        raise ValueError(
            f"{where} takes one parameter point, got arrays ("
            + ", ".join(f"{name} of shape {shape}" for name, shape in batched.items())
            + "): map over a batch with jax.vmap, or over a grid with elastoswim.sweep / sweep_mean_velocity"
        )


def _warn(where: str, params, method, config, ubar=None, drift=None) -> None:
    """Eager calls only, after the result is computed (so an error is never preceded by a warning). The
    separation-dependent warnings are judged at the stroke's closest approach, where the model is worst."""
    if not is_concrete(params, ubar, drift):
        return
    warn_expansion(params.forcing.peak(), params.eps, config.order, where)
    if config.order >= 1:
        _warn_frequency(where, params, config)
    closest = float(stroke_closest_approach(params, config))
    if config.variant == "calibrated":  # fitted to the full solution: its range, not the first reflection's
        warn_outside(closest, float(np.max(params.eps * params.forcing.peak())), where)
    else:
        warn_first_reflection(closest, where)
    if ubar is not None and method == "ode" and config.step == "adaptive":
        _warn_resolution(where, float(ubar), config)
    if drift is None or config.actuation != "force":
        return
    ubar, drift = np.asarray(ubar), np.asarray(drift)
    if np.any(np.abs(drift) > DRIFT_WARN * np.abs(ubar) + 1e-14 * params.forcing.peak()):
        ratio = f"{float(drift / ubar):.3g} x Ubar" if ubar else "Ubar = 0"
        warn_user(
            f"{where}: under force actuation the separation drifts, d<L>/dt = {float(drift):.3e} ({ratio}): the "
            "stroke does not repeat, and Ubar is the midpoint's mean velocity while the pair spreads or closes. "
            "actuation='length' prescribes a periodic stroke; mean_rates returns both rates.",
            DriftWarning,
        )


def _warn_resolution(where: str, ubar: float, config: SwimmerConfig) -> None:
    """``ResolutionWarning`` when the adaptive ODE's absolute tolerance rivals |Ubar|: the midpoint's
    displacement over a cycle is Ubar times the period, and the state is scaled by the period, so atol
    is an absolute error per cycle on Ubar itself (at large L, where Ubar ~ 1/L^2, it dominates rtol)."""
    if config.atol <= RESOLUTION_WARN * abs(ubar):
        return
    ratio = f"{config.atol / abs(ubar):.2g} x |Ubar|" if ubar else "|Ubar| = 0"
    warn_user(
        f"{where}: the ODE's absolute tolerance atol = {config.atol:.1e} is {ratio}, so Ubar = {ubar:.3e} "
        f"is not resolved (its error may be of that size); pass atol <= {RESOLUTION_WARN * abs(ubar):.1e} "
        "with a high-order solver (SwimmerConfig(solver='dopri8', rtol=1e-13, atol=...)), or use method "
        "'closed' or 'stroke' (no time steps; 'closed' is exact in the far field, where this happens)",
        ResolutionWarning,
    )


@readable
def mean_rates(
    params: SwimmerParams, method: str = "ode", config: SwimmerConfig = SwimmerConfig()
) -> MeanRates:
    """Cycle-mean midpoint velocity Ubar and separation rate ``d<L>/dt`` (units of U_ch) by ``method``."""
    _check_inputs(params, method, config, "mean_rates")
    ubar, drift = _rates_jit(params, method, config)
    _warn("mean_rates", params, method, config, ubar, drift)
    return MeanRates(ubar, drift)


@readable
def mean_velocity(
    params: SwimmerParams, method: str = "ode", config: SwimmerConfig = SwimmerConfig()
) -> jax.Array:
    """Cycle-mean swimming velocity Ubar (units of U_ch, along e_z); ``method`` in ``methods.METHODS``.

    jit-compiled once per (method, config, shapes); new parameter values reuse the compiled program.
    Works under ``jax.jit``, ``jax.vmap``, ``jax.grad``, ``jax.jvp``, ``jax.jacfwd`` and ``jax.jacrev``; through
    the ODE a first derivative costs about one to four solves for a few differentiated entries (the
    sensitivity equations of those entries only) and a few solves for many (reverse mode), whatever
    ``config.adjoint`` (``dynamics.cycle_means``; second derivatives: docs/howto/gradient.md). Eager calls
    warn where the model is doubtful (``ExpansionWarning``, ``FirstReflectionWarning``) and, under force
    actuation, when the separation drifts (``DriftWarning``; ``mean_rates`` returns the drift).
    """
    _check_inputs(params, method, config)
    ubar, drift = _rates_jit(params, method, config)
    _warn("mean_velocity", params, method, config, ubar, drift)
    return ubar


def _mean_velocity(params, method, config):
    return _rates(params, method, config)[0]


@eqx.filter_jit
def _value_and_gradient(params, method, config, mode, wrt):
    if mode == "forward" and method == "ode":  # one solve of the sensitivity equations
        paths = array_paths(params) if wrt is None else wrt
        value, gradient = cycle_mean_sensitivities(params.validate(), config, paths)
        value, gradient = params.guard(value[0]), {path: g[0] for path, g in gradient.items()}
        if wrt is None:
            gradient = with_leaves(params, paths, [gradient[w] for w in paths])
        return value, gradient
    if wrt is None:
        fn, primal = (lambda p: _mean_velocity(p, method, config)), params
    else:  # only the named leaves are differentiated: one tangent each in forward mode

        def fn(leaves):
            return _mean_velocity(with_leaves(params, wrt, leaves), method, config)

        primal = tuple(params_leaf(params, w) for w in wrt)
    if mode == "forward":
        value, gradient = fn(primal), jax.jacfwd(fn)(primal)
    else:
        value, gradient = jax.value_and_grad(fn)(primal)
    return value, gradient if wrt is None else dict(zip(wrt, gradient, strict=True))


@readable
def mean_velocity_grad(
    params: SwimmerParams,
    method: str = "ode",
    config: SwimmerConfig = SwimmerConfig(),
    *,
    mode: str = "forward",
    wrt: tuple[str, ...] | None = None,
):
    """``(Ubar, dUbar/dparams)``: the gradient a ``SwimmerParams`` of the same shape, or with ``wrt`` (leaf
    paths such as ``("eps", "L")`` or ``("forcing.sin",)``) a dict ``{path: dUbar/dleaf}``; compiled once.

    ``mode="forward"``: for the ODE it solves the forward sensitivity equations beside the state
    (``dynamics.cycle_mean_sensitivities``), one column per differentiated entry (restrict them with
    ``wrt``); for the other methods, jacfwd. ``mode="reverse"`` is ``jax.value_and_grad``, which for the ODE
    picks by the number of differentiated entries (``dynamics.cycle_means``): the better for many
    forcing coefficients.
    """
    if mode not in ("forward", "reverse"):
        raise ValueError(f"mode must be 'forward' or 'reverse', got {mode!r}")
    _check_inputs(params, method, config, "mean_velocity_grad")
    if wrt is not None:
        wrt = (wrt,) if isinstance(wrt, str) else tuple(wrt)
        if not wrt:
            raise ValueError(
                "mean_velocity_grad: wrt is empty; name the leaves to differentiate (e.g. wrt=('eps', 'L')), "
                "or pass wrt=None for every leaf"
            )
        for path in wrt:
            params_leaf(params, path)  # a clear error for a path that is not a leaf
    out = _value_and_gradient(params, method, config, mode, wrt)
    _warn("mean_velocity_grad", params, method, config, out[0])
    return out
