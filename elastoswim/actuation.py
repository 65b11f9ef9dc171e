"""Actuation: what drives the swimmer's two spheres at time t.

Force actuation prescribes the force density ``f_A = -f_B = f(t)``; length actuation prescribes the
separation ``L(t) = L - 2 s int f`` (the stroke force actuation has at leading order) and solves, at each
instant, for the internal force that holds it. Under ``dynamics="relaxing"`` B's P2 shape follows the
relaxed force (``elastoswim.relaxation``), which these functions sample and hold. Used by the cycle means
(``elastoswim.cycle``) and the ODE (``elastoswim.dynamics``).
"""

from __future__ import annotations

from functools import partial

import jax
import jax.numpy as jnp

from .couplings import velocity_parts
from .params import SwimmerConfig, SwimmerParams
from .relaxation import Relaxed, relax

# Newton steps for the internal force of length actuation; the residual is a polynomial of degree
# <= 4 in f and the start f = profile is O(1/L) from the root: six steps reach round-off.
NEWTON_STEPS = 6


def prescribed_separation(t, rest, forcing, config: SwimmerConfig):
    """Length actuation: ``L(t) = L - 2 s int_0^t f``, the stroke force actuation has at leading order."""
    return rest - 2 * config.orientation * forcing.integral(t)


def _stroke_residual(f, profile, separation, eps, shape, config: SwimmerConfig):
    """``s (U_B - U_A)(f) + 2 s profile``: zero at the internal force of length actuation (``shape``: the
    relaxed force of a relaxing B, ignored when quasi-static)."""
    stroke_rate = velocity_parts(f, separation, eps, config, ("stroke",), shape=shape)[..., 0]
    return stroke_rate + 2 * config.orientation * profile


@partial(jax.custom_jvp, nondiff_argnums=(4,))
def internal_force(profile, separation, eps, shape, config: SwimmerConfig):
    """The force density ``f_A = -f_B`` that makes ``s (U_B - U_A) = -2 s profile`` at separation L
    (the stroke rate of length actuation; the sliding term is left out), by Newton from ``f = profile``;
    ``shape`` is the relaxed force B's P2 shape follows under ``dynamics="relaxing"`` (ignored otherwise).
    Differentiated implicitly (``_internal_force_jvp``), not through the iterations."""

    def newton(_, f):
        # the residual and its slope from one forward-mode pass (a grad would trace it twice more)
        residual, slope = jax.jvp(
            lambda f: _stroke_residual(f, profile, separation, eps, shape, config), (f,), (jnp.ones_like(f),)
        )
        return f - residual / slope

    return jax.lax.fori_loop(0, NEWTON_STEPS, newton, profile)


@internal_force.defjvp
def _internal_force_jvp(config, primals, tangents):
    """``df = -(dr/dtheta . dtheta) / (dr/df)`` at the root: one linear solve (a division) per tangent
    instead of a jvp of every Newton step, which made programs that differentiate length actuation, and
    their compile times, several times larger."""
    f = internal_force(*primals, config)
    _, slope = jax.jvp(lambda f: _stroke_residual(f, *primals, config), (f,), (jnp.ones_like(f),))
    _, change = jax.jvp(lambda *args: _stroke_residual(f, *args, config), primals, tangents)
    return f, -change / slope


def length_actuation_force(t, rest, eps, forcing, config: SwimmerConfig, stroke: bool = True, relaxed=None):
    """``(f, df/dt)`` of length actuation at time t; ``stroke=False`` holds the separation at L (the
    small-stroke limit). ``df/dt`` (used only by the O(eps) sliding term) is the time derivative of the
    force solved without sliding, so the length constraint holds to O(eps^2 nu). ``relaxed``: a relaxing
    B's drive (``relaxed_drive``), whose shape the solve holds."""

    def force(t):
        separation = prescribed_separation(t, rest, forcing, config) if stroke else rest
        shape = forcing(t) if relaxed is None else relaxed(t)[0]
        return internal_force(forcing(t), separation, eps, shape, config)

    return jax.jvp(force, (t,), (jnp.ones_like(t),))


def driving_force(t, params: SwimmerParams, config: SwimmerConfig, stroke: bool = True, relaxed=None):
    """``(f, df/dt)`` at time t: the prescribed profile under force actuation, the solved internal force
    under length actuation (``stroke=False``: solved at the fixed L, the small-stroke limit; ``relaxed``:
    with a relaxing B's shape held)."""
    if config.actuation == "force":
        return params.forcing(t), params.forcing.derivative(t)
    return length_actuation_force(t, params.L, params.eps, params.forcing, config, stroke, relaxed)


def relaxed_drive(params: SwimmerParams, config: SwimmerConfig, stroke: bool = True) -> Relaxed | None:
    """A relaxing B's drive over one period (``relaxation.relax``) from the quasi-static driving force at
    2K + 1 points for a profile of K harmonics under force actuation (exact), ``quadrature_points`` otherwise;
    ``None`` when B is quasi-static. Under length actuation the sampled force is the quasi-static internal
    force, so the relaxed shape is exact to O(eps) and the velocities to O(eps^2)."""
    if config.dynamics != "relaxing":
        return None
    forcing = params.forcing
    # A band-limited force needs no more samples than it has harmonics (2K + 1), and every harmonic kept
    # costs each right-hand side evaluation; the internal force of length actuation is not band-limited.
    exact = forcing.quadrature_minimum(2)
    points = exact if config.actuation == "force" and exact > 1 else max(config.quadrature_points, exact)
    times = jnp.arange(points) * (forcing.period / points)
    quasi_static = config.replace(dynamics="quasi-static")
    samples = jax.vmap(lambda t: driving_force(t, params, quasi_static, stroke)[0])(times)
    return relax(samples, forcing.nu, params.eps)


def relaxed_velocity_parts(t, f, rate, separation, params, config, parts, relaxed):
    """``velocity_parts`` at time t with a relaxing B's shape and sliding rate from ``relaxed`` (or the
    quasi-static ``f`` and ``rate`` when it is None)."""
    if relaxed is None:
        return velocity_parts(f, separation, params.eps, config, parts, rate)
    shape, relaxed_rate = relaxed(t)
    return velocity_parts(f, separation, params.eps, config, parts, relaxed_rate, shape)
