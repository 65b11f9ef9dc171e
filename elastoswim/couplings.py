"""The first-reflection velocities of the two spheres, exactly: the coupling tables of both variants.

Each sphere's axial velocity is an exact polynomial in eps, f and 1/L, stored as ``Monomials``
``{(n, k, m): c}``, meaning ``sum c eps^n f^k L^m`` with ``f = f_A = -f_B``, built once per configuration
from the stored fields (``axial``: each field and its Laplacian on the axis) and evaluated in the ODE's
hot path as a few dozen multiply-adds. The tables are built with the two forces apart
(``PairMonomials`` in ``f_A`` and ``f_B``) and read at ``f_B = -f_A``; ``pair_monomials`` reads them one
ordered pair at a time. A scene of N spheres (``elastoswim.scene``) builds its pair tables from the
spheres' material records, each sphere with its own eps (``elastoswim.pair_tables``: the same terms, exactly,
where one sphere is rigid; ``tests/test_pair_tables.py``), and reads these in variant "paper" only.

Variant "paper" is the paper's first reflection (section 3), exactly: ``U_A = f_A + F_A[v_B](x_A)`` with
B's field of orders 0, 2, 3 and ``F_A = 1 + (1/6) Lap``; ``U_B = f_B (1 + U_2 eps^2 f_B^2) + F_B[v_A](x_B)``
with A's rigid field and ``F_B = 1 + (1/6 + (31/228) eps^2 f_B^2) Lap`` (the printed coefficient lacks the
``f_B^2`` its shape carries: docs/physics.md section 2). B is not deformed by A's flow.

Variant "consistent" completes the first reflection (coefficients from ``derivation/``): B's own fields
from the corrected solid problem (``U_2 = -37/380``, ``s^(2) = -(37/76) f^2 P2``,
``s^(3) = -(1213/50160) f^3 P3`` with B's centroid as its position); B's Faxen law is that of its P2 shape,
``U = v + (1/6)(1 - delta) Lap v + (delta/2) d_zz v + (delta/20) d_zz Lap v``; and three couplings the paper drops, each
switchable (``SwimmerConfig``): ``deformation`` (B's P2 shape
``delta_2 = s eps f_A (-(15/4)/L^2 + (105/19)/L^4)`` in A's strain: its mobility ``f_B delta_2/5``, its
Faxen law, and its flow at A), ``reflection`` (B's shape from its own flow reflected by A,
``delta_2 += s eps f_B (75/4)/L^5``, and that shape changing B's stresslet in A's strain, seen at A at
1/L^6), ``strain`` (B's O(eps^3) translation ``gamma_3 (eps f_B)^3 E_zz`` in A's strain as a prestressed
deformed body; its frozen-shape part cancels the stresslet of B's odd shape modes at A) and ``sliding``
(B's surface slips at ``eps (df_B/dt)/2 sin(theta) e_theta``: a squirmer moving at ``eps (df_B/dt)/3``
with a potential-dipole field at A). With all of them the swimming speed at fixed L is exact through
``eps/L^6`` and ``eps^3/L^2`` (``tests/test_completion.py``). Every term driven by A's strain carries the
orientation ``s`` (a mirror image swims the other way: ``tests/test_mirror.py``).
"""

from __future__ import annotations

from fractions import Fraction
from functools import cache

import jax.numpy as jnp

from ._poly import Poly
from ._validate import variant_coefficients
from .axial import axial_field, axial_of
from .calibrated import calibrated_corrections
from .constants import (
    AMBIENT_SHAPE2,
    CONSISTENT,
    FAXEN_P2_AXIAL,
    FAXEN_P2_LAPLACIAN,
    FAXEN_P2_QUARTIC,
    FAXEN_SPHERE,
    PAPER,
    REFLECTED_SHAPE2,
    SHAPE_MODES,
    SQUIRMER_TRANSLATION,
    SQUIRMER_VR,
    SQUIRMER_VTH,
    STRAIN_RESPONSE3,
    STRAINED_STRESSLET_P2,
)
from .materials import NeoHookean, Rigid, as_material
from .params import SwimmerConfig

Monomials = dict[tuple[int, int, int], Fraction]
# ``{(n, a, b, m): c}``: ``sum c eps^n f_A^a f_B^b L^m``, the two spheres' forces apart; the swimmer's
# tables (``Monomials``) set ``f_A = f``, ``f_B = -f``, and ``pair_monomials`` reads them as one sphere's
# velocity from its own force and its neighbour's.
PairMonomials = dict[tuple[int, int, int, int], Fraction]
# The names of the spheres the swimmer's pair tables know (``materials.as_material``): A of the swimmer is
# rigid, B elastic; a scene's tables of any materials are ``pair_tables``'.
SPHERE_KINDS = ("rigid", "elastic")
SWIMMER_SPHERES = (Rigid(), NeoHookean())


def add_terms(table: PairMonomials, n: int, powers: tuple[int, int], laurent: Poly, scale) -> None:
    """``table += scale eps^n f_A^a f_B^b laurent(L)`` in place, ``powers = (a, b)`` (``laurent`` a
    polynomial in r = L alone)."""
    a, b = powers
    for m, c in laurent.laurent().items():
        table[(n, a, b, m)] = table.get((n, a, b, m), 0) + scale * c


def merge(a: Monomials, b: Monomials, scale=1) -> Monomials:
    """``scale (a + b)``, zero terms dropped."""
    out = {key: scale * (a.get(key, 0) + b.get(key, 0)) for key in a.keys() | b.keys()}
    return {key: c for key, c in out.items() if c}


def opposite_forces(table: PairMonomials) -> Monomials:
    """The swimmer's ``{(n, k, m): c}``: ``f_A = f``, ``f_B = -f`` in ``table``, zero terms dropped."""
    out: Monomials = {}
    for (n, a, b, m), c in table.items():
        out[(n, a + b, m)] = out.get((n, a + b, m), 0) + (-1) ** b * c
    return {key: c for key, c in out.items() if c}


def far_field(*tables: Monomials) -> tuple[Monomials, ...]:
    """Keep, for each (n, k), only the slowest-decaying power of L over all the tables together
    (so a term of one sphere is never kept while its partner of the same power is dropped)."""
    top: dict[tuple[int, int], int] = {}
    for table in tables:
        for n, k, m in table:
            top[(n, k)] = max(m, top.get((n, k), m))
    return tuple({key: c for key, c in table.items() if key[2] == top[key[:2]]} for table in tables)


def leading(poly: Poly) -> Poly:
    """The slowest-decaying term of a Laurent polynomial in L."""
    laurent = poly.laurent()
    top = max(laurent)
    return Poly.in_r({top: laurent[top]})


def _b_field_at_a(config: SwimmerConfig, faxen) -> PairMonomials:
    """A in B's own field of orders 0, 2, 3 (A sits at C = -s in B's frame), ``F_A = 1 + (1/6) Lap``."""
    on_a: PairMonomials = {}
    for n in (0, 2, 3):
        if n <= config.order:
            field = axial_field(config.variant, n, -config.orientation)
            add_terms(on_a, n, (0, n + 1), field.value, 1)  # f_B^(n+1)
            add_terms(on_a, n, (0, n + 1), field.laplacian, faxen)
    return on_a


def _a_field_at_b(config: SwimmerConfig, faxen):
    """B in A's rigid field (B sits at C = +s in A's frame) with ``1 + (1/6) Lap``; returns the table and
    the axial field for the corrections of each variant."""
    rigid = axial_field(config.variant, 0, config.orientation)
    on_b: PairMonomials = {}
    add_terms(on_b, 0, (1, 0), rigid.value, 1)
    add_terms(on_b, 0, (1, 0), rigid.laplacian, faxen)
    return on_b, rigid


def _paper_couplings(config: SwimmerConfig, faxen):
    on_a = _b_field_at_a(config, faxen)
    on_b, rigid = _a_field_at_b(config, faxen)
    if config.order >= 2 and config.faxen:
        add_terms(on_b, 2, (1, 2), rigid.laplacian, PAPER.faxen_b2)
    return on_a, on_b, {}, {}


def _consistent_couplings(config: SwimmerConfig, faxen):
    s = config.orientation
    on_a = _b_field_at_a(config, faxen)
    on_b, rigid = _a_field_at_b(config, faxen)
    # A's flow along the axis at B: v_z(z_A + s L) = value(L), so E_zz = s value'(L), d_zz v_z = value''(L).
    strain = s * rigid.value.derivative()
    curvature = rigid.value.derivative().derivative()
    # Faxen law of B's P2 shape delta, per delta: (-1/6) Lap v + (1/2) d_zz v + (1/20) d_zz Lap v
    # (faxen.faxen_deformed); on the axis d_zz Lap v_z is the second derivative of Lap v_z along it.
    shape_faxen = (
        FAXEN_P2_LAPLACIAN * rigid.laplacian
        + FAXEN_P2_AXIAL * curvature
        + FAXEN_P2_QUARTIC * rigid.laplacian.derivative().derivative()
        if config.faxen
        else Poly()
    )
    if config.order >= 2:
        delta_self = CONSISTENT.shape[2].legendre().get(2, 0)  # s^(2) = delta_self f_B^2 P2
        add_terms(on_b, 2, (1, 2), shape_faxen, delta_self)
    if config.order >= 1 and config.deformation:
        # B's P2 shape is driven by A's strain E_zz at B, which is odd in the direction from A to B:
        # delta_2 = s eps f_A sum_m c_m L^m, so a mirror image (s, f) -> (-s, -f) keeps B's shape.
        # B's own flow reflected by A strains B too: delta_2 += s eps f_B sum_m c_m L^m.
        shapes = {(1, 0): s * Poly.in_r(AMBIENT_SHAPE2)}  # {powers of (f_A, f_B): delta_2 per eps f}
        if config.reflection:
            shapes[(0, 1)] = s * Poly.in_r(REFLECTED_SHAPE2)
        mode = axial_of(SHAPE_MODES[2].velocity_r, SHAPE_MODES[2].velocity_theta, -s)
        # Relaxing: B's shape follows the relaxed force phi (docs/physics.md section 2.7), not f, so its
        # driving factor (f_A = f, or f_B = -f) leaves the tables, its sign kept: per unit phi.
        relaxing = config.dynamics == "relaxing"
        shape_a, shape_b = ({}, {}) if relaxing else (on_a, on_b)
        for (a, b), delta in shapes.items():
            sign = (1 if a else -1) if relaxing else 1
            a, b = (0, 0) if relaxing else (a, b)
            add_terms(
                shape_b, 1, (a, b + 1), delta, sign * SHAPE_MODES[2].translation
            )  # mobility f_B delta/5
            add_terms(shape_b, 1, (a + 1, b), delta * shape_faxen, sign)  # its Faxen law in A's flow, f_A
            flow = delta * (mode.value + faxen * mode.laplacian)
            add_terms(shape_a, 1, (a, b + 1), flow, sign)  # its flow at A
        if config.reflection:
            # B, held force-free in A's strain, answers with a stresslet whose far field r^2 v_r ->
            # (-5/4 + K_2 delta) E_zz (3 C^2 - 1); the rigid part -5/4 is the pair's second reflection
            # (linear in f: no swimming), the K_2 delta part is B's shape seen at A: v_z = -s v_r at
            # r = L, C^2 = 1. Only its leading power is derived (1/L^6; docs/physics.md section 2.5).
            stresslet = leading(shapes[(1, 0)]) * leading(strain) * Poly.in_r({-2: 2})
            add_terms(shape_a, 1, (1 if relaxing else 2, 0), stresslet, -s * STRAINED_STRESSLET_P2)
    if config.order >= 3 and config.strain:
        # B's O(eps^3) translation in A's strain, U_B += gamma_3 (eps f_B)^3 E_zz: the response of its
        # prestressed, deformed body; B's own O(eps^3) stresslet at A (in ``on_a``) cancels the part of it
        # that is the frozen shape's translation (reciprocity; docs/physics.md section 2.5).
        add_terms(on_b, 3, (1, 3), strain, STRAIN_RESPONSE3)  # f_B^3 E_zz, E_zz per f_A
    relaxed = (shape_a, shape_b) if config.order >= 1 and config.deformation and relaxing else ({}, {})
    return on_a, on_b, *relaxed


def _force_parts(config: SwimmerConfig):
    """``((self_A, couplings_A), (self_B, couplings_B))`` as ``PairMonomials``."""
    if config.variant not in ("paper", "consistent"):
        raise ValueError(f"variant {config.variant!r} has no tables in the two forces apart")
    coefficients = variant_coefficients(config.variant)
    self_a: PairMonomials = {(0, 1, 0, 0): Fraction(1)}
    self_b: PairMonomials = {(0, 0, 1, 0): Fraction(1)}
    if config.order >= 2:
        self_b[(2, 0, 3, 0)] = coefficients.velocity2
    on_a, on_b, _, _ = _couplings(config)
    return (self_a, on_a), (self_b, on_b)


def _couplings(config: SwimmerConfig):
    """``(on_A, on_B, shape_A, shape_B)``: the variant's couplings, and under ``dynamics="relaxing"`` the
    terms of B's O(eps) P2 shape apart, per unit relaxed force (empty otherwise: they are in on_A, on_B)."""
    couplings = _paper_couplings if config.variant == "paper" else _consistent_couplings
    return couplings(config, FAXEN_SPHERE if config.faxen else 0)


def _at_opposite_forces(parts, truncate: bool) -> tuple[Monomials, Monomials]:
    """The swimmer's ``(U_A, U_B)`` from ``((self_A, couplings_A), (self_B, couplings_B))``: each at
    ``f_A = f``, ``f_B = -f``, the couplings (not the self parts) cut to their far field if ``truncate``."""
    (self_a, on_a), (self_b, on_b) = parts
    on_a, on_b = opposite_forces(on_a), opposite_forces(on_b)
    if truncate:
        on_a, on_b = far_field(on_a, on_b)
    return merge(opposite_forces(self_a), on_a), merge(opposite_forces(self_b), on_b)


@cache
def velocity_monomials(config: SwimmerConfig) -> tuple[Monomials, Monomials]:
    """Exact ``(U_A, U_B)`` of the first-reflection model as polynomials in eps, f and 1/L: the tables
    built with the two forces apart (``PairMonomials``) at ``f_A = f``, ``f_B = -f``.

    Self parts: ``U_A = f_A``, ``U_B = f_B (1 + U_2 eps^2 f_B^2)``; then the couplings of the variant
    (module docstring). ``config.far_field`` keeps only the slowest power of 1/L of each coupling monomial.
    Variant "calibrated": the consistent tables plus the fitted float monomials of ``elastoswim.calibrated``.
    """
    if config.variant == "calibrated":
        table_a, table_b = velocity_monomials(config.replace(variant="consistent"))
        fit_a, fit_b = calibrated_corrections(config.orientation)
        return merge(table_a, fit_a), merge(table_b, fit_b)
    return _at_opposite_forces(_force_parts(config), config.far_field)


def _swap(table: PairMonomials) -> PairMonomials:
    """The same terms with the two forces' roles exchanged, ``(n, a, b, m) -> (n, b, a, m)``."""
    return {(n, b, a, m): c for (n, a, b, m), c in table.items()}


def _swimmer_sphere(sphere, where: str):
    """The swimmer's record of ``sphere`` (a name of ``SPHERE_KINDS`` or one of ``SWIMMER_SPHERES``)."""
    try:
        material = as_material(sphere)
    except ValueError:
        material = None
    if material not in SWIMMER_SPHERES:
        raise ValueError(
            f"{where}: the swimmer's tables know {SPHERE_KINDS} (Rigid(), NeoHookean()), got {sphere!r}; "
            "any other material's tables are elastoswim.pair_tables'"
        )
    return material


@cache
def pair_monomials(config: SwimmerConfig, receiver, source, side: int):
    """``(forces, rates)``: the velocity a sphere ``receiver`` ("rigid" or "elastic", or the records
    ``Rigid()``, ``NeoHookean()``) gets from a sphere ``source`` on the first reflection,
    ``side = sign(z_receiver - z_source)``, as ``PairMonomials`` ``{(n, a, b, m): c}`` in (the receiver's,
    the source's) force, or in their rates (sliding), and the centre distance d: the swimmer's couplings
    read for one ordered pair (n the power of its elastic sphere's eps). Two elastic spheres are not the
    swimmer's (``ValueError``): their tables, each sphere with its own eps, are ``pair_tables``'."""
    receiver = _swimmer_sphere(receiver, "pair_monomials")
    source = _swimmer_sphere(source, "pair_monomials")
    if side not in (1, -1):
        raise ValueError(f"pair_monomials: side +1 or -1, got {side!r}")
    if receiver.deformable and source.deformable:
        raise ValueError(
            "pair_monomials: the swimmer has one elastic sphere; two elastic spheres' tables (an eps each) "
            "are elastoswim.pair_tables.pair_monomials"
        )
    if not source.deformable:  # as B in A's flow (B at +s from A); a rigid B keeps the order-0 coupling only
        part, swap, model = 1, True, config.replace(orientation=side)
        if not receiver.deformable:
            model = model.replace(order=0)
    else:  # as A in B's flow, A at -s from B
        part, swap, model = 0, False, config.replace(orientation=-side)
    (_, forces), (_, rates) = _force_parts(model)[part], _rate_parts(model)[part]
    if swap:  # (f_B, f_A) -> (receiver, source)
        forces, rates = (_swap(t) for t in (forces, rates))
    return forces, rates


@cache
def self_monomials(config: SwimmerConfig, kind):
    """``(forces, rates)``: an isolated sphere's velocity as ``PairMonomials`` in its own force (power a);
    ``kind`` as in ``pair_monomials``."""
    if not _swimmer_sphere(kind, "self_monomials").deformable:
        return {(0, 1, 0, 0): Fraction(1)}, {}
    (forces, _), (rates, _) = _force_parts(config)[1], _rate_parts(config)[1]
    return _swap(forces), _swap(rates)


def velocity_degree(config: SwimmerConfig) -> int:
    """The highest power of f in the velocity tables: ``order + 1`` (4 at order 3), 6 for "calibrated"."""
    return max(k for table in velocity_monomials(config) for (_, k, _) in table)


def swimming_coefficients(config: SwimmerConfig, n: int) -> dict[int, Fraction]:
    """``{m: c}``: the model's ``c_n(L) = sum_m c L^m``, the coefficient of ``s^n`` in the midpoint velocity's
    odd part ``M_odd(s)``, ``U_even(f) = f M_odd(eps f)`` at fixed L (orientation +1; n odd).
    docs/physics.md section 2.5 gives the full solution's."""
    table_a, table_b = velocity_monomials(config.replace(orientation=1))
    keys = {key for key in table_a.keys() | table_b.keys() if key[:2] == (n, n + 1)}
    return {key[2]: (table_a.get(key, 0) + table_b.get(key, 0)) / 2 for key in sorted(keys)}


def laurent_sum(coefficients, L):
    """``sum_m c_m L^m`` of ``{m: c_m}`` (``swimming_coefficients``, ``constants.SWIM_C1``); L any array."""
    return sum(float(c) * L**m for m, c in coefficients.items())


def _rate_parts(config: SwimmerConfig):
    """``((self_A, couplings_A), (self_B, couplings_B))`` of the sliding terms, ``PairMonomials`` in the
    rates ``df_A/dt``, ``df_B/dt`` (each term linear in one of them)."""
    if config.variant == "paper" or not config.sliding or config.order < 1:
        return ({}, {}), ({}, {})
    b1 = CONSISTENT.solid[1][1].at_r(1).terms.get((0, 0), 0)  # u_theta^(1)/sin at r = 1: 1/2
    squirmer = axial_of(SQUIRMER_VR, SQUIRMER_VTH, -config.orientation)
    on_a: PairMonomials = {}
    add_terms(on_a, 1, (0, 1), squirmer.value, b1)  # B's squirming flow at A, driven by df_B/dt
    add_terms(on_a, 1, (0, 1), squirmer.laplacian, b1 * (FAXEN_SPHERE if config.faxen else 0))
    return ({}, on_a), ({(1, 0, 1, 0): b1 * SQUIRMER_TRANSLATION}, {})


@cache
def rate_monomials(config: SwimmerConfig) -> tuple[Monomials, Monomials]:
    """The sliding-surface terms ``(U_A, U_B)`` as monomials ``{(n, 1, m): c}`` in ``df/dt`` instead of f.

    Empty unless variant "consistent" with ``sliding``: B1 = eps (df_B/dt) u_theta^(1)/sin on r = 1.
    """
    if config.variant == "calibrated":
        return rate_monomials(config.replace(variant="consistent"))
    return _at_opposite_forces(_rate_parts(config), config.far_field)


@cache
def shape_monomials(config: SwimmerConfig) -> tuple[Monomials, Monomials]:
    """Under ``dynamics="relaxing"``: the terms of ``(U_A, U_B)`` that B's O(eps) P2 shape carries, as
    monomials ``{(n, k, m): c}`` per unit of the relaxed force phi (the velocity is
    ``sum c eps^n f^k L^m phi``); empty when quasi-static (they are in ``velocity_monomials``, with phi = f)."""
    if config.variant == "calibrated":
        return shape_monomials(config.replace(variant="consistent"))
    if config.variant not in ("paper", "consistent"):
        raise ValueError(f"variant {config.variant!r} has no tables in the two forces apart")
    _, _, shape_a, shape_b = _couplings(config)
    return _at_opposite_forces((({}, shape_a), ({}, shape_b)), config.far_field)


def sliding_shift_monomials(config: SwimmerConfig) -> Monomials:
    """Force actuation: the separation's O(eps) displacement by the sliding surface,
    ``s int (U_B - U_A)_sliding dt``, as monomials ``{(1, 1, m): c}`` in ``f(t) - f(0)`` at fixed L (the
    sliding terms are linear in df/dt). It survives the small-stroke limit (O(eps), in phase with f),
    and through the pair mobility's slope ``g'(L)`` it drifts L at O(eps/L^2)."""
    return part_monomials(config, "stroke")[1]


def evaluate_monomials(table: Monomials, f, separation, eps, powers: SharedPowers | None = None):
    """``sum c eps^n f^k L^m`` (arrays broadcast), as ``f^(k - n) (eps f)^n P(L)``: every velocity term has
    ``k >= n`` (it is f times a function of eps f), so eps = 0 with a large f gives no 0 * inf. The terms
    are grouped by their powers of f and eps f, each group's polynomial in 1/L (and L) by Horner's rule
    and the powers shared (``powers``: those of f, eps f and 1/L another table already traced): a few
    scalar operations per group instead of several per term, which keeps the traced programs (and so
    their compile times) small, and runs faster on the CPU than the same terms as small arrays."""
    shape = jnp.broadcast_shapes(jnp.shape(f), jnp.shape(separation), jnp.shape(eps))
    groups: dict[tuple[int, int], dict[int, Fraction]] = {}
    for (n, k, m), c in table.items():
        if c:
            groups.setdefault((k - n, n), {})[m] = c
    if not groups:
        return jnp.zeros(shape, dtype=jnp.result_type(f, separation, eps, float))
    powers = SharedPowers(f, separation, eps) if powers is None else powers
    terms = [
        powers.of_f[a] * powers.of_s[b] * _laurent(terms, separation, powers)
        for (a, b), terms in sorted(groups.items())
    ]
    value = sum(terms[1:], terms[0])
    return value if jnp.shape(value) == shape else jnp.broadcast_to(value, shape)


class SharedPowers:
    """The powers of f, eps f and 1/L, each traced once and shared by the tables evaluated at them."""

    def __init__(self, f, separation, eps):
        self.of_f, self.of_s = _Powers(f), _Powers(eps * f)
        self.separation = separation
        self._inverse = None

    @property
    def inverse(self):
        if self._inverse is None:
            self._inverse = 1 / self.separation
        return self._inverse


class _Powers:
    """``x^k`` by repeated products, each power traced once and shared (derivatives at x = 0 stay finite)."""

    def __init__(self, x):
        self.values = [jnp.ones_like(x), x]

    def __getitem__(self, k: int):
        while len(self.values) <= k:
            self.values.append(self.values[-1] * self.values[1])
        return self.values[k]


def _horner(coefficients: list[float], x):
    """``sum_j coefficients[j] x^j`` by Horner's rule."""
    value = coefficients[-1]
    for c in reversed(coefficients[:-1]):
        value = value * x + c
    return value


def _laurent(terms: dict[int, Fraction], separation, powers: SharedPowers):
    """``sum_m c_m L^m``: the negative powers by Horner in 1/L, the others in L."""
    low, high = min(min(terms), 0), max(max(terms), 0)
    below = [float(terms.get(-j, 0)) for j in range(1, -low + 1)]  # 1/L, 1/L^2, ...
    above = [float(terms.get(j, 0)) for j in range(high + 1)]  # 1, L, L^2, ...
    value = _horner(above, separation) if high else above[0]
    if below:
        value = value + powers.inverse * _horner(below, powers.inverse)
    return value


# The parts of the swimmer's velocity a program can ask for, each a combination (of U_A, of U_B), and
# the stroke's times the orientation s.
VELOCITY_PARTS = {"A": (1, 0), "B": (0, 1), "midpoint": (Fraction(1, 2), Fraction(1, 2)), "stroke": (-1, 1)}


@cache
def part_monomials(config: SwimmerConfig, part: str) -> tuple[Monomials, Monomials]:
    """``(forces, rates)``: the tables of one of ``VELOCITY_PARTS``, in f and in df/dt."""
    return tuple(
        _part(tables, config, part) for tables in (velocity_monomials(config), rate_monomials(config))
    )


@cache
def shape_part_monomials(config: SwimmerConfig, part: str) -> Monomials:
    """The relaxed shape's table of one of ``VELOCITY_PARTS`` (``shape_monomials``), per unit phi."""
    return _part(shape_monomials(config), config, part)


def _part(tables: tuple[Monomials, Monomials], config: SwimmerConfig, part: str) -> Monomials:
    a, b = VELOCITY_PARTS[part]
    scale = config.orientation if part == "stroke" else 1
    table_a, table_b = tables
    return merge(merge(table_a, {}, scale * a), merge(table_b, {}, scale * b))


def velocity_parts(f, separation, eps, config: SwimmerConfig, parts: tuple[str, ...], rate=None, shape=None):
    """``(..., len(parts))``: the swimmer's velocities named in ``parts`` (``VELOCITY_PARTS``: "A", "B",
    "midpoint" ``(U_A + U_B)/2``, "stroke" ``s (U_B - U_A)``), for force density ``f = f_A = -f_B`` and its
    time derivative ``rate`` (None: zero; it only matters with sliding in variant "consistent") at
    separation L; under ``dynamics="relaxing"``, ``shape`` is the relaxed force phi that B's P2 shape
    follows (None: f, the quasi-static limit). A program evaluates only the parts it uses, each from one
    table, the powers shared."""
    powers = SharedPowers(f, separation, eps)
    rate_powers = None if rate is None else SharedPowers(rate, separation, eps)
    values = []
    for part in parts:
        forces, rates = part_monomials(config, part)
        value = evaluate_monomials(forces, f, separation, eps, powers)
        if rate is not None and rates:
            value = value + evaluate_monomials(rates, rate, separation, eps, rate_powers)
        if config.dynamics == "relaxing" and (shapes := shape_part_monomials(config, part)):
            phi = f if shape is None else shape
            value = value + phi * evaluate_monomials(shapes, f, separation, eps, powers)
        values.append(value)
    return jnp.stack(values, axis=-1)


def sphere_velocities(f, separation, eps, config: SwimmerConfig, rate=None):
    """Axial velocities ``(U_A, U_B)`` (units of U_ch) for force density ``f = f_A = -f_B`` and its time
    derivative ``rate`` at separation L (arrays, broadcast; ``rate`` only matters with sliding in variant
    "consistent"; None: zero)."""
    u = velocity_parts(f, separation, eps, config, ("A", "B"), rate)
    return u[..., 0], u[..., 1]
