"""The two-sphere swimmer: parameters, configuration, first-reflection velocities, and the ODE.

Rigid sphere A and elastic sphere B (unit radii) on the z axis, ``z_B = z_A + s L`` with ``s = +1``
(A behind B, the paper's layout) or ``s = -1`` (mirrored). Forces ``F_A/V = -F_B/V = (9/2) eps f(t) e_z``,
so ``f_A = f``, ``f_B = -f`` are the spheres' isolated rigid velocities (units of U_ch; time in R0/U_ch).

Variant "paper" is the paper's first reflection (section 3), exactly:
``U_A = f_A + F_A[v_B](x_A)`` with B's field of orders 0, 2, 3 and ``F_A = 1 + (1/6) Lap``;
``U_B = f_B (1 + U_2 eps^2 f_B^2) + F_B[v_A](x_B)`` with A's rigid field and
``F_B = 1 + (1/6 + (31/228) eps^2 f_B^2) Lap`` (f_B^2 restored, NOTES section 3). B is not deformed by
A's flow (the paper neglects it; NOTES section 4 shows it is the leading effect).

Variant "consistent" completes the first reflection (issue 7; coefficients from ``derivation/``):
B's own fields from the corrected solid problem (``U_2 = -37/380``, ``s^(2) = -(37/76) f^2 P2``,
``s^(3) = -(1213/50160) f^3 P3`` with B's centroid as its position); B's Faxen law is that of its P2
shape, ``U = v + (1/6)(1 - delta) Lap v + (delta/2) d_zz v``; and three couplings the paper drops,
each switchable: ``deformation`` (B's P2 shape ``delta_2 = eps f_A (-(15/4)/L^2 + (105/19)/L^4)`` in A's
flow: its mobility ``f_B delta_2/5``, its Faxen law, and its flow at A), ``strain`` (the translation
``G_n a_n E_zz`` of B's odd shape modes in A's strain, the reciprocal partner of their stresslet at A)
and ``sliding`` (B's surface slips at ``eps (df_B/dt)/2 sin(theta) e_theta``: a squirmer moving at
``eps (df_B/dt)/3`` with a potential-dipole field at A).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction
from functools import lru_cache

import diffrax
import equinox as eqx
import jax
import jax.flatten_util
import jax.numpy as jnp

from ._validate import as_real, eps_failure, guard, readable, require_float64, variant_coefficients
from .axial import axial_field, axial_of
from .constants import (
    AMBIENT_SHAPE2,
    CONSISTENT,
    FAXEN_P2_AXIAL,
    FAXEN_P2_LAPLACIAN,
    FAXEN_SPHERE,
    PAPER,
    SHAPE_MODES,
    SQUIRMER_TRANSLATION,
    SQUIRMER_VR,
    SQUIRMER_VTH,
    STRAIN_TRANSLATION,
)
from .forcing import Fourier, Periodic, Sinusoid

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
# The swimmer's two spheres of radius 1 touch at L = 2.
CONTACT = 2.0
# Implicit solvers take their Newton tolerances from the adaptive step-size controller.
IMPLICIT = ("kvaerno5",)
# The velocities are polynomials of degree <= 4 in f: a sinusoid's cycle mean is exact with 5 points.
MIN_QUADRATURE_POINTS = 5


class SwimmerParams(eqx.Module):
    """Everything a sweep or gradient may change, as arrays: ``eps``, rest separation ``L`` (centre
    to centre, units of R0, at t = 0) and the ``forcing`` profile."""

    eps: jax.Array
    L: jax.Array
    forcing: Sinusoid | Fourier | Periodic

    def __init__(self, eps=0.1, L=10.0, forcing=None):
        self.eps = as_real(eps, "SwimmerParams.eps")
        self.L = as_real(L, "SwimmerParams.L")
        self.forcing = Sinusoid() if forcing is None else forcing
        if not isinstance(self.forcing, (Sinusoid, Fourier, Periodic)):
            raise TypeError("forcing must be a Sinusoid, Fourier or Periodic profile")

    def failures(self):
        """``(predicate, message)`` pairs, true where a parameter is outside the model's domain."""
        return [
            eps_failure(self.eps),
            (~jnp.all((self.L > CONTACT) & jnp.isfinite(self.L)), "L must be finite and > 2: spheres of radius 1 overlap at L <= 2"),
            *self.forcing.failures(),
        ]

    def validate(self) -> "SwimmerParams":
        """The same parameters with every check on ``L`` (used by every method): at the start of a
        computation, so a bad input stops it early; ``guard`` the result as well."""
        return eqx.tree_at(lambda p: p.L, self, guard(self.L, *self.failures()))

    def guard(self, value):
        """``value`` carrying every check: attach to a result, so no check is dropped as dead code when a
        parameter does not reach the result (eps at order 0)."""
        return guard(value, *self.failures())


def leaf_at(params, path: str):
    """The node of ``params`` at the dotted attribute path ``path`` (``"eps"``, ``"forcing.nu"``)."""
    node = params
    for part in path.split("."):
        node = getattr(node, part)
    return node


def params_leaf(params: SwimmerParams, path: str) -> jax.Array:
    """The array leaf at ``path``; ``ValueError`` naming the path if there is none."""
    try:
        node = leaf_at(params, path)
    except AttributeError:
        node = None
    if not isinstance(node, jax.Array):
        raise ValueError(f"{path!r} is not an array leaf of {type(params).__name__} "
                         f"(e.g. 'eps', 'L', 'forcing.nu', 'forcing.amplitude', 'forcing.sin')")
    return node


@dataclass(frozen=True)
class SwimmerConfig:
    """What changes the compiled program (static). Defaults reproduce the paper's recipe.

    variant: "paper" or "consistent". order: truncation in eps of B's fields and couplings (0-3).
    faxen: include the Faxen Laplacian corrections. far_field: keep only the slowest-decaying power
    of 1/L of each coupling term (the limit in which the closed forms are exact). deformation, strain,
    sliding: the couplings of variant "consistent" (see the module docstring; ignored by "paper").
    orientation: +1 (A behind B)
    or -1 (mirrored). solver/rtol/atol/step/steps_per_cycle/max_steps/adjoint: diffrax settings
    ("adaptive" PID steps or "constant" steps). cycles: forcing periods per ODE run. actuation:
    "force" (the paper's: f(t) prescribed, L(t) follows and drifts) or "length" (the rod length
    ``L(t) = L - 2 s int_0^t f`` prescribed, the internal force solved at each instant; the stroke is
    periodic).
    saves_per_cycle: trajectory samples per period. quadrature_points: trapezoidal points per period.
    """

    variant: str = "paper"
    order: int = 3
    faxen: bool = True
    far_field: bool = False
    deformation: bool = True
    strain: bool = True
    sliding: bool = True
    orientation: int = 1
    solver: str = "tsit5"
    rtol: float = 1e-10
    atol: float = 1e-12
    step: str = "adaptive"
    steps_per_cycle: int = 256
    max_steps: int = 100_000
    adjoint: str = "recursive"
    cycles: int = 1
    actuation: str = "force"
    saves_per_cycle: int = 64
    quadrature_points: int = 64

    def __post_init__(self):
        variant_coefficients(self.variant)

        def integer(value, lowest):
            return isinstance(value, int) and not isinstance(value, bool) and value >= lowest

        def flag(value):
            return isinstance(value, bool)

        def positive(value):
            return isinstance(value, (int, float)) and not isinstance(value, bool) and 0 < value < float("inf")

        checks = {
            "order must be an integer in 0..3": integer(self.order, 0) and self.order <= 3,
            "faxen, far_field, deformation, strain and sliding must be True or False": all(
                flag(v) for v in (self.faxen, self.far_field, self.deformation, self.strain, self.sliding)),
            "orientation must be +1 or -1": self.orientation in (1, -1) and not isinstance(self.orientation, bool),
            f"solver must be one of {sorted(SOLVERS)}": self.solver in SOLVERS,
            f"adjoint must be one of {sorted(ADJOINTS)}": self.adjoint in ADJOINTS,
            "step must be 'adaptive' or 'constant'": self.step in ("adaptive", "constant"),
            f"solver {self.solver!r} is implicit: its Newton iteration takes its tolerances from adaptive steps "
            "(step='adaptive'); the problem is not stiff, so constant steps of an explicit solver (tsit5) are "
            "the cheap choice": not (self.solver in IMPLICIT and self.step == "constant"),
            "actuation must be 'force' or 'length'": self.actuation in ("force", "length"),
            "rtol and atol must be finite and > 0": positive(self.rtol) and positive(self.atol),
            "cycles, steps_per_cycle, saves_per_cycle and max_steps must be integers >= 1": all(
                integer(v, 1) for v in (self.cycles, self.steps_per_cycle, self.saves_per_cycle, self.max_steps)),
            f"quadrature_points must be an integer >= {MIN_QUADRATURE_POINTS} (the fewest that integrate the "
            "degree-4 velocity polynomial of a sinusoid exactly)": integer(self.quadrature_points, MIN_QUADRATURE_POINTS),
        }
        for message, ok in checks.items():
            if not ok:
                raise ValueError(f"SwimmerConfig: {message}")

    def replace(self, **changes) -> "SwimmerConfig":
        return replace(self, **changes)


# A velocity is stored exactly as {(n, k, m): c}, meaning sum c eps^n f^k L^m with f = f_A = -f_B.
Monomials = dict[tuple[int, int, int], Fraction]


def _add(table: Monomials, n: int, k: int, laurent, scale) -> None:
    for m, c in laurent:
        table[(n, k, m)] = table.get((n, k, m), 0) + scale * c


def merge(a: Monomials, b: Monomials, scale=1) -> Monomials:
    """``scale (a + b)``, zero terms dropped."""
    out = {key: scale * (a.get(key, 0) + b.get(key, 0)) for key in a.keys() | b.keys()}
    return {key: c for key, c in out.items() if c}


def _far_field(*tables: Monomials) -> tuple[Monomials, ...]:
    """Keep, for each (n, k), only the slowest-decaying power of L over all the tables together
    (so a term of one sphere is never kept while its partner of the same power is dropped)."""
    top: dict[tuple[int, int], int] = {}
    for table in tables:
        for n, k, m in table:
            top[(n, k)] = max(m, top.get((n, k), m))
    return tuple({key: c for key, c in table.items() if key[2] == top[key[:2]]} for table in tables)


def _laurent(mapping) -> tuple[tuple[int, Fraction], ...]:
    return tuple(sorted(mapping.items()))


def _times(a, b):
    """Product of two Laurent polynomials given as ``((power, coefficient), ...)``."""
    out: dict[int, Fraction] = {}
    for m1, c1 in a:
        for m2, c2 in b:
            out[m1 + m2] = out.get(m1 + m2, 0) + c1 * c2
    return tuple(sorted(out.items()))


def _derivative(a):
    return tuple((m - 1, m * c) for m, c in a if m)


def _b_field_at_a(config: "SwimmerConfig", faxen) -> Monomials:
    """A in B's own field of orders 0, 2, 3 (A sits at C = -s in B's frame), ``F_A = 1 + (1/6) Lap``."""
    on_a: Monomials = {}
    for n in (0, 2, 3):
        if n <= config.order:
            field = axial_field(config.variant, n, -config.orientation)
            sign = (-1) ** (n + 1)  # f_B^(n+1)
            _add(on_a, n, n + 1, field.value, sign)
            _add(on_a, n, n + 1, field.laplacian, sign * faxen)
    return on_a


def _a_field_at_b(config: "SwimmerConfig", faxen):
    """B in A's rigid field (B sits at C = +s in A's frame) with ``1 + (1/6) Lap``; returns the table and
    the axial field for the corrections of each variant."""
    rigid = axial_field(config.variant, 0, config.orientation)
    on_b: Monomials = {}
    _add(on_b, 0, 1, rigid.value, 1)
    _add(on_b, 0, 1, rigid.laplacian, faxen)
    return on_b, rigid


def _paper_couplings(config: "SwimmerConfig", faxen):
    on_a = _b_field_at_a(config, faxen)
    on_b, rigid = _a_field_at_b(config, faxen)
    if config.order >= 2 and config.faxen:
        _add(on_b, 2, 3, rigid.laplacian, PAPER.faxen_b2)  # f_A f_B^2 = f^3
    return on_a, on_b


def _consistent_couplings(config: "SwimmerConfig", faxen):
    s = config.orientation
    on_a = _b_field_at_a(config, faxen)
    on_b, rigid = _a_field_at_b(config, faxen)
    # A's flow along the axis at B: v_z(z_A + s L) = value(L), so E_zz = s value'(L), d_zz v_z = value''(L).
    strain = tuple((m, s * c) for m, c in _derivative(rigid.value))
    curvature = _derivative(_derivative(rigid.value))
    # Faxen law of B's P2 shape delta, per delta: (-1/6) Lap v + (1/2) d_zz v (faxen.faxen_deformed).
    shape_faxen = _sum(_scale(rigid.laplacian, FAXEN_P2_LAPLACIAN), _scale(curvature, FAXEN_P2_AXIAL))
    shape_faxen = shape_faxen if config.faxen else ()
    if config.order >= 2:
        delta_self = CONSISTENT.shape[2].legendre().get(2, 0)  # s^(2) = delta_self f_B^2 P2
        _add(on_b, 2, 3, shape_faxen, delta_self)  # f_A f_B^2 = f^3
    if config.order >= 1 and config.deformation:
        # B's P2 shape is driven by A's strain E_zz at B, which is odd in the direction from A to B:
        # delta_2 = s eps f_A sum_m c_m L^m, so a mirror image (s, f) -> (-s, -f) keeps B's shape.
        delta = _scale(_laurent(AMBIENT_SHAPE2), s)  # per eps f_A
        _add(on_b, 1, 2, delta, -SHAPE_MODES[2].translation)  # mobility f_B delta/5; f_A f_B = -f^2
        _add(on_b, 1, 2, _times(delta, shape_faxen), 1)  # f_A delta (...); f_A^2 = f^2
        mode = axial_of(SHAPE_MODES[2].velocity_r, SHAPE_MODES[2].velocity_theta, -s)
        _add(on_a, 1, 2, _times(delta, _sum(mode.value, _scale(mode.laplacian, faxen))), -1)  # f_B delta
    if config.order >= 3 and config.strain:
        for n, a_n in CONSISTENT.shape[3].legendre().items():  # s^(3) = sum a_n f_B^3 P_n
            _add(on_b, 3, 4, strain, -STRAIN_TRANSLATION[n] * a_n)  # G_n a_n f_B^3 f_A E_zz; f_B^3 f_A = -f^4
    return on_a, on_b


def _scale(a, factor):
    return tuple((m, c * factor) for m, c in a if c * factor)


def _sum(*terms):
    out: dict[int, Fraction] = {}
    for a in terms:
        for m, c in a:
            out[m] = out.get(m, 0) + c
    return tuple(sorted((m, c) for m, c in out.items() if c))


@lru_cache(maxsize=None)
def velocity_monomials(config: "SwimmerConfig") -> tuple[Monomials, Monomials]:
    """Exact ``(U_A, U_B)`` of the first-reflection model as polynomials in eps, f and 1/L.

    Self parts: ``U_A = f_A``, ``U_B = f_B (1 + U_2 eps^2 f_B^2)``; then the couplings of the variant
    (module docstring). ``config.far_field`` keeps only the slowest power of 1/L of each coupling monomial.
    """
    coefficients = variant_coefficients(config.variant)
    faxen = FAXEN_SPHERE if config.faxen else 0
    self_a: Monomials = {(0, 1, 0): Fraction(1)}
    self_b: Monomials = {(0, 1, 0): Fraction(-1)}
    if config.order >= 2:
        self_b[(2, 3, 0)] = -coefficients.velocity2  # f_B^3 = -f^3
    couplings = _paper_couplings if config.variant == "paper" else _consistent_couplings
    on_a, on_b = couplings(config, faxen)
    if config.far_field:
        on_a, on_b = _far_field(on_a, on_b)
    return merge(self_a, on_a), merge(self_b, on_b)


@lru_cache(maxsize=None)
def rate_monomials(config: "SwimmerConfig") -> tuple[Monomials, Monomials]:
    """The sliding-surface terms ``(U_A, U_B)`` as monomials ``{(n, 1, m): c}`` in ``df/dt`` instead of f.

    Empty unless variant "consistent" with ``sliding``: B1 = eps (df_B/dt) u_theta^(1)/sin on r = 1.
    """
    if config.variant == "paper" or not config.sliding or config.order < 1:
        return {}, {}
    b1 = CONSISTENT.solid[1][1].at_r(1).terms.get((0, 0), 0)  # u_theta^(1)/sin at r = 1: 1/2
    squirmer = axial_of(SQUIRMER_VR, SQUIRMER_VTH, -config.orientation)
    on_a: Monomials = {}
    _add(on_a, 1, 1, squirmer.value, -b1)  # df_B/dt = -df/dt
    _add(on_a, 1, 1, squirmer.laplacian, -b1 * (FAXEN_SPHERE if config.faxen else 0))
    if config.far_field:
        (on_a,) = _far_field(on_a)
    return merge(on_a, {}), {(1, 1, 0): -b1 * SQUIRMER_TRANSLATION}


def sliding_shift_monomials(config: "SwimmerConfig") -> Monomials:
    """Force actuation: the separation's O(eps) displacement by the sliding surface,
    ``s int (U_B - U_A)_sliding dt``, as monomials ``{(1, 1, m): c}`` in ``f(t) - f(0)`` at fixed L (the
    sliding terms are linear in df/dt). It survives the small-stroke limit (O(eps), in phase with f),
    and through the pair mobility's slope ``g'(L)`` it drifts L at O(eps/L^2)."""
    rate_a, rate_b = rate_monomials(config)
    return merge(rate_b, {key: -c for key, c in rate_a.items()}, config.orientation)


def evaluate_monomials(table: Monomials, f, separation, eps):
    """``sum c eps^n f^k L^m`` (arrays broadcast), as ``f^(k - n) (eps f)^n L^m``: every velocity term has
    ``k >= n`` (it is f times a function of eps f), so eps = 0 with a large f gives no 0 * inf."""
    shape = jnp.broadcast_shapes(jnp.shape(f), jnp.shape(separation), jnp.shape(eps))
    out = jnp.zeros(shape, dtype=jnp.result_type(f, separation, eps, float))
    s = eps * f
    for (n, k, m), c in sorted(table.items()):
        if c:
            out = out + float(c) * f ** (k - n) * s**n * separation**m
    return out


def sphere_velocities(f, separation, eps, config: "SwimmerConfig", rate=0.0):
    """Axial velocities ``(U_A, U_B)`` for force density ``f = f_A = -f_B`` and its time derivative
    ``rate`` at separation L (arrays; ``rate`` only matters with sliding in variant "consistent")."""
    table_a, table_b = velocity_monomials(config)
    rate_a, rate_b = rate_monomials(config)
    u_a = evaluate_monomials(table_a, f, separation, eps) + evaluate_monomials(rate_a, rate, separation, eps)
    u_b = evaluate_monomials(table_b, f, separation, eps) + evaluate_monomials(rate_b, rate, separation, eps)
    return u_a, u_b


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


# Newton steps for the internal force of length actuation; the residual is a polynomial of degree
# <= 4 in f and the start f = profile is O(1/L) from the root: six steps reach round-off.
NEWTON_STEPS = 6


def prescribed_separation(t, rest, forcing, config: "SwimmerConfig"):
    """Length actuation: ``L(t) = L - 2 s int_0^t f``, the stroke force actuation has at leading order."""
    return rest - 2 * config.orientation * forcing.integral(t)


def internal_force(profile, separation, eps, config: "SwimmerConfig"):
    """The force density ``f_A = -f_B`` that makes ``s (U_B - U_A) = -2 s profile`` at separation L
    (the stroke rate of length actuation; the sliding term is left out)."""
    target = -2 * config.orientation * profile

    def residual(f):
        u_a, u_b = sphere_velocities(f, separation, eps, config)
        return config.orientation * (u_b - u_a) - target

    def newton(_, f):
        return f - residual(f) / jax.grad(residual)(f)

    return jax.lax.fori_loop(0, NEWTON_STEPS, newton, profile)


def length_actuation_force(t, rest, eps, forcing, config: "SwimmerConfig", stroke: bool = True):
    """``(f, df/dt)`` of length actuation at time t; ``stroke=False`` holds the separation at L (the
    small-stroke limit). ``df/dt`` (used only by the O(eps) sliding term) is the time derivative of the
    force solved without sliding, so the length constraint holds to O(eps^2 nu)."""

    def force(t):
        separation = prescribed_separation(t, rest, forcing, config) if stroke else rest
        return internal_force(forcing(t), separation, eps, config)

    return jax.jvp(force, (t,), (jnp.ones_like(t),))


def driving_force(t, params: SwimmerParams, config: "SwimmerConfig", stroke: bool = True):
    """``(f, df/dt)`` at time t: the prescribed profile under force actuation, the solved internal force
    under length actuation (``stroke=False``: solved at the fixed L, the small-stroke limit)."""
    if config.actuation == "force":
        return params.forcing(t), params.forcing.derivative(t)
    return length_actuation_force(t, params.L, params.eps, params.forcing, config, stroke)


def _scaled_rhs(params: SwimmerParams, config: SwimmerConfig):
    """The ODE in units of the period, ``tau = t/T``, for the state ``Y = (midpoint, L - L0)/T``:
    the stroke (~1/nu) and the drift per cycle are then O(1) whatever nu, so rtol and atol mean the
    same at every frequency, and ``Ubar = Y_0(cycles)/cycles``."""
    eps, rest, forcing = params.eps, params.L, params.forcing
    s, period = config.orientation, forcing.period

    def rhs(tau, state):
        t, y = tau * period, state * period
        f, rate = driving_force(t, params, config)
        if config.actuation == "force":
            u_a, u_b = sphere_velocities(f, rest + y[1], eps, config, rate)
            stroke_rate = s * (u_b - u_a)
        else:
            u_a, u_b = sphere_velocities(f, prescribed_separation(t, rest, forcing, config), eps, config, rate)
            stroke_rate = -2 * s * forcing(t)
        # The midpoint's rate (U_A + U_B)/2 holds no O(1) part (f_A + f_B = 0), so the solver's
        # error control acts on the drift itself, not on the stroke.
        return jnp.stack([(u_a + u_b) / 2, stroke_rate])

    return rhs


def _integrate(rhs, state0, separation, config: SwimmerConfig, saveat, norm=None):
    """diffrax over ``[0, cycles]`` (units of the period), stopped by an event at contact
    (``separation(state) <= 2``, checked at the end of every step: a dip inside one step that recovers
    before its end is not seen); errors for contact and for a failed solve. Returns the solution's ys."""
    if config.step == "adaptive":
        controller = diffrax.PIDController(rtol=config.rtol, atol=config.atol, **({} if norm is None else {"norm": norm}))
        dt0 = 1 / 64
    else:
        controller, dt0 = diffrax.ConstantStepSize(), 1 / config.steps_per_cycle
    solution = diffrax.diffeqsolve(
        diffrax.ODETerm(lambda tau, state, args: rhs(tau, state)), SOLVERS[config.solver](), 0.0, float(config.cycles),
        dt0, state0, saveat=saveat, stepsize_controller=controller, max_steps=config.max_steps,
        adjoint=ADJOINTS[config.adjoint](), event=diffrax.Event(lambda tau, state, args, **kw: separation(state) - CONTACT),
        throw=False,
    )
    ys = eqx.error_if(solution.ys, solution.result == diffrax.RESULTS.event_occurred,
                      "the stroke brings the spheres into contact (L(t) <= 2): increase L or nu, or lower the amplitude")
    return eqx.error_if(
        ys, (solution.result != diffrax.RESULTS.successful) & (solution.result != diffrax.RESULTS.event_occurred),
        f"the ODE solver failed (most often: it exhausted its step budget, max_steps={config.max_steps}); "
        "raise SwimmerConfig.max_steps, loosen rtol/atol, or use fewer cycles",
    )


def _solve(params: SwimmerParams, config: SwimmerConfig, trajectory: bool = True):
    """``(ts, ys)``: saved at ``saves_per_cycle`` points per period, or (``trajectory=False``) at the ends only."""
    rest, forcing, period = params.L, params.forcing, params.forcing.period
    taus = jnp.linspace(0.0, config.cycles, config.cycles * config.saves_per_cycle + 1)
    saveat = diffrax.SaveAt(ts=taus) if trajectory else diffrax.SaveAt(t0=True, t1=True)
    ys = period * _integrate(_scaled_rhs(params, config), jnp.zeros(2, dtype=params.eps.dtype),
                             lambda state: rest + state[1] * period, config, saveat)
    ts = taus * period if trajectory else jnp.array([0.0, config.cycles]) * period
    if config.actuation == "length" and trajectory:  # the prescribed stroke, exactly periodic
        ys = ys.at[:, 1].set(jax.vmap(lambda t: prescribed_separation(t, rest, forcing, config))(ts) - rest)
    return ts, ys


def mean_velocity_sensitivities(params: SwimmerParams, config: SwimmerConfig, paths: tuple[str, ...]):
    """``(Ubar, {path: dUbar/dleaf})`` of the ODE in one solve of the forward sensitivity equations
    ``dS/dtau = (d rhs/dY) S + d rhs/dtheta`` beside the state, one column per entry of the leaves.

    The steps are chosen by the state alone (the controller's norm ignores S), as diffrax's
    ``ForwardMode`` does by stop-gradient, so the result is the same derivative of the same discrete
    solution; it costs one solve of a wider state instead of a jvp through the solver's machinery.
    """
    leaves = [params_leaf(params, path) for path in paths]
    flat, unravel = jax.flatten_util.ravel_pytree(leaves)

    def rhs_of(tau, state, theta):
        p = eqx.tree_at(lambda q: [leaf_at(q, path) for path in paths], params, unravel(theta))
        return _scaled_rhs(p, config)(tau, state)

    basis = jnp.eye(flat.size, dtype=flat.dtype)
    k = flat.size

    # One flat vector z = (state, dstate/dtheta_1, ...): diffrax's per-step cost grows with the number
    # of arrays and dimensions, and a Python loop of jvps (the primal shared by XLA) beats a vmap here.
    def rhs(tau, z):
        columns = []
        for i in range(k):
            primal, tangent = jax.jvp(lambda y, th: rhs_of(tau, y, th), (z[:2], flat), (z[2 + 2 * i:4 + 2 * i], basis[i]))
            columns.append(tangent)
        return jnp.concatenate([primal, *columns])

    period = params.forcing.period
    z0 = jnp.zeros(2 * (1 + k), dtype=flat.dtype)
    zs = _integrate(rhs, z0, lambda z: params.L + z[1] * period, config, diffrax.SaveAt(t1=True),
                    norm=lambda error: jnp.sqrt(jnp.mean(error[:2] ** 2)))  # rms over the state only
    end = zs[-1].reshape(1 + k, 2) / config.cycles  # Ubar = Y_0(cycles)/cycles, and so its derivatives
    return end[0, 0], dict(zip(paths, unravel(end[1:, 0])))


@readable
def simulate(params: SwimmerParams, config: SwimmerConfig = SwimmerConfig()) -> Trajectory:
    """Integrate the sphere positions over ``config.cycles`` forcing periods from rest separation L."""
    require_float64(params.eps, params.L, *jax.tree.leaves(params.forcing), where="simulate")
    return _simulate(params, config)


@eqx.filter_jit
def _simulate(params: SwimmerParams, config: SwimmerConfig) -> Trajectory:
    ts, ys = _solve(params.validate(), config)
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
