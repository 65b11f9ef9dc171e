"""Scenes: N unit spheres on the z axis, each of its own material, joined by N - 1 links.

A ``Scene`` (static) says what each sphere is (a material record, ``elastoswim.materials``: ``Rigid()``,
``NeoHookean()`` or one of your own; the names ``"rigid"`` and ``"elastic"`` are taken for the first two),
what each link between neighbours is, and the model (``SwimmerConfig``: variant, order, couplings,
solver); ``SceneParams`` (a pytree) holds the numbers, among them one eps per elastic sphere.
Sphere i sits behind sphere i + 1; link i joins them with length ``L_i = z_{i+1} - z_i`` and tension
``t_i`` (force density in the swimmer's units: sphere i gets ``+t_i``, sphere i + 1 gets ``-t_i``, so a
positive tension pulls the pair together). A link is one of

- ``"force"``: the tension is a prescribed forcing, ``t_i = f_i(t)`` (the swimmer's force actuation);
- ``"length"``: the length is prescribed, ``L_i(t) = L_i(0) - 2 int_0^t f_i`` (the swimmer's length
  actuation; ``arm_stroke`` builds ``L_i = l + d cos(nu t + phi)``), the tension solved at each instant;
- ``"spring"``: a passive spring, ``t_i = k_i (L_i - l_i)`` with stiffness ``k_i > 0`` (units of the
  swimmer's force density per unit length) and rest length ``l_i``.

Each sphere's velocity is its isolated velocity plus the first reflection of every other sphere's flow,
summed over the ordered pairs, each pair as if alone (docs/physics.md section 5), with the tables built
from the two spheres' records (``pair_tables.pair_monomials``, exact in each sphere's eps): a rigid pair's
is the Rotne-Prager mobility, ``3/(2d) - 1/d^3``; a rigid and an elastic sphere's is the two-sphere
swimmer's model term by term; two elastic spheres add the cross terms of derivation/two_elastic.py.
Variant "consistent" for any scene; variants "paper" and "calibrated" only for the swimmer's own two
spheres (``Rigid()`` and ``NeoHookean()``), whose tables are the swimmer's (``couplings.pair_monomials``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cache

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from . import couplings, pair_tables
from ._validate import (
    ModelError,
    as_real,
    eps_failure,
    guard,
    is_concrete,
    readable,
    require_float64,
    warn_expansion,
)
from .cycle import mean_velocity
from .dynamics import CONTACT_MESSAGE, _integrate, final_state, simulate
from .forcing import AbstractForcing, Fourier, Negated, closest_approach, cycle_mean
from .materials import Material, NeoHookean, Rigid, as_material
from .methods import METHODS
from .params import CONTACT, SwimmerConfig, SwimmerParams, length_failures, touches
from .rigid_pair import warn_first_reflection

LINK_KINDS = ("force", "length", "spring")
# Newton steps for the tensions of length links, started from the no-interaction tensions: with elastic
# spheres the residual is a polynomial of degree <= order + 1 <= 4 in them (six steps reach round-off, as
# for the swimmer); with rigid spheres alone it is affine, solved at once (``_stroke_matrix``).
NEWTON_STEPS = 6


@dataclass(frozen=True)
class Scene:
    """A scene's structure (static, hashable).

    Attributes:
        spheres: each sphere's material (``elastoswim.materials.Material``: ``Rigid()``, ``NeoHookean()``, a
            record of your own), from the rearmost (smallest z) forward; the names ``"rigid"`` and
            ``"elastic"`` are accepted and stored as ``Rigid()`` and ``NeoHookean()``.
        links: each link's kind ("force", "length" or "spring"), link i joining spheres i and i + 1.
        model: the couplings and the ODE's settings (``SwimmerConfig``; its ``actuation`` and
            ``orientation`` are the scene's links and layout, so they keep their defaults).
    """

    spheres: tuple[Material, ...] = ("rigid", "elastic")
    links: tuple[str, ...] = ("force",)
    model: SwimmerConfig = field(default_factory=lambda: SwimmerConfig(variant="consistent"))

    def __post_init__(self):
        try:
            spheres = tuple(as_material(sphere) for sphere in self.spheres)
        except ValueError as error:
            raise ValueError(f"Scene: {error}") from None
        links, model = tuple(self.links), self.model
        object.__setattr__(self, "spheres", spheres)
        object.__setattr__(self, "links", links)
        checks = {
            "at least two spheres": len(spheres) >= 2,
            f"one link per pair of neighbours (N - 1 = {len(spheres) - 1}), each one of {LINK_KINDS}": len(
                links
            )
            == len(spheres) - 1
            and all(k in LINK_KINDS for k in links),
            "at least one active link ('force' or 'length'): springs alone do not move": any(
                k != "spring" for k in links
            ),
            "model must be a SwimmerConfig": isinstance(model, SwimmerConfig),
        }
        for message, ok in checks.items():
            if not ok:
                raise ValueError(f"Scene: {message}; got spheres={spheres}, links={links}")
        swimmer = is_swimmer(self)
        model_checks = {
            "variant 'calibrated' is fitted to the two-sphere swimmer alone (one rigid, one elastic sphere)": model.variant
            != "calibrated"
            or swimmer,
            "variant 'paper' is the paper's own scene: one rigid and one elastic sphere": model.variant
            != "paper"
            or swimmer,
            "far_field is the swimmer's alone (its truncation pairs the two spheres' terms)": not model.far_field
            or swimmer,
            "dynamics 'relaxing' is the two-sphere swimmer's so far (a relaxing sphere among several is not "
            "built): use the quasi-static model": model.dynamics == "quasi-static" or swimmer,
            "model.actuation and model.orientation are the scene's links and layout: keep their defaults": model.actuation
            == "force"
            and model.orientation == 1,
        }
        for message, ok in model_checks.items():
            if not ok:
                raise ValueError(f"Scene: {message}")

    @property
    def size(self) -> int:
        return len(self.spheres)

    @property
    def elastic(self) -> tuple[int, ...]:
        """The indices of the deformable spheres (``Material.deformable``), rear first: ``SceneParams.eps``
        holds one eps for each, in this order."""
        return tuple(i for i, sphere in enumerate(self.spheres) if sphere.deformable)

    def replace(self, **changes) -> Scene:
        return replace(self, **changes)


class Spring(eqx.Module):
    """A passive link: tension ``stiffness (L - rest)``; ``stiffness > 0``, ``rest > 2``."""

    stiffness: jax.Array
    rest: jax.Array

    def __init__(self, stiffness, rest):
        self.stiffness = as_real(stiffness, "Spring.stiffness")
        self.rest = as_real(rest, "Spring.rest")

    def failures(self):
        return [
            (
                ~jnp.all((self.stiffness > 0) & jnp.isfinite(self.stiffness)),
                "a spring's stiffness must be finite and > 0",
            ),
            (
                ~jnp.all((self.rest > CONTACT) & jnp.isfinite(self.rest)),
                "a spring's rest length must be finite and > 2",
            ),
        ]


def arm_stroke(nu, amplitude, phase=0.0) -> Fourier:
    """The profile of a length link ``L(t) = l + amplitude cos(nu t + phase)``: ``f = -(1/2) dL/dt``.
    The link's length at t = 0 is then ``l + amplitude cos(phase)``."""
    half = 0.5 * as_real(amplitude, "arm_stroke.amplitude") * as_real(nu, "arm_stroke.nu")
    phase = as_real(phase, "arm_stroke.phase")
    return Fourier(nu, (half * jnp.sin(phase))[None], (half * jnp.cos(phase))[None])


class SceneParams(eqx.Module):
    """A scene's numbers: ``eps``, one per elastic sphere (``Scene.elastic``, rear first: shape (E,); a
    scalar where the scene has at most one, as before; each sphere's ``eta_f U_ch / (G R0)``, finite and
    >= 0); ``lengths`` (N - 1,), each link's length at t = 0 (centre to centre, units of R0); ``drives``,
    one per link: an ``AbstractForcing`` for a force or length link (all of one frequency), a ``Spring``
    for a spring."""

    eps: jax.Array
    lengths: jax.Array
    drives: tuple

    def __init__(self, eps, lengths, drives):
        self.eps = as_real(eps, "SceneParams.eps")
        self.lengths = as_real(lengths, "SceneParams.lengths")
        self.drives = tuple(drives)
        if self.lengths.ndim != 1 or self.lengths.shape[0] != len(self.drives):
            raise ValueError(
                f"SceneParams: lengths must have shape (N - 1,) = ({len(self.drives)},), one per drive; "
                f"got {self.lengths.shape}"
            )

    def forcings(self) -> list[AbstractForcing]:
        return [d for d in self.drives if isinstance(d, AbstractForcing)]

    @property
    def period(self):
        return self.forcings()[0].period

    def failures(self, scene: Scene | None = None):
        """``(predicate, message)`` pairs, true where a number is outside the model's domain; with the
        ``scene``, each elastic sphere's eps has its own, naming the sphere."""
        nus = [f.nu for f in self.forcings()]
        elastic = () if scene is None else scene.elastic
        if elastic:
            per_sphere = sphere_eps(self.eps, scene)
            eps = [
                (
                    ~((per_sphere[i] >= 0) & jnp.isfinite(per_sphere[i])),
                    f"SceneParams.eps of sphere {i} ({scene.spheres[i].name}) must be finite and >= 0",
                )
                for i in elastic
            ]
        else:
            eps = [eps_failure(self.eps)]
        return [
            *eps,
            *length_failures(self.lengths, "every link length"),
            (
                ~jnp.all(jnp.stack([jnp.all(nu == nus[0]) for nu in nus])),
                "every forcing of a scene must have the same frequency nu (one period for the cycle mean)",
            ),
            *(failure for drive in self.drives for failure in drive.failures()),
        ]


def _check(params: SceneParams, scene: Scene, where: str, method: str = "ode", methods=("ode",)) -> None:
    """The method is one the scene takes, the drives match the links (types are structure: checked
    eagerly), in float64."""
    if method not in methods:
        raise ValueError(f"{where}: method must be one of {methods} for this scene, got {method!r}")
    if len(params.drives) != len(scene.links):
        raise ValueError(f"SceneParams has {len(params.drives)} drives for {len(scene.links)} links")
    for i, (kind, drive) in enumerate(zip(scene.links, params.drives, strict=True)):
        wanted = Spring if kind == "spring" else AbstractForcing
        if not isinstance(drive, wanted):
            raise TypeError(
                f"link {i} is a {kind!r} link: its drive must be a {wanted.__name__}, got {type(drive).__name__}"
            )
    require_float64(params.eps, params.lengths, *jax.tree.leaves(params.drives), where=where)
    per_sphere = sphere_eps(params.eps, scene)
    if is_concrete(per_sphere):  # eagerly, each elastic sphere's eps by name (traced: the guards do)
        for i in scene.elastic:
            value = float(per_sphere[i])
            if not (np.isfinite(value) and value >= 0):
                raise ModelError(
                    f"{where}: SceneParams.eps of sphere {i} ({scene.spheres[i].name}) must be finite and "
                    f">= 0, got {value}"
                )


def sphere_eps(eps, scene: Scene):
    """(N,): each sphere's eps from ``SceneParams.eps`` (one per elastic sphere, ``Scene.elastic``, or a
    scalar for a scene with at most one), 0 for the rigid ones; ``ValueError`` for the wrong number."""
    eps, elastic = jnp.asarray(eps), scene.elastic
    if not (eps.shape == (len(elastic),) or (eps.ndim == 0 and len(elastic) <= 1)):
        names = ", ".join(f"{i} ({scene.spheres[i].name})" for i in elastic) or "none"
        scalar = " (or a scalar)" if len(elastic) <= 1 else ""
        raise ValueError(
            f"SceneParams.eps: one eps per elastic sphere, shape ({len(elastic)},){scalar}; the scene's "
            f"elastic spheres are {names}; got shape {eps.shape}"
        )
    return jnp.zeros(scene.size, eps.dtype).at[np.array(elastic, dtype=int)].set(eps)


class _Table:
    """A pair table ``{(nR, nS, a, b, m): c}`` for evaluation (static: host arrays): row j is the monomial
    ``eps_own^nR eps_other^nS own^a other^b`` (``exponents`` (J, 4)) times a polynomial in 1/d,
    ``sum_k C[j, k] d^-k`` (``coefficients`` (J, K); every coupling decays, m <= 0)."""

    def __init__(self, table):
        rows = sorted({key[:4] for key in table})
        depth = 1 - min(key[4] for key in table)
        assert max(key[4] for key in table) <= 0, "a coupling that grows with distance"
        self.exponents = np.array(rows, dtype=int)
        self.coefficients = np.zeros((len(rows), depth))
        for (n_own, n_other, a, b, m), c in table.items():
            self.coefficients[rows.index((n_own, n_other, a, b)), -m] += float(c)

    def __call__(self, own, other, inverse_distance, eps_own, eps_other):
        """``(P,)`` values at P pairs (each argument (P,): the forces, 1/d and the two spheres' eps)."""
        n_own, n_other, a, b = (self.exponents[:, i] for i in range(4))
        monomial = (
            _powers(eps_own, n_own.max() + 1)[:, n_own]
            * _powers(eps_other, n_other.max() + 1)[:, n_other]
            * _powers(own, a.max() + 1)[:, a]
            * _powers(other, b.max() + 1)[:, b]
        )
        in_distance = _powers(inverse_distance, self.coefficients.shape[1]) @ jnp.asarray(
            self.coefficients.T, inverse_distance.dtype
        )
        return jnp.sum(monomial * in_distance, axis=-1)


def _powers(x, count: int):
    """``(..., count)``: ``1, x, ..., x^(count - 1)`` by products (so derivatives at x = 0 stay finite)."""
    x = jnp.asarray(x)
    factors = jnp.concatenate(
        [jnp.ones((*x.shape, 1), x.dtype), jnp.broadcast_to(x[..., None], (*x.shape, count - 1))], axis=-1
    )
    return jnp.cumprod(factors, axis=-1)


def _one_eps_to_two(table, receiver: Material, source: Material):
    """The swimmer's per-pair table ``{(n, a, b, m): c}`` (n the power of its one elastic sphere's eps) as
    ``{(nR, nS, a, b, m): c}``."""
    return {
        (n if receiver.deformable else 0, n if source.deformable else 0, a, b, m): c
        for (n, a, b, m), c in table.items()
    }


@cache
def pair_tables_of(model: SwimmerConfig, receiver: Material, source: Material, side: int):
    """``(forces, rates)`` of one ordered pair, ``{(nR, nS, a, b, m): c}``: built from the two records in
    variant "consistent" (``pair_tables.pair_monomials``); the swimmer's own tables in its other variants
    (``couplings.pair_monomials``, for its two spheres only)."""
    if model.variant == "consistent":
        return pair_tables.pair_monomials(receiver, source, side, model)
    tables = couplings.pair_monomials(model, receiver, source, side)
    return tuple(_one_eps_to_two(table, receiver, source) for table in tables)


@cache
def self_tables_of(model: SwimmerConfig, material: Material):
    """``(forces, rates)`` of an isolated sphere, ``{(n, 0, a, 0, 0): c}`` (as ``pair_tables_of``)."""
    if model.variant == "consistent":
        return pair_tables.self_monomials(material, model)
    tables = couplings.self_monomials(model, material)
    return tuple(_one_eps_to_two(table, material, Rigid()) for table in tables)


@cache
def _pair_groups(scene: Scene):
    """``[(receivers, sources, forces, rates)]``: the ordered pairs grouped by (materials, side), index
    arrays beside their dense tables, so each group is evaluated at once over its pairs."""
    groups: dict = {}
    for i, sphere_i in enumerate(scene.spheres):
        for j, sphere_j in enumerate(scene.spheres):
            if i != j:
                groups.setdefault((sphere_i, sphere_j, 1 if i > j else -1), []).append((i, j))
    out = []
    for (receiver, source, side), pairs in sorted(
        groups.items(), key=lambda g: (g[0][0].name, g[0][1].name, g[0][2])
    ):
        forces, rates = pair_tables_of(scene.model, receiver, source, side)
        index = np.array(pairs)
        out.append((index[:, 0], index[:, 1], _Table(forces), _Table(rates) if rates else None))
    return out


@cache
def _self_groups(scene: Scene):
    """``[(members, forces, rates)]``: each material's spheres beside its isolated-velocity tables."""
    out = []
    for material in dict.fromkeys(scene.spheres):
        members = np.array([i for i, sphere in enumerate(scene.spheres) if sphere == material], dtype=int)
        forces, rates = self_tables_of(scene.model, material)
        out.append((members, _Table(forces), _Table(rates) if rates else None))
    return out


def _has_rates(scene: Scene) -> bool:
    """Whether any table of the scene has sliding terms (then the velocities need the tensions' rates)."""
    return any(group[-1] is not None for group in (*_self_groups(scene), *_pair_groups(scene)))


def sphere_forces(tensions):
    """(N,) net force density on each sphere from the (N - 1,) link tensions."""
    zero = jnp.zeros(1, tensions.dtype)
    return jnp.concatenate([tensions, zero]) - jnp.concatenate([zero, tensions])


def positions(lengths):
    """(N,) positions with the rearmost sphere at 0."""
    return jnp.concatenate([jnp.zeros(1, lengths.dtype), jnp.cumsum(lengths)])


def velocities(tensions, lengths, eps, scene: Scene, rates=None):
    """(N,) axial velocities (units of U_ch) from the link tensions (N - 1,) and lengths (N - 1,), the
    scene's ``eps`` (as ``SceneParams.eps``: one per elastic sphere) and the tensions' time derivatives
    ``rates`` (sliding; None: zero)."""
    return _velocities(jnp.asarray(tensions), jnp.asarray(lengths), sphere_eps(eps, scene), scene, rates)


def _velocities(tensions, lengths, eps, scene: Scene, rates=None):
    """``velocities`` with ``eps`` (N,), each sphere's (``sphere_eps``)."""
    forces, z = sphere_forces(tensions), positions(lengths)
    force_rates = None if rates is None else sphere_forces(rates)
    u = jnp.zeros_like(z)
    for members, table, rate_table in _self_groups(scene):
        ones, own = jnp.ones(members.size, z.dtype), eps[members]
        value = table(forces[members], ones, ones, own, ones)
        if force_rates is not None and rate_table is not None:
            value = value + rate_table(force_rates[members], ones, ones, own, ones)
        u = u.at[members].add(value)
    for receivers, sources, table, rate_table in _pair_groups(scene):
        inverse = 1 / jnp.abs(z[receivers] - z[sources])
        own, other = eps[receivers], eps[sources]
        value = table(forces[receivers], forces[sources], inverse, own, other)
        if force_rates is not None and rate_table is not None:
            value = value + rate_table(force_rates[receivers], force_rates[sources], inverse, own, other)
        u = u.at[receivers].add(value)
    return u


def _length_links(scene: Scene) -> np.ndarray:
    return np.array([kind == "length" for kind in scene.links])


def _link_lengths(t, state_lengths, params: SceneParams, scene: Scene):
    """(N - 1,) lengths at time t: prescribed for length links, the state's for the others."""
    prescribed = [
        params.lengths[i] - 2 * drive.integral(t) if kind == "length" else state_lengths[i]
        for i, (kind, drive) in enumerate(zip(scene.links, params.drives, strict=True))
    ]
    return jnp.stack(prescribed)


def tensions(t, lengths, params: SceneParams, scene: Scene):
    """(N - 1,) link tensions at time t and lengths: prescribed, spring, and (length links) solved so
    each length link's rate is ``-2 f_i(t)`` (without the sliding term)."""
    # A length link starts Newton from its profile f_i(t), the no-interaction tension.
    known = jnp.stack(
        [
            drive.stiffness * (length - drive.rest) if kind == "spring" else drive(t)
            for kind, drive, length in zip(scene.links, params.drives, lengths, strict=True)
        ]
    )
    solved = np.flatnonzero(_length_links(scene))
    if not solved.size:
        return known
    target = -2 * known[solved]
    if not scene.elastic:  # affine in the tensions: one exact step, the Jacobian assembled
        rates = _stroke_matrix(lengths, params.eps, scene)
        step = jnp.linalg.solve(rates[np.ix_(solved, solved)], rates[solved] @ known - target)
        return known.at[solved].add(-step)
    eps = sphere_eps(params.eps, scene)

    def residual(x):
        u = _velocities(known.at[solved].set(x), lengths, eps, scene)
        return (u[solved + 1] - u[solved]) - target

    def newton(_, x):
        return x - jnp.linalg.solve(jax.jacfwd(residual)(x), residual(x))

    return known.at[solved].set(jax.lax.fori_loop(0, NEWTON_STEPS, newton, known[solved]))


def _stroke_matrix(lengths, eps, scene: Scene):
    """(N - 1, N - 1): the links' rates ``dL_i/dt`` per unit tension ``t_j``, for a scene of rigid spheres,
    whose velocities are linear in the forces: ``u = M F``, M (N, N) assembled pair by pair (O(N^2)
    evaluations, where a Jacobian by autodiff costs one evaluation of every pair per link). ``eps`` is the
    scene's (a rigid coupling has none: unused)."""
    z = positions(lengths)
    mobility = jnp.zeros((scene.size, scene.size), z.dtype)
    for members, table, _ in _self_groups(scene):
        ones = jnp.ones(members.size, z.dtype)
        mobility = mobility.at[members, members].add(table(ones, ones, ones, ones, ones))
    for receivers, sources, table, _ in _pair_groups(scene):
        assert np.all(table.exponents[:, 2] + table.exponents[:, 3] == 1), "a rigid coupling is linear"
        assert not np.any(table.exponents[:, :2]), "a rigid coupling has no eps"
        inverse = 1 / jnp.abs(z[receivers] - z[sources])
        ones, zeros = jnp.ones_like(inverse), jnp.zeros_like(inverse)
        mobility = mobility.at[receivers, sources].add(table(zeros, ones, inverse, ones, ones))
        mobility = mobility.at[receivers, receivers].add(table(ones, zeros, inverse, ones, ones))
    links = np.eye(scene.size, scene.size - 1) - np.eye(scene.size, scene.size - 1, k=-1)  # F = D t
    return jnp.diff(mobility @ links, axis=0)


def _motion(params: SceneParams, scene: Scene):
    """``(u, t) = motion(time, state_lengths)``: the (N,) sphere velocities at that time, the sliding terms
    included, and the (N - 1,) link tensions; the lengths of the force and spring links are the state's
    (a length link's is prescribed)."""
    eps, sliding = sphere_eps(params.eps, scene), _has_rates(scene)

    def tension_at(t, state_lengths):
        return tensions(t, _link_lengths(t, state_lengths, params, scene), params, scene)

    def motion(t, state_lengths):
        lengths = _link_lengths(t, state_lengths, params, scene)
        link_tension = tension_at(t, state_lengths)
        u = _velocities(link_tension, lengths, eps, scene)
        if sliding:
            # The tensions' rates along the motion without sliding (the swimmer's df/dt), then the
            # velocities with the sliding terms. The jvp's primal repeats the solve above, and XLA shares
            # it: jax.linearize (one solve, stored residuals) measured 4x slower per step and slower to
            # compile.
            link_tension, rates = jax.jvp(tension_at, (t, state_lengths), (jnp.ones_like(t), jnp.diff(u)))
            u = _velocities(link_tension, lengths, eps, scene, rates)
        return u, link_tension

    return motion


def _power(u, link_tension):
    """The rate of working of the links on the spheres, ``sum_i F_i U_i = -sum_i t_i dL_i/dt`` (units of
    6 pi mu R0 U_ch^2: a tension's unit, 6 pi mu R0 U_ch, times a velocity's)."""
    return -jnp.dot(link_tension, jnp.diff(u))


def _rhs(params: SceneParams, scene: Scene, work: bool):
    """The ODE in units of the period for ``Y = (centroid, L - L(0))/T``, as the swimmer's; with ``work``
    the links' work over T appended (its rate the power, so its end value over the cycles is the mean)."""
    period, motion = params.period, _motion(params, scene)

    def rhs(tau, state):
        t, y = tau * period, state * period
        u, link_tension = motion(t, params.lengths + y[1 : scene.size])
        # A length link's rate is its prescribed one, -2 f_i(t) (the solve meets it without the sliding
        # term), so the state holds the prescribed stroke and the contact event sees it.
        profile = jnp.stack(
            [
                drive(t) if kind == "length" else 0.0
                for kind, drive in zip(scene.links, params.drives, strict=True)
            ]
        )
        rate = jnp.where(_length_links(scene), -2 * profile, jnp.diff(u))
        power = [_power(u, link_tension)[None]] if work else []
        return jnp.concatenate([jnp.mean(u)[None], rate, *power])

    return rhs


def _quadrature(params: SceneParams, scene: Scene):
    """``(Ubar, mean power)`` of a scene whose links are all length links: every length is prescribed, so
    the velocities are functions of time alone and their cycle means trapezoidal quadratures over one
    period (``scene.model.quadrature_points``; spectral, the model's own values with no stroke
    approximation); contact is checked at each link's closest approach (``forcing.closest_approach``)."""
    params = _validated(params, scene)
    period, points, motion = params.period, scene.model.quadrature_points, _motion(params, scene)

    def means(t):
        u, link_tension = motion(t, params.lengths)
        return jnp.stack([jnp.mean(u), _power(u, link_tension)])

    return guard(_length_contact(cycle_mean(means, period, points), params, scene), *params.failures(scene))


def _length_contact(value, params: SceneParams, scene: Scene):
    """``value`` carrying the error of a length link whose prescribed stroke reaches contact, at its
    closest approach (between the time steps or quadrature points too: ``forcing.closest_approach``)."""
    links = np.flatnonzero(_length_links(scene))
    if not links.size:
        return value
    closest = _link_closest(params, scene)[links]
    return eqx.error_if(value, touches(jnp.min(closest), params.lengths), CONTACT_MESSAGE)


@eqx.filter_jit  # the eager warnings take it too (op by op it cost ~0.1 s a link)
def _link_closest(params: SceneParams, scene: Scene):
    """(N - 1,): each length link's closest approach over a period, the others' length at t = 0 (their
    motion is the ODE's, whose contact event guards it)."""
    points = scene.model.quadrature_points
    return jnp.stack(
        [
            closest_approach(drive, rest, 1.0, points) if kind == "length" else rest
            for kind, drive, rest in zip(scene.links, params.drives, params.lengths, strict=True)
        ]
    )


def _validated(params: SceneParams, scene: Scene):
    return eqx.tree_at(lambda p: p.lengths, params, guard(params.lengths, *params.failures(scene)))


def is_swimmer(scene: Scene) -> bool:
    """Whether the scene is the two-sphere swimmer: one ``Rigid()`` and one ``NeoHookean()`` sphere, joined
    by a force or length link (``as_swimmer``)."""
    return scene.size == 2 and set(scene.spheres) == {Rigid(), NeoHookean()}


def as_swimmer(params: SceneParams, scene: Scene) -> tuple[SwimmerParams, SwimmerConfig]:
    """The swimmer a two-sphere scene is (``is_swimmer``): ``(SwimmerParams, SwimmerConfig)`` with the link's
    kind as the actuation, the rigid sphere A and the elastic B (orientation 1 when A is behind, -1 when
    it is in front; A's force density is the tension, or its negative). The scene functions run the
    swimmer's own programs on it, so a two-sphere scene and its swimmer agree bit for bit."""
    if not is_swimmer(scene):
        raise ValueError(f"as_swimmer: the scene is not one rigid and one elastic sphere: {scene.spheres}")
    orientation = 1 if scene.spheres[0] == Rigid() else -1
    # sphere 0 gets +t: A's force density is t when A is sphere 0, -t when it is sphere 1
    forcing = params.drives[0] if orientation == 1 else Negated(params.drives[0])
    config = scene.model.replace(actuation=scene.links[0], orientation=orientation)
    eps = params.eps if params.eps.ndim == 0 else params.eps[0]  # its one elastic sphere's
    return SwimmerParams(eps, params.lengths[0], forcing), config


def scene_methods(scene: Scene) -> tuple[str, ...]:
    """The methods ``scene_mean_velocity`` takes for the scene, cheapest first: the swimmer's four for the
    swimmer's scene (``methods.METHODS``); "quadrature" (exact to the model, no ODE) and "ode" for a scene
    whose links are all length links; "ode" otherwise."""
    return METHODS if is_swimmer(scene) else _engine_methods(scene)


def exact_method(scene: Scene, methods: tuple[str, ...] | None = None) -> str:
    """The cheapest of ``methods`` (default ``scene_methods(scene)``) that is exact for the scene's model,
    the default of the scene functions: "stroke" for the swimmer under a length link (its quadrature
    along the prescribed stroke is the ODE's model), "quadrature" where every length is prescribed, the
    ODE otherwise."""
    methods = scene_methods(scene) if methods is None else methods
    if is_swimmer(scene) and "stroke" in methods:
        return "stroke" if scene.links == ("length",) else "ode"
    return "quadrature" if "quadrature" in methods else "ode"


def _engine_methods(scene: Scene) -> tuple[str, ...]:
    """The scene engine's methods: the quadrature where every length is prescribed, and the ODE."""
    return ("quadrature", "ode") if all(kind == "length" for kind in scene.links) else ("ode",)


@readable
def scene_mean_velocity(params: SceneParams, scene: Scene, method: str | None = None) -> jax.Array:
    """Cycle-mean velocity of the scene's centroid (units of U_ch, along e_z) by ``method`` (one of
    ``scene_methods(scene)``; default ``exact_method(scene)``, the cheapest exact one): the ODE over
    ``scene.model.cycles`` periods, or the quadrature of a scene whose lengths are all prescribed. jit-compiled once per scene, method and shapes; works under
    ``jax.grad`` and ``jax.vmap``. Under force and spring links the lengths may drift (the mean is the
    centroid's). The swimmer's scene runs ``mean_velocity`` itself (``as_swimmer``)."""
    method = exact_method(scene) if method is None else method
    _check(params, scene, "scene_mean_velocity", method, scene_methods(scene))
    if is_swimmer(scene):
        swimmer, config = as_swimmer(params, scene)
        return mean_velocity(swimmer, method, config)
    (ubar,) = _scene_means(params, scene, method, False)
    _warn(params, scene, "scene_mean_velocity")
    return ubar


def elastic_peaks(params: SceneParams, scene: Scene) -> dict[int, float]:
    """Each elastic sphere's peak force density (host values), ``{sphere index: peak}``: its links' peak
    tensions summed (a spring's at its start)."""
    peaks = {}
    for e in scene.elastic:
        peak = 0.0
        for i in (e - 1, e):
            if 0 <= i < len(scene.links):
                drive = params.drives[i]
                if isinstance(drive, Spring):
                    peak += float(np.max(np.abs(drive.stiffness * (params.lengths[i] - drive.rest))))
                else:
                    peak += float(drive.peak())
        peaks[e] = peak
    return peaks


def expansion_size(params: SceneParams, scene: Scene) -> float:
    """The largest ``eps_i |f_i|`` of an elastic sphere (host value), each sphere's eps at its peak force:
    the size of the eps expansion; 0 without an elastic sphere."""
    eps = np.asarray(sphere_eps(params.eps, scene), dtype=np.float64)
    return max((float(eps[e]) * peak for e, peak in elastic_peaks(params, scene).items()), default=0.0)


def _warn(params: SceneParams, scene: Scene, where: str) -> None:
    """Eager calls only, after the result (an error is never preceded by a warning): the eps expansion at
    each elastic sphere's peak force, and the first reflection between the closest neighbours."""
    if not is_concrete(params):
        return
    if scene.elastic:
        warn_expansion(expansion_size(params, scene), 1.0, scene.model.order, where)
    warn_first_reflection(
        np.asarray(_link_closest(params, scene)),
        where,
        "the closest approach of neighbours (length links' strokes)",
    )


def _solve(params: SceneParams, scene: Scene, saveat=None, work: bool = False):
    """The validated ODE's states at ``saveat`` (``None``: the end state only), in units of the period
    (``Y = (centroid, L - L(0))/T``, then with ``work`` the links' work over T)."""
    params = _validated(params, scene)
    period = params.period
    problem = (
        _rhs(params, scene, work),
        jnp.zeros(scene.size + work, dtype=params.eps.dtype),
        lambda state: jnp.min(params.lengths + state[1 : scene.size] * period),
        scene.model,
    )
    ys = final_state(*problem) if saveat is None else _integrate(*problem, saveat)
    return guard(_length_contact(ys, params, scene), *params.failures(scene))


@eqx.filter_jit
def _scene_means(params: SceneParams, scene: Scene, method: str, work: bool):
    """``(Ubar, mean power)`` (``work``) or ``(Ubar,)``: the ODE's ``Y(cycles)/cycles`` (the state is
    scaled by T), or the quadrature."""
    if method == "quadrature":
        return _quadrature(params, scene)[: 1 + work]
    end = _solve(params, scene, work=work) / scene.model.cycles
    return jnp.concatenate([end[:1], end[scene.size :]])


class SceneMeans(eqx.Module):
    """A scene's cycle means: ``velocity`` Ubar of the centroid (units of U_ch, along e_z) and ``power``,
    the mean rate of working of the links, which the fluid dissipates (units of 6 pi mu R0 U_ch^2; the
    elastic and spring energies are periodic over a repeating stroke)."""

    velocity: jax.Array
    power: jax.Array


@readable
def scene_means(params: SceneParams, scene: Scene, method: str | None = None) -> SceneMeans:
    """Ubar and the mean power of the links, in one solve (``method`` as ``scene_mean_velocity``, the
    swimmer's scene by the scene engine: its "ode" and, with a length link, "quadrature"; its velocity
    then equals the swimmer's program to round-off). For a stroke of least power, or a design under a
    power bound."""
    method = exact_method(scene, _engine_methods(scene)) if method is None else method
    _check(params, scene, "scene_means", method, _engine_methods(scene))
    if scene.model.variant == "calibrated" or scene.model.far_field or scene.model.dynamics != "quasi-static":
        raise ValueError(
            "scene_means: the scene engine has no variant 'calibrated', far_field or dynamics 'relaxing'"
        )
    ubar, power = _scene_means(params, scene, method, True)
    _warn(params, scene, "scene_means")
    return SceneMeans(ubar, power)


class SceneTrajectory(eqx.Module):
    """A scene's ODE run: ``ts`` (S,); ``positions`` (S, N) of the spheres (the rearmost starts at 0);
    ``lengths`` (S, N - 1) of the links; ``centroid`` (S,)."""

    ts: jax.Array
    positions: jax.Array
    lengths: jax.Array
    centroid: jax.Array


@readable
def simulate_scene(params: SceneParams, scene: Scene) -> SceneTrajectory:
    """The sphere positions over ``scene.model.cycles`` periods, ``scene.model.saves_per_cycle`` samples
    per period (jit-compiled once per scene and shapes)."""
    _check(params, scene, "simulate_scene")
    if is_swimmer(scene):
        swimmer, config = as_swimmer(params, scene)
        trajectory = _from_swimmer(simulate(swimmer, config), config.orientation, swimmer.L)
    else:
        trajectory = _simulate_scene(params, scene)
    _warn(params, scene, "simulate_scene")
    return trajectory


def _from_swimmer(run, orientation: int, rest) -> SceneTrajectory:
    """The swimmer's ``Trajectory`` as its scene's: the spheres rear first, the rearmost starting at 0."""
    rear, front = (run.z_a, run.z_b) if orientation == 1 else (run.z_b + rest, run.z_a + rest)
    spheres = jnp.stack([rear, front], axis=1)
    return SceneTrajectory(run.ts, spheres, run.separation[:, None], jnp.mean(spheres, axis=1))


@eqx.filter_jit
def _simulate_scene(params: SceneParams, scene: Scene) -> SceneTrajectory:
    config, period = scene.model, params.period
    taus = jnp.linspace(0.0, config.cycles, config.cycles * config.saves_per_cycle + 1)
    ys = _solve(params, scene, diffrax.SaveAt(ts=taus)) * period
    lengths = params.lengths[None, :] + ys[:, 1:]
    offsets = jax.vmap(positions)(lengths)
    # The state holds the centroid's displacement; the rearmost sphere starts at 0.
    centroid = jnp.mean(positions(params.lengths)) + ys[:, 0]
    rear = centroid - jnp.mean(offsets, axis=1)
    return SceneTrajectory(taus * period, rear[:, None] + offsets, lengths, centroid)


__all__ = [
    "LINK_KINDS",
    "Scene",
    "SceneMeans",
    "SceneParams",
    "SceneTrajectory",
    "Spring",
    "arm_stroke",
    "as_swimmer",
    "elastic_peaks",
    "exact_method",
    "expansion_size",
    "is_swimmer",
    "scene_mean_velocity",
    "scene_means",
    "scene_methods",
    "simulate_scene",
    "sphere_eps",
    "velocities",
]
