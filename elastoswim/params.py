"""The swimmer's inputs: the parameter pytree (what sweeps and gradients change) and the static configuration
(what changes the compiled program).

Rigid sphere A and elastic sphere B (unit radii) on the z axis, ``z_B = z_A + s L`` with ``s = +1``
(A behind B, the paper's layout) or ``s = -1`` (mirrored). Forces ``F_A/V = -F_B/V = (9/2) eps f(t) e_z``,
so ``f_A = f``, ``f_B = -f`` are the spheres' isolated rigid velocities (units of U_ch; time in R0/U_ch).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import equinox as eqx
import jax
import jax.numpy as jnp

from ._validate import as_real, eps_failure, guard
from .forcing import AbstractForcing, Sinusoid

# The swimmer's two spheres of radius 1 touch at L = 2.
CONTACT = 2.0
# A stroke whose closest approach is within this many ulps of its rest length above contact touches: its
# minimum carries the round-off of ``rest - 2 int f``, so an exactly touching stroke may compute as 2 + 1 ulp.
CONTACT_ULPS = 8
# diffrax solvers and adjoints by name (``dynamics`` maps them to their classes); implicit solvers take
# their Newton tolerances from the adaptive step-size controller.
SOLVER_NAMES = ("tsit5", "dopri5", "dopri8", "heun", "kvaerno5")
IMPLICIT = ("kvaerno5",)
ADJOINT_NAMES = ("recursive", "forward", "direct")
# The velocities are polynomials of degree <= 4 in f: a sinusoid's cycle mean is exact with 5 points.
MIN_QUADRATURE_POINTS = 5
# The swimmer's variants: the fields' two (constants.VARIANTS) and the one fitted to the full solution.
SWIMMER_VARIANTS = ("paper", "consistent", "calibrated")
# B's solid: its shape the instantaneous load's, or relaxing towards it (SwimmerConfig.dynamics).
DYNAMICS = ("quasi-static", "relaxing")


def touches(closest, rest):
    """Whether a stroke of closest approach ``closest`` from rest length ``rest`` reaches contact (to its
    round-off)."""
    return closest <= CONTACT + CONTACT_ULPS * jnp.finfo(jnp.result_type(closest)).eps * jnp.max(
        jnp.abs(rest)
    )


def length_failures(lengths, what: str):
    """A non-finite length and an overlap, each with its own message."""
    return [
        (~jnp.all(jnp.isfinite(lengths)), f"{what} must be finite"),
        (
            ~jnp.all(~jnp.isfinite(lengths) | (lengths > CONTACT)),
            f"{what} must be > 2: spheres of radius 1 overlap at L <= 2",
        ),
    ]


class SwimmerParams(eqx.Module):
    """Everything a sweep or gradient may change, as arrays: ``eps``, rest separation ``L`` (centre
    to centre, units of R0, at t = 0) and the ``forcing`` profile."""

    eps: jax.Array
    L: jax.Array
    forcing: AbstractForcing

    def __init__(self, eps=0.1, L=10.0, forcing=None):
        self.eps = as_real(eps, "SwimmerParams.eps")
        self.L = as_real(L, "SwimmerParams.L")
        self.forcing = Sinusoid() if forcing is None else forcing
        if not isinstance(self.forcing, AbstractForcing):
            raise TypeError(
                "forcing must be a forcing profile (an AbstractForcing: Sinusoid, Fourier or Periodic)"
            )

    def failures(self):
        """``(predicate, message)`` pairs, true where a parameter is outside the model's domain."""
        return [
            eps_failure(self.eps),
            *length_failures(self.L, "L"),
            *self.forcing.failures(),
        ]

    def validate(self) -> SwimmerParams:
        """The same parameters with every check on ``L`` (used by every method): at the start of a
        computation, so a bad input stops it early; ``guard`` the result as well."""
        return eqx.tree_at(lambda p: p.L, self, guard(self.L, *self.failures()))

    def guard(self, value):
        """``value`` carrying every check: attach to a result, so no check is dropped as dead code when a
        parameter does not reach the result (eps at order 0)."""
        return guard(value, *self.failures())


def leaf_at(params, path: str):
    """The node of ``params`` at the dotted path ``path`` (``"eps"``, ``"forcing.nu"``; digits index a
    sequence)."""
    node = params
    for part in path.split("."):
        node = node[int(part)] if part.isdigit() else getattr(node, part)
    return node


def params_leaf(params: SwimmerParams, path: str) -> jax.Array:
    """The array leaf at ``path``; ``ValueError`` naming the path if there is none."""
    try:
        node = leaf_at(params, path)
    except AttributeError:
        node = None
    if not isinstance(node, jax.Array):
        raise ValueError(
            f"{path!r} is not an array leaf of {type(params).__name__} "
            f"(e.g. 'eps', 'L', 'forcing.nu', 'forcing.amplitude', 'forcing.sin')"
        )
    return node


def with_leaves(params, paths, leaves):
    """``params`` with the leaves at the dotted ``paths`` replaced by ``leaves`` (a sequence, in order)."""
    return eqx.tree_at(lambda q: [leaf_at(q, path) for path in paths], params, list(leaves))


def array_paths(params) -> tuple[str, ...]:
    """The dotted paths of every array leaf, nested modules included (``"eps"``, ``"L"``,
    ``"forcing.amplitude"``, ``"forcing.inner.sin"``; a sequence's entries by index)."""
    return tuple(
        ".".join(_path_part(key) for key in path)
        for path, leaf in jax.tree_util.tree_flatten_with_path(params)[0]
        if isinstance(leaf, jax.Array)
    )


def _path_part(key) -> str:
    if isinstance(key, jax.tree_util.GetAttrKey):
        return key.name
    if isinstance(key, jax.tree_util.SequenceKey):
        return str(key.idx)
    raise TypeError(f"a parameter leaf under {key!r}: only attributes and sequence entries have paths")


@dataclass(frozen=True)
class SwimmerConfig:
    """What changes the compiled program (static, hashable). The default variant is the corrected model the
    project recommends, ``"consistent"``; ``variant="paper"`` reproduces the published recipe.

    Attributes:
        variant: ``"consistent"`` (the corrected model, the default; docs/physics.md), ``"paper"`` (the
            published model, printed slips mended: reproduces the paper's numbers) or ``"calibrated"`` (the consistent model with the powers of 1/L it does
            not derive fitted to the full solution, ``elastoswim.calibrated``; every coupling on, order 3).
        order: truncation in eps of B's fields and of the couplings, 0 to 3.
        faxen: include the Faxen Laplacian corrections of every sphere's velocity in the other's flow.
        far_field: keep, of every coupling monomial, only the slowest-decaying power of 1/L (the limit in
            which the closed forms are exact).
        deformation: variant "consistent": B's O(eps) P2 shape in A's strain (its mobility, its Faxen law,
            its flow at A). Ignored by "paper".
        strain: variant "consistent": B's O(eps^3) translation in A's strain, the whole response of its
            deformed, prestressed body (the frozen odd shape modes' translation is the part that cancels
            their stresslet at A). Ignored by "paper".
        reflection: variant "consistent": B's O(eps) P2 shape from its own flow reflected by A (1/L^5) and
            that shape's change of B's stresslet in A's strain, seen at A (1/L^6); with them the O(eps)
            swimming is exact through 1/L^6. Ignored by "paper".
        sliding: variant "consistent": B's sliding surface (the O(eps) tangential displacement changing in
            time: a squirmer). Ignored by "paper".
        dynamics: ``"quasi-static"`` (B's shape is the one its instantaneous load gives: needs
            ``nu eps << 1``) or ``"relaxing"`` (B's O(eps) shape modes relax with their derived times,
            ``tau_2 = (3/2) eps`` for the P2 shape in A's strain and ``tau_1 = (2/3) eps`` for the sliding
            surface, in the periodic steady state of the forcing; docs/physics.md section 2.7). Variants
            "consistent" and "calibrated".
        orientation: ``+1``: A behind B (``z_B = z_A + L``); ``-1``: the mirror image.
        solver: the ODE solver, one of ``SOLVER_NAMES`` (diffrax's Tsit5, Dopri5, Dopri8, Heun, Kvaerno5).
        rtol: relative tolerance of adaptive steps (units of the period: the same at every frequency).
        atol: absolute tolerance of adaptive steps (state scaled by the period).
        step: ``"adaptive"`` (PID controller) or ``"constant"`` (``steps_per_cycle`` steps per period; on
            this smooth periodic problem the cheapest accurate choice, docs/numerics.md).
        steps_per_cycle: constant steps per period.
        max_steps: the solver's step budget (a clear error when it runs out).
        adjoint: how diffrax differentiates a solve: ``"recursive"`` (checkpointed reverse mode),
            ``"forward"`` (forward mode), ``"direct"`` (both, to every order, at ~5x the cost). The cycle
            means' first derivatives take either mode with any of them (``dynamics.cycle_means``); it
            matters for ``simulate``, scenes and second derivatives.
        cycles: forcing periods of one ODE run (the mean velocity is over all of them).
        actuation: ``"force"`` (the paper's: f(t) prescribed, L(t) follows and may drift) or ``"length"``
            (the rod length ``L(t) = L - 2 s int_0^t f`` prescribed, the internal force solved at each
            instant: the stroke repeats).
        saves_per_cycle: trajectory samples per period (``simulate``).
        quadrature_points: trapezoidal points per period of the quadrature methods (at least
            ``MIN_QUADRATURE_POINTS``; more where the forcing needs them to be exact).
    """

    variant: str = "consistent"
    order: int = 3
    faxen: bool = True
    far_field: bool = False
    deformation: bool = True
    strain: bool = True
    reflection: bool = True
    sliding: bool = True
    dynamics: str = "quasi-static"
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
        if self.variant not in SWIMMER_VARIANTS:
            raise ValueError(f"unknown variant {self.variant!r}; choose one of {list(SWIMMER_VARIANTS)}")

        def integer(value, lowest):
            return isinstance(value, int) and not isinstance(value, bool) and value >= lowest

        def flag(value):
            return isinstance(value, bool)

        def positive(value):
            return (
                isinstance(value, (int, float)) and not isinstance(value, bool) and 0 < value < float("inf")
            )

        checks = {
            "order must be an integer in 0..3": integer(self.order, 0) and self.order <= 3,
            "faxen, far_field, deformation, strain, reflection and sliding must be True or False": all(
                flag(v)
                for v in (
                    self.faxen,
                    self.far_field,
                    self.deformation,
                    self.strain,
                    self.reflection,
                    self.sliding,
                )
            ),
            "variant 'calibrated' is fitted with every coupling of the consistent model: it needs order=3, "
            "faxen, deformation, strain and reflection on and far_field off (sliding, a rate effect the "
            "quasi-static full solution does not have, may be switched)": self.variant != "calibrated"
            or (
                self.order == 3
                and self.faxen
                and self.deformation
                and self.strain
                and self.reflection
                and not self.far_field
            ),
            f"dynamics must be one of {list(DYNAMICS)}": self.dynamics in DYNAMICS,
            "dynamics 'relaxing' needs variant 'consistent' or 'calibrated' (the paper's model is quasi-static "
            "as published)": self.dynamics != "relaxing" or self.variant != "paper",
            "orientation must be +1 or -1": self.orientation in (1, -1)
            and not isinstance(self.orientation, bool),
            f"solver must be one of {sorted(SOLVER_NAMES)}": self.solver in SOLVER_NAMES,
            f"adjoint must be one of {sorted(ADJOINT_NAMES)}": self.adjoint in ADJOINT_NAMES,
            "step must be 'adaptive' or 'constant'": self.step in ("adaptive", "constant"),
            f"solver {self.solver!r} is implicit: its Newton iteration takes its tolerances from adaptive steps "
            "(step='adaptive'); the problem is not stiff, so constant steps of an explicit solver (tsit5) are "
            "the cheap choice": not (self.solver in IMPLICIT and self.step == "constant"),
            "actuation must be 'force' or 'length'": self.actuation in ("force", "length"),
            "rtol and atol must be finite and > 0": positive(self.rtol) and positive(self.atol),
            "cycles, steps_per_cycle, saves_per_cycle and max_steps must be integers >= 1": all(
                integer(v, 1)
                for v in (self.cycles, self.steps_per_cycle, self.saves_per_cycle, self.max_steps)
            ),
            f"quadrature_points must be an integer >= {MIN_QUADRATURE_POINTS} (the fewest that integrate the "
            "degree-4 velocity polynomial of a sinusoid exactly)": integer(
                self.quadrature_points, MIN_QUADRATURE_POINTS
            ),
        }
        for message, ok in checks.items():
            if not ok:
                raise ValueError(f"SwimmerConfig: {message}")

    def replace(self, **changes) -> SwimmerConfig:
        return replace(self, **changes)
