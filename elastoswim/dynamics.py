"""The swimmer's dynamics: the ODE of the sphere positions (diffrax), its forward sensitivities, and
``simulate`` (the actuation that drives it: ``elastoswim.actuation``).

The ODE runs in units of the period, ``tau = t/T``, for the state ``Y = (midpoint, L - L0)/T``: the stroke
(~1/nu) and the drift per cycle are then O(1) whatever nu, so rtol and atol mean the same at every
frequency. Contact (``L <= 2``) is a diffrax event checked at the end of every step.
"""

from __future__ import annotations

import diffrax
import equinox as eqx
import jax
import jax.flatten_util
import jax.numpy as jnp
import numpy as np

from ._validate import readable, require_float64
from .actuation import driving_force, prescribed_separation, relaxed_drive, relaxed_velocity_parts
from .params import CONTACT, SwimmerConfig, SwimmerParams, array_paths, leaf_at, params_leaf, with_leaves
from .relaxation import Relaxed

SOLVERS = {
    "tsit5": diffrax.Tsit5,
    "dopri5": diffrax.Dopri5,
    "dopri8": diffrax.Dopri8,
    "heun": diffrax.Heun,
    "kvaerno5": diffrax.Kvaerno5,
}
ADJOINTS = {
    "recursive": diffrax.RecursiveCheckpointAdjoint,  # reverse mode, the recommended default
    "forward": diffrax.ForwardMode,  # forward mode: jvp / jacfwd, cheaper for a few parameters
    "direct": diffrax.DirectAdjoint,  # both modes and higher derivatives, at a memory cost
}


class Trajectory(eqx.Module):
    """An ODE run. ``ts`` (N,); ``z_a``, ``z_b`` (N,) absolute positions (A starts at 0);
    ``separation`` (N,) = L(t); ``cycle_displacement`` (cycles,) net midpoint displacement of each period;
    ``cycle_separation_change`` (cycles,) change of L over each period (force actuation drifts)."""

    ts: jax.Array
    z_a: jax.Array
    z_b: jax.Array
    separation: jax.Array
    cycle_displacement: jax.Array
    cycle_separation_change: jax.Array


CONTACT_MESSAGE = (
    "the stroke brings the spheres into contact (L(t) <= 2): increase L or nu, or lower the amplitude"
)


def _scaled_rhs(params: SwimmerParams, config: SwimmerConfig):
    """The ODE in units of the period, ``tau = t/T``, for the state ``Y = (midpoint, L - L0)/T``:
    the stroke (~1/nu) and the drift per cycle are then O(1) whatever nu, so rtol and atol mean the
    same at every frequency, and ``Ubar = Y_0(cycles)/cycles``. A relaxing B's drive (a few dozen samples
    and an FFT) is built here, once per solve, not in every evaluation; the sensitivity equations build
    the right-hand side per evaluation from the differentiated leaves, and so differentiate it too."""
    relaxed = relaxed_drive(params, config)
    return lambda tau, state: _rhs(tau, state, params, config, relaxed)


@eqx.filter_jit
def _rhs(tau, state, params: SwimmerParams, config: SwimmerConfig, relaxed: Relaxed | None):
    """``_scaled_rhs`` as one jitted function: diffrax traces a right-hand side five times (shape checks,
    the first step, the loop), and a jitted function is traced once per program and signature, its
    jaxpr reused after; XLA inlines it."""
    rest, forcing = params.L, params.forcing
    s, period = config.orientation, forcing.period
    t, y = tau * period, state * period
    f, rate = driving_force(t, params, config, relaxed=relaxed)
    # The midpoint's rate (U_A + U_B)/2 holds no O(1) part (f_A + f_B = 0), so the solver's
    # error control acts on the drift itself, not on the stroke.
    if config.actuation == "force":
        return relaxed_velocity_parts(
            t, f, rate, rest + y[1], params, config, ("midpoint", "stroke"), relaxed
        )
    separation = prescribed_separation(t, rest, forcing, config)
    midpoint = relaxed_velocity_parts(t, f, rate, separation, params, config, ("midpoint",), relaxed)
    return jnp.concatenate([midpoint, -2 * s * forcing(t)[None]])


def _integrate(rhs, state0, separation, config: SwimmerConfig, saveat, norm=None):
    """diffrax over ``[0, cycles]`` (units of the period), stopped by an event at contact
    (``separation(state) <= 2``, checked at the end of every step: a dip inside one step that recovers
    before its end is not seen); errors for contact and for a failed solve. Returns the solution's ys."""
    if config.step == "adaptive":
        controller = diffrax.PIDController(
            rtol=config.rtol, atol=config.atol, **({} if norm is None else {"norm": norm})
        )
        dt0 = 1 / 64
    else:
        controller, dt0 = diffrax.ConstantStepSize(), 1 / config.steps_per_cycle
    solution = diffrax.diffeqsolve(
        diffrax.ODETerm(lambda tau, state, args: rhs(tau, state)),
        SOLVERS[config.solver](),
        0.0,
        float(config.cycles),
        dt0,
        state0,
        saveat=saveat,
        stepsize_controller=controller,
        max_steps=config.max_steps,
        adjoint=ADJOINTS[config.adjoint](),
        event=diffrax.Event(lambda tau, state, args, **kw: separation(state) - CONTACT),
        throw=False,
    )
    ys = eqx.error_if(
        solution.ys,
        solution.result == diffrax.RESULTS.event_occurred,
        CONTACT_MESSAGE,
    )
    return eqx.error_if(
        ys,
        (solution.result != diffrax.RESULTS.successful) & (solution.result != diffrax.RESULTS.event_occurred),
        f"the ODE solver failed (most often: it exhausted its step budget, max_steps={config.max_steps}); "
        "raise SwimmerConfig.max_steps, loosen rtol/atol, or use fewer cycles",
    )


def _march(rhs, state0, separation, config: SwimmerConfig, unroll: bool):
    """The end state of ``config.cycles`` periods of constant steps of the solver's Butcher tableau
    (diffrax's), stepped in a loop of static length with nothing else: no error estimate, dense output,
    controller, event or saves. A vmapped lane then costs the right-hand side's work, several times less
    than ``diffeqsolve``'s loop (docs/numerics.md). The stages are a scan, so the right-hand side is traced
    once; ``unroll`` unrolls it for XLA (a sweep's lane runs ~2x faster; the sensitivity equations' larger
    right-hand side then compiles 3-5x longer, so they keep the loop). Contact is checked at the end of
    every step, as the event does."""
    tableau = SOLVERS[config.solver].tableau
    stages = len(tableau.c) + 1
    dt = 1 / config.steps_per_cycle
    # a[i] combines the stages before stage i + 1 (zero-padded); the last row is b for a tableau whose
    # last stage is not the solution (first same as last: it is, and f there is the next step's first)
    fsal = tableau.fsal and tableau.ssal
    rows = [*tableau.a_lower] + ([] if fsal else [tableau.b_sol])
    a = np.zeros((len(rows), stages))
    for i, row in enumerate(rows):
        a[i, : len(row)] = row
    c = np.concatenate([tableau.c, [1.0]]) if not fsal else np.asarray(tableau.c)

    def combine(state, ks, weights):  # state + dt sum_j weights_j k_j, ks stacked on a leading axis
        return jax.tree.map(lambda y, k: y + dt * jnp.tensordot(weights, k, axes=1), state, ks)

    def step(i, carry):
        state, k0, closest = carry
        t0 = i * dt
        ks = jax.tree.map(lambda k: jnp.zeros((stages, *k.shape), k.dtype).at[0].set(k), k0)

        def stage(ks, inputs):
            weights, node, index = inputs
            value = combine(state, ks, weights)
            k = rhs(t0 + node * dt, value)
            return jax.tree.map(lambda ks, k: ks.at[index].set(k), ks, k), value

        ks, values = jax.lax.scan(
            stage, ks, (a[: stages - 1], c[: stages - 1], np.arange(1, stages)), unroll=unroll
        )
        if fsal:  # the last stage's input is the solution, and its f the next step's first
            end, k_next = jax.tree.map(lambda v: v[-1], values), jax.tree.map(lambda k: k[-1], ks)
        else:
            end = combine(state, ks, a[-1])
            k_next = rhs(t0 + dt, end)
        return end, k_next, jnp.fmin(closest, separation(end))  # fmin: NaN is no contact

    start = (state0, rhs(0.0, state0), separation(state0))
    state, _, closest = jax.lax.fori_loop(0, config.cycles * config.steps_per_cycle, step, start)
    return eqx.error_if(state, closest <= CONTACT, CONTACT_MESSAGE)


def final_state(rhs, state0, separation, config: SwimmerConfig, norm=None, unroll=True):
    """The state after ``config.cycles`` periods (units of the period): constant steps by ``_march``
    (its stages unrolled or not), adaptive ones by ``_integrate``."""
    if config.step == "constant":
        return _march(rhs, state0, separation, config, unroll)
    return jax.tree.map(
        lambda y: y[-1], _integrate(rhs, state0, separation, config, diffrax.SaveAt(t1=True), norm)
    )


def _problem(params: SwimmerParams, config: SwimmerConfig):
    """``(rhs, state0, separation, config)`` of the swimmer's scaled ODE, as ``_integrate`` takes them."""
    period = params.forcing.period
    state0 = jnp.zeros(2, dtype=params.eps.dtype)
    return _scaled_rhs(params, config), state0, lambda state: params.L + state[1] * period, config


def solve_cycles(params: SwimmerParams, config: SwimmerConfig):
    """``(ts, ys)`` saved at ``saves_per_cycle`` points per period."""
    rest, forcing, period = params.L, params.forcing, params.forcing.period
    taus = jnp.linspace(0.0, config.cycles, config.cycles * config.saves_per_cycle + 1)
    ys = period * _integrate(*_problem(params, config), diffrax.SaveAt(ts=taus))
    ts = taus * period
    if config.actuation == "length":  # the prescribed stroke, exactly periodic
        ys = ys.at[:, 1].set(jax.vmap(lambda t: prescribed_separation(t, rest, forcing, config))(ts) - rest)
    return ts, ys


# Up to this many columns the sensitivity equations' state is cut into arrays of SENSITIVITY_PIECE numbers;
# beyond, it is one array (cycle_mean_sensitivities).
PIECEWISE_COLUMNS = 8
SENSITIVITY_PIECE = 8
# Columns of the sensitivity equations applied one by one; more go through one vmap.
SCALAR_COLUMNS = 2


def cycle_mean_sensitivities(params: SwimmerParams, config: SwimmerConfig, paths: tuple[str, ...]):
    """``(means, {path: dmeans/dleaf})`` of the ODE in one solve of the forward sensitivity equations
    ``dS/dtau = (d rhs/dY) S + d rhs/dtheta`` beside the state, one column per entry of the leaves;
    ``means`` (2,) = (Ubar, d<L>/dt) as ``cycle_means``, each derivative of shape (2, *leaf shape).

    The steps are chosen by the state alone (the controller's norm ignores S), as diffrax's
    ``ForwardMode`` does by stop-gradient, so the result is the same derivative of the same discrete
    solution; it costs one solve of a wider state instead of a jvp through the solver's machinery.
    """
    leaves = [params_leaf(params, path) for path in paths]
    flat, unravel = jax.flatten_util.ravel_pytree(leaves)

    def rhs_of(tau, state, theta):
        return _scaled_rhs(with_leaves(params, paths, unravel(theta)), config)(tau, state)

    k = flat.size
    basis = jnp.eye(k, dtype=flat.dtype)

    # z = (Y, dY/dtheta_1, ...), one flat vector. On XLA's CPU a loop's step costs ~5x more once one array
    # of its state holds more than 8 numbers, but a state of many small arrays costs more again (measured
    # on 2 cores against the forward solve of the same parameters, adaptive steps: 4 columns 2.3x in
    # pieces of 8 against 6.2x in one array; 12 columns 7.3x against 4.7x; 32 columns 9.7x against 4.7x).
    def pieces(z):
        if k > PIECEWISE_COLUMNS:
            return (z,)
        return tuple(z[i : i + SENSITIVITY_PIECE] for i in range(0, z.size, SENSITIVITY_PIECE))

    # Linearised once per right-hand side, the linear map then applied to the columns: tracing a jvp per
    # column made the programs' tracing, not XLA, most of a compile (15 s of 23 s at 4 columns). Up to
    # SCALAR_COLUMNS they are applied one by one (scalar code: faster on the CPU, 1.1 against 1.5 ms at
    # 2), beyond it by one vmap, traced once (4 columns under consistent length actuation: compile 6.1 ->
    # 3.9 s, solve 1.8 -> 1.1 ms; 11 columns: 19 -> 4.8 s, 24 -> 11 ms; under force actuation's light
    # right-hand side the vmap's solve is ~1.5x slower at 4).
    def rhs(tau, z):
        z = jnp.concatenate(z)
        primal, linear = jax.linearize(lambda y, th: rhs_of(tau, y, th), z[:2], flat)
        if k <= SCALAR_COLUMNS:
            columns = [linear(z[2 + 2 * i : 4 + 2 * i], basis[i]) for i in range(k)]
        else:  # one trace of the linear map for many columns: the compile stays that of a few
            columns = [jax.vmap(linear)(z[2:].reshape(k, 2), basis).reshape(-1)]
        return pieces(jnp.concatenate([primal, *columns]))

    period = params.forcing.period
    z = final_state(
        rhs,
        pieces(jnp.zeros(2 * (1 + k), dtype=flat.dtype)),
        lambda z: params.L + z[0][1] * period,
        config,
        norm=lambda error: jnp.sqrt(jnp.mean(error[0][:2] ** 2)),  # rms over the state only
        unroll=False,
    )
    # the means are Y(cycles)/cycles, and so their derivatives
    end = jnp.concatenate(z).reshape(1 + k, 2) / config.cycles
    means, columns = end[0], end[1:]
    derivatives = jax.vmap(unravel, in_axes=1)(columns.reshape(k, 2))  # each leaf (2, *shape)
    return means, dict(zip(paths, derivatives, strict=True))


def _solved_means(params: SwimmerParams, config: SwimmerConfig):
    """The cycle means without their derivative rule: ``Y(cycles)/cycles`` (the state is scaled by T)."""
    return final_state(*_problem(params, config)) / config.cycles


# A jvp of the cycle means solves the sensitivity equations when at most this many entries are
# differentiated, and beyond it differentiates the solve in reverse mode (RecursiveCheckpointAdjoint).
# Measured on 2 cores against the forward solve, adaptive steps, Fourier coefficients under force (and
# length) actuation: 8 entries 5.0x (2.7x) against 19x (7.4x) in reverse; 32 entries 5.0x (4.2x) against
# 9.9x (5.9x); 64 entries 6.3x (5.0x) against 8.5x (6.1x); 128 entries 7.5x against 7.7x
# (benchmarks/ode_vs_scipy.py, "gradients").
SENSITIVITY_ENTRIES = 128


@eqx.filter_custom_jvp
def cycle_means(params: SwimmerParams, config: SwimmerConfig):
    """``(Ubar, d<L>/dt)`` (2,) of the ODE over ``config.cycles`` periods: the net midpoint displacement and
    change of L, over the time. Its derivatives, forward or reverse (``jax.jvp``, ``jax.grad``,
    ``jax.jacrev``), come from the sensitivity equations of the differentiated entries only, or from
    reverse mode through the solve when they are many (``SENSITIVITY_ENTRIES``)."""
    return _solved_means(params, config)


@cycle_means.def_jvp
def _cycle_means_jvp(primals, tangents):
    params, config = primals
    dparams = tangents[0]
    paths = tuple(
        path for path in array_paths(params) if dparams is not None and leaf_at(dparams, path) is not None
    )
    entries = sum(params_leaf(params, path).size for path in paths)
    if entries <= SENSITIVITY_ENTRIES or config.adjoint == "forward":  # forward mode asked: stay in it
        means, derivatives = cycle_mean_sensitivities(params, config, paths)
    else:  # both rows of the Jacobian by two (batched) cotangents through the reverse-mode solve

        def means_of(leaves):
            return _solved_means(with_leaves(params, paths, leaves), config)

        means, pullback = jax.vjp(means_of, [params_leaf(params, path) for path in paths])
        (rows,) = jax.vmap(pullback)(jnp.eye(2, dtype=means.dtype))
        derivatives = dict(zip(paths, rows, strict=True))
    # linear in the tangents (so reverse mode transposes it); the derivatives are constants of it
    dmeans = sum(
        (
            jnp.tensordot(derivatives[path], leaf_at(dparams, path), axes=leaf_at(dparams, path).ndim)
            for path in paths
        ),
        jnp.zeros_like(means),
    )
    return means, dmeans


@readable
def simulate(params: SwimmerParams, config: SwimmerConfig = SwimmerConfig()) -> Trajectory:
    """Integrate the sphere positions over ``config.cycles`` forcing periods from rest separation L."""
    require_float64(params.eps, params.L, *jax.tree.leaves(params.forcing), where="simulate")
    return _simulate(params, config)


@eqx.filter_jit
def _simulate(params: SwimmerParams, config: SwimmerConfig) -> Trajectory:
    ts, ys = solve_cycles(params.validate(), config)
    ys = params.guard(ys)
    midpoint, separation = ys[:, 0], params.L + ys[:, 1]
    s = config.orientation
    ends = slice(None, None, config.saves_per_cycle)
    return Trajectory(
        ts=ts,
        z_a=midpoint - s * separation / 2 + s * params.L / 2,
        z_b=midpoint + s * separation / 2 + s * params.L / 2,
        separation=separation,
        cycle_displacement=jnp.diff(midpoint[ends]),
        cycle_separation_change=jnp.diff(separation[ends]),
    )
