"""Gradient-based design of the forcing profile with optax.

The design variables are the raw coefficients of a zero-mean Fourier forcing. A *feasibility map*
scales them onto the constraint set before every evaluation, so every iterate (and the result)
satisfies the constraints by construction:

- amplitude ``max_t |f| <= f_max`` (the eps-expansion needs eps |f| small). The maximum of a
  trigonometric polynomial of degree K is bounded by its maximum on N equispaced points divided by
  ``cos(pi K / N)`` (Ehlich & Zeller 1964), so scaling by that bound is exact, not a sampled hope;
- mean power ``P = 2 g(L) <f^2> <= max_power`` (the leading-order power of the pair, in units of the
  drag power of one sphere at unit speed, ``g = 1 - 3/(2L) + 1/L^3``);
- minimum separation: the leading-order stroke ``L(t) = L - 2 s int_0^t f`` stays >= ``min_separation``
  (conservative for force actuation, whose interaction shrinks the stroke).

Objectives: ``"velocity"`` maximises Ubar; ``"efficiency"`` maximises the Lighthill efficiency
``eta = 2 Ubar^2 / P``, the power to tow the two spheres at Ubar over the power spent.

Drift is not swimming. Under force actuation a forcing with even harmonics (``<f^3> != 0``) moves B on its
own, its mobility falling as ``U_2 (eps f_B)^2``: L drifts and A stays put on average, so an optimiser of
the midpoint velocity would reward B running away. Such designs are therefore optimised under length
actuation (the stroke prescribed, so periodic: the same ``<f^3>`` effect is then genuine swimming, a
closed loop in separation and shape), with a ``DriftWarning``; the result records the configuration used.
Half-wave antisymmetric designs (``odd_harmonics_only``) keep the actuation asked for.

Scenes: ``stroke_at_power`` is the same kind of feasibility map for a scene's stroke under a bound on the
mean power of its links (``scene.scene_means``): it scales the stroke's amplitudes until the power is the
bound, so an optax loop over the stroke's shape (phases, amplitude ratios) stays on the constraint.
"""

from __future__ import annotations

from functools import cache

import equinox as eqx
import jax
import jax.numpy as jnp
import optax

from ._progress import Progress
from ._validate import DriftWarning, is_concrete, readable, warn_user
from .cycle import _rates_jit
from .forcing import Fourier
from .methods import check_method
from .params import CONTACT, SwimmerConfig, SwimmerParams
from .rigid_pair import first_reflection_approach
from .scene import Scene, scene_means

OBJECTIVES = ("velocity", "efficiency")
# Redraws of the progress bar over a run.
PROGRESS_UPDATES = 50
# Equispaced points per harmonic for the amplitude bound: 1/cos(pi/64) = 1.0012 over the grid maximum.
PEAK_POINTS_PER_HARMONIC = 64
# Fixed-point iterations of stroke_at_power: the power is quadratic in the amplitude scale up to a
# relative O(d/l), so each iteration shrinks the power's relative error by about that factor.
POWER_ITERATIONS = 4


class Constraints(eqx.Module):
    """Bounds that keep the model valid. ``max_power`` or ``min_separation`` may be None (unused)."""

    f_max: float = 1.0
    max_power: float | None = None
    min_separation: float = CONTACT + 0.5

    def __check_init__(self):
        checks = {
            "f_max must be finite and > 0": 0 < self.f_max < float("inf"),
            "max_power must be None or > 0": self.max_power is None or self.max_power > 0,
            "min_separation must be None or > 2 (the spheres touch at L = 2)": self.min_separation is None
            or self.min_separation > CONTACT,
        }
        for message, ok in checks.items():
            if not ok:
                raise ValueError(f"Constraints: {message}")


class DesignResult(eqx.Module):
    """``params``: the optimised (feasible) parameters; ``config``: the configuration they were optimised
    under (length actuation where force actuation would have rewarded drift: module docstring);
    ``history``: objective, peak |f|, power and minimum separation per step (arrays of shape (steps,));
    ``converged``: the objective's relative change over the last tenth of the steps is below ``tol``."""

    params: SwimmerParams
    config: SwimmerConfig = eqx.field(static=True)
    history: dict
    converged: jax.Array


def _peak_bound(forcing: Fourier, sharpness=None):
    """An upper bound of ``max_t |f(t)|``, rigorous for a trigonometric polynomial (Ehlich-Zeller).

    ``sharpness`` p replaces the grid maximum by the larger, smooth ``(sum_i |f_i|^p)^(1/p)``: still an
    upper bound, with a gradient that sees every point (the optimiser anneals p upwards).
    """
    K = forcing.harmonics
    N = PEAK_POINTS_PER_HARMONIC * K
    t = jnp.arange(N) * (forcing.period / N)
    values = jnp.abs(forcing(t))
    top = jnp.max(values)
    if sharpness is not None:
        safe = jax.lax.stop_gradient(top) + 1e-300  # scale out, so |f|^p neither under- nor overflows
        top = safe * jnp.sum((values / safe) ** sharpness) ** (1 / sharpness)
    return top / jnp.cos(jnp.pi * K / N)


def leading_power(forcing: Fourier, separation, actuation: str = "force"):
    """The pair's dissipated power at leading order, ``2 g(L) <f^2>`` with ``g`` the first-reflection pair
    mobility (Parseval for ``<f^2>``); under length actuation the profile is the stroke rate and the force
    ``f/g``, so ``2 <f^2>/g``."""
    g = first_reflection_approach(separation)
    mean_square = jnp.sum(forcing.cos**2 + forcing.sin**2) / 2
    return 2 * mean_square * (g if actuation == "force" else 1 / g)


def _max_stroke(forcing: Fourier, orientation: int):
    N = PEAK_POINTS_PER_HARMONIC * forcing.harmonics
    t = jnp.arange(N) * (forcing.period / N)
    # int_0^t f is a trigonometric polynomial too; its grid maximum, bounded the same way.
    stroke = orientation * forcing.integral(t)
    offset = jnp.sum(forcing.sin / (jnp.arange(1, forcing.harmonics + 1) * forcing.nu)) * orientation
    # stroke = offset + (zero-mean trigonometric polynomial): bound the oscillating part.
    return offset + jnp.max(jnp.abs(stroke - offset)) / jnp.cos(jnp.pi * forcing.harmonics / N)


def feasible(
    forcing: Fourier,
    separation,
    constraints: Constraints,
    orientation: int = 1,
    sharpness=None,
    actuation: str = "force",
) -> Fourier:
    """Scale the forcing onto the constraint set (unchanged if it already satisfies every bound)."""
    scale = jnp.minimum(1.0, constraints.f_max / _peak_bound(forcing, sharpness))
    if constraints.max_power is not None:
        power = leading_power(forcing, separation, actuation)
        scale = jnp.minimum(scale, jnp.sqrt(constraints.max_power / power))
    if constraints.min_separation is not None:
        room = (separation - constraints.min_separation) / 2
        scale = jnp.minimum(scale, room / jnp.maximum(_max_stroke(forcing, orientation), 1e-300))
    return Fourier(forcing.nu, scale * forcing.cos, scale * forcing.sin)


@cache
def default_optimizer(steps: int) -> optax.GradientTransformation:
    """Adam with a cosine-decayed rate (the decay settles the annealed, nearly non-smooth peak bound).

    Cached: the optimizer is static configuration, so the same object must be passed to avoid recompiling.
    """
    return optax.adam(optax.cosine_decay_schedule(0.05, steps))


def _objective(params: SwimmerParams, objective: str, method: str, config: SwimmerConfig):
    ubar = _rates_jit(params, method, config)[0]
    if objective == "velocity":
        return ubar
    return 2 * ubar**2 / leading_power(params.forcing, params.L, config.actuation)


@readable
def optimise_forcing(
    params: SwimmerParams,
    objective: str = "velocity",
    *,
    method: str = "closed",
    config: SwimmerConfig = SwimmerConfig(),
    constraints: Constraints = Constraints(),
    optimizer: optax.GradientTransformation | None = None,
    steps: int = 1000,
    odd_harmonics_only: bool = False,
    tol: float = 1e-4,
    progress: bool = False,
) -> DesignResult:
    """Maximise ``objective`` over the Fourier coefficients of ``params.forcing`` (a ``Fourier``).

    ``odd_harmonics_only`` keeps ``f(t + tau/2) = -f(t)`` (then ``<f^3> = 0``: no O(eps^2) self-drift);
    without it, force actuation is replaced by length actuation (module docstring). The optimisation runs
    as jit-compiled ``lax.scan``s of optax steps; ``optimizer`` is static (pass the same object again to
    reuse the compiled program; the default is cached per ``steps``). ``progress`` draws a bar on stderr
    (the scan then runs in ``PROGRESS_UPDATES`` pieces, drawn between them).
    """
    if not isinstance(params, SwimmerParams) or not isinstance(params.forcing, Fourier):
        raise TypeError(
            "optimise_forcing needs SwimmerParams with a Fourier forcing; use Fourier.from_sinusoid(nu, K)"
        )
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
    check_method(method, "optimise_forcing")
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
    if not tol > 0:
        raise ValueError(f"tol must be > 0, got {tol!r}")
    if (
        constraints.min_separation is not None
        and is_concrete(params.L)
        and not float(params.L) > constraints.min_separation
    ):
        raise ValueError(
            f"L = {float(params.L):g} leaves no stroke above min_separation = {constraints.min_separation:g}"
        )
    if config.actuation == "force" and not odd_harmonics_only:
        warn_user(
            "optimise_forcing: under force actuation a forcing with even harmonics drifts (<f^3> != 0 "
            "moves B on its own); optimising under actuation='length' instead, where the stroke is "
            "periodic (result.config)",
            DriftWarning,
        )
        config = config.replace(actuation="length")
    optimizer = default_optimizer(steps) if optimizer is None else optimizer
    K = params.forcing.harmonics
    mask = (jnp.arange(1, K + 1) % 2 == 1).astype(params.L.dtype) if odd_harmonics_only else jnp.ones(K)
    # Anneal the smooth peak bound from p = 8 to p = 4096 (within 0.2 % of the maximum on the grid).
    sharpness = 8.0 * 512.0 ** (jnp.arange(steps) / max(steps - 1, 1))
    forcing = params.forcing
    raw = jnp.stack([forcing.cos, forcing.sin])
    state = optimizer.init(raw)
    reference = (
        jax.lax.stop_gradient(
            jnp.abs(_objective(_design(raw, params, mask, constraints, config), objective, method, config))
        )
        + 1e-300
    )
    piece = -(-steps // PROGRESS_UPDATES) if progress else steps
    histories = []
    with Progress(steps, progress, label="optimise", unit="steps") as bar:
        for start in range(0, steps, piece):
            (raw, state), history = _run(
                raw,
                state,
                sharpness[start : start + piece],
                reference,
                params,
                mask,
                objective,
                method,
                config,
                constraints,
                optimizer,
            )
            histories.append(history)
            bar.update(min(start + piece, steps))
    history = jax.tree.map(lambda *h: jnp.concatenate(h), *histories)
    tail = history["objective"][-max(steps // 10, 1) :]
    converged = jnp.abs(tail[-1] - tail[0]) <= tol * jnp.abs(tail[-1])
    return DesignResult(_design(raw, params, mask, constraints, config), config, history, converged)


def _design(raw, params, mask, constraints, config, sharpness=None):
    """The feasible parameters of the raw coefficients ``raw`` (shape (2, K): cos, sin)."""
    shaped = Fourier(params.forcing.nu, raw[0] * mask, raw[1] * mask)
    return SwimmerParams(
        params.eps,
        params.L,
        feasible(shaped, params.L, constraints, config.orientation, sharpness, config.actuation),
    )


@eqx.filter_jit
def _run(raw, state, sharpness, reference, params, mask, objective, method, config, constraints, optimizer):
    """``len(sharpness)`` optax steps in one ``lax.scan``; the history of each step."""

    def loss(raw, sharpness):  # normalised, so a default learning rate suits every eps and L
        return (
            -_objective(_design(raw, params, mask, constraints, config, sharpness), objective, method, config)
            / reference
        )

    def step(carry, sharpness):
        raw, state = carry
        grad = jax.grad(loss)(raw, sharpness)
        updates, state = optimizer.update(grad, state, raw)
        raw = optax.apply_updates(raw, updates)
        p = _design(raw, params, mask, constraints, config)
        record = {
            "objective": _objective(p, objective, method, config),
            "peak": _peak_bound(p.forcing),
            "power": leading_power(p.forcing, p.L, config.actuation),
            "min_separation": p.L - 2 * _max_stroke(p.forcing, config.orientation),
        }
        return (raw, state), record

    return jax.lax.scan(step, (raw, state), sharpness)


def stroke_at_power(stroke, scene: Scene, power, method: str = "ode", iterations: int = POWER_ITERATIONS):
    """``(params, means)``: the scene's stroke ``stroke(r)`` (a ``SceneParams`` for each amplitude scale r)
    at the scale whose mean power (``scene_means``, units of 6 pi mu R0 U_ch^2) is ``power``, by
    ``r <- r sqrt(power / P(r))`` from r = 1, and its ``SceneMeans``. The power is quadratic in r at small
    amplitude, so the iterations converge by a factor O(d/l) each (d the arms' amplitude, l their length);
    differentiable (jax.grad, jax.jacfwd) through them, for a design of the stroke's shape under the bound.
    """
    scale = jnp.ones(())
    for _ in range(iterations):
        scale = scale * jnp.sqrt(power / scene_means(stroke(scale), scene, method).power)
    params = stroke(scale)
    return params, scene_means(params, scene, method)
