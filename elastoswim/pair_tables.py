"""The first-reflection tables of two spheres, each a material record with its own eps, exactly.

Unit spheres A and B on the z axis, ``z_B = z_A + s L``, axial force densities ``(9/2) eps_X f_X`` per
volume (``f_X`` the isolated rigid velocity), each sphere a ``materials.Material``. A table is
``{(nA, nB, a, b, m): c}``, meaning ``sum c eps_A^nA eps_B^nB f_A^a f_B^b L^m``; a rate table the same with
``a, b`` the powers of ``df_A/dt``, ``df_B/dt``. The derivation (derivation/two_elastic.py, its docstring
the full account) builds every term from the two records and the axial data of the source's flows at the
receiver (``v_z``, ``Lap v_z`` and their derivatives on the axis, exact Laurent polynomials:
``elastoswim.axial``). With a rigid A (or eps_A = 0) the tables are the consistent swimmer's
(``couplings.velocity_monomials``) term by term, for every switch of ``SwimmerConfig``
(``tests/test_pair_tables.py``).

Sphere X's velocity from source Y (``c = sign(z_X - z_Y)``): Y's flows at X are its rigid flow (``f_Y``),
its own fields of orders 2 and 3 (``eps_Y^n f_Y^(n+1)``), the P2-mode flow of its interaction shape
``delta_Y`` (``f_Y delta_Y``), its squirmer (``eps_Y df_Y/dt``) and, at leading power, its stresslet in X's
strain changed by ``delta_Y``. X answers with

1. its own velocity, ``f_X (1 + sum mu_n (eps_X f_X)^n) + (2/3) B1_X`` (``own_tables``);
2. Faxen's law ``v + (1/6) Lap v`` in each of Y's flows (switch ``faxen``: ``v`` alone);
3. its interaction shape ``delta_X``: the deformation law in Y's flows, iterated until the order in eps
   closes, plus, at leading power, its own flow reflected by Y (``reflection``); it moves X by
   ``f_X delta_X / 5``, enters X's Faxen law and makes X's P2-mode flow and stresslet, which act on Y
   (``deformation``);
4. the Faxen law of its shape ``delta_X + delta_self`` in Y's flows (``faxen``);
5. ``gamma_n (eps_X f_X)^n E`` in Y's strain (``strain``);

and the sliding terms in the rates (``sliding``). Under ``dynamics="relaxing"`` the interaction shapes are
left out (they follow the relaxed force, and ``couplings.shape_monomials`` carries them for the swimmer),
as in ``couplings.pair_monomials``. The truncation is ``nA + nB <= order``.

A scene (``elastoswim.scene``) reads the tables one ordered pair at a time: ``pair_monomials(receiver,
source, side, config)`` gives the receiver's velocity from the source as ``{(nR, nS, a, b, m): c}`` in
(the receiver's, the source's) eps and force, ``self_monomials(material, config)`` an isolated sphere's.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction as Fr
from functools import cache

from . import constants as K
from ._poly import Poly
from .axial import axial_of
from .materials import Material, NeoHookean, Rigid
from .params import SwimmerConfig

Key = tuple[int, int, int, int, int]  # (nA, nB, a, b, m)
Table = dict[Key, Fr]


# ----------------------------------------------------------------------------- series in (eps, f, L)


def _add(*tables: Table) -> Table:
    out: Table = {}
    for table in tables:
        for key, c in table.items():
            out[key] = out.get(key, 0) + c
    return {key: c for key, c in out.items() if c}


def _mul(order: int, *tables: Table) -> Table:
    """The product, truncated at ``nA + nB <= order``."""
    out: Table = {(0, 0, 0, 0, 0): Fr(1)}
    for table in tables:
        step: Table = {}
        for k1, c1 in out.items():
            for k2, c2 in table.items():
                key = tuple(i + j for i, j in zip(k1, k2, strict=True))
                if key[0] + key[1] <= order:
                    step[key] = step.get(key, 0) + c1 * c2
        out = {key: c for key, c in step.items() if c}
    return out


def _scale(table: Table, c) -> Table:
    return {key: c * v for key, v in table.items() if c * v}


def _mono(sphere: int, eps: int = 0, force: int = 0, c=1) -> Table:
    """``c eps_X^eps f_X^force`` for sphere index X (0 = A, 1 = B); empty if c = 0."""
    key = [0, 0, 0, 0, 0]
    key[sphere] += eps
    key[2 + sphere] += force
    return {tuple(key): Fr(c)} if c else {}


def _in_l(poly: Poly) -> Table:
    """A Laurent polynomial in r = L as a table."""
    return {(0, 0, 0, 0, m): c for m, c in poly.laurent().items() if c}


def leading(table: Table) -> Table:
    """The slowest power of L of each (eps, f) monomial."""
    top: dict[tuple, int] = {}
    for key in table:
        top[key[:4]] = max(key[4], top.get(key[:4], key[4]))
    return {key: c for key, c in table.items() if key[4] == top[key[:4]]}


@dataclass(frozen=True)
class Jet:
    """Axial data of a flow at the receiver, each a table: ``v_z``, ``d_z v_z``, ``d_zz v_z``, ``Lap v_z``,
    ``d_z Lap v_z``, ``d_zz Lap v_z``."""

    value: Table
    dz: Table
    dzz: Table
    lap: Table
    dz_lap: Table
    dzz_lap: Table


def jet(coefficient: Table, radial: Poly, polar: Poly, side: int, order: int) -> Jet:
    """The flow ``coefficient x (radial, polar/sin)`` of a sphere at the origin, at ``z = side L``: on the
    axis ``d/dz = side d/dL``."""
    axial = axial_of(radial, polar, side)
    v, lap = axial.value, axial.laplacian
    parts = (v, side * v.derivative(), v.derivative().derivative())
    parts += (lap, side * lap.derivative(), lap.derivative().derivative())
    return Jet(*(_mul(order, coefficient, _in_l(p)) for p in parts))


# ----------------------------------------------------------------------------- the tables


_RIGID, _NEO_HOOKEAN = Rigid(), NeoHookean()
_CONSISTENT = SwimmerConfig(variant="consistent")


@dataclass(frozen=True)
class Pair:
    """Two spheres (``a`` behind ``b`` for ``orientation`` +1: ``z_B = z_A + s L``), the model whose order
    in eps (``nA + nB``) and couplings (its switches) the tables keep (variant "consistent"; under
    ``dynamics="relaxing"`` without the interaction shapes, as ``couplings.pair_monomials``), and whether
    to add the terms the one-elastic model omits (``completed``: derivation/two_elastic.py)."""

    a: Material = _RIGID
    b: Material = _NEO_HOOKEAN
    orientation: int = 1
    completed: bool = False
    config: SwimmerConfig = _CONSISTENT

    def __post_init__(self):
        if self.config.variant != "consistent":
            raise ValueError(
                f"pair tables from material records are variant 'consistent'; got {self.config.variant!r} "
                "(variants 'paper' and 'calibrated' are the two-sphere swimmer's: couplings.velocity_monomials)"
            )

    @property
    def order(self) -> int:
        return self.config.order

    @property
    def deformation(self) -> bool:
        """The interaction shapes, quasi-static only (a relaxing B's are the relaxation's tables)."""
        return self.config.deformation and self.config.dynamics == "quasi-static"

    @property
    def faxen(self) -> bool:
        return self.config.faxen

    @property
    def reflection(self) -> bool:
        return self.config.reflection

    @property
    def strain(self) -> bool:
        return self.config.strain

    @property
    def sliding(self) -> bool:
        return self.config.sliding

    def record(self, x: int) -> Material:
        return (self.a, self.b)[x]

    def side(self, x: int) -> int:
        """``sign(z_X - z_other)``."""
        return self.orientation if x == 1 else -self.orientation

    @property
    def faxen_sphere(self) -> Fr:
        return K.FAXEN_SPHERE if self.faxen else Fr(0)


def _own_flows(pair: Pair, y: int, delta: Table):
    """Y's force flows: ``[(name, coefficient, v_r, v_theta/sin)]``."""
    rec, order = pair.record(y), pair.order
    flows = [("rigid", _mono(y, 0, 1), K.RIGID_VR, K.RIGID_VTH)]
    for n in (2, 3):
        if n <= order and rec.shape(n):
            radial = sum((a * K.SHAPE_MODES[l].velocity_r for l, a in rec.shape(n).items()), Poly())
            polar = sum((a * K.SHAPE_MODES[l].velocity_theta for l, a in rec.shape(n).items()), Poly())
            flows.append((f"order {n}", _mono(y, n, n + 1), radial, polar))
    if delta:
        mode = K.SHAPE_MODES[2]
        flows.append(("P2 mode", _mul(order, _mono(y, 0, 1), delta), mode.velocity_r, mode.velocity_theta))
    return flows


def _jets(pair: Pair, x: int, deltas) -> dict[str, Jet]:
    """Y's force flows at X, by name."""
    y = 1 - x
    return {
        name: jet(c, radial, polar, pair.side(x), pair.order)
        for name, c, radial, polar in _own_flows(pair, y, deltas[y])
    }


def _deformation(pair: Pair, x: int, jets: dict[str, Jet]) -> Table:
    """X's P2 shape from Y's flows (``deformation_law``) plus its own flow reflected by Y (leading)."""
    rec, order = pair.record(x), pair.order
    eps = _mono(x, 1)
    delta: Table = {}
    for j in jets.values():
        law = _add(_scale(j.dz, rec.strain_shape), _scale(j.dz_lap, rec.cubic_shape))
        delta = _add(delta, _mul(order, eps, law))
    if rec.strain_shape and pair.reflection:
        delta = _add(delta, reflected_shape(pair, x))
    return delta


def _strain_of_rigid(pair: Pair, x: int) -> Table:
    """``E_zz`` of Y's rigid flow at X (per f_Y: the table carries it)."""
    return jet(_mono(1 - x, 0, 1), K.RIGID_VR, K.RIGID_VTH, pair.side(x), pair.order).dz


def reflected_shape(pair: Pair, x: int) -> Table:
    """X's own rigid flow strains Y, whose stresslet ``K_0 E`` strains X back: ``-4 K_0 E / L^3``, leading
    (``REFLECTED_SHAPE2`` for an elastic B behind a rigid A)."""
    y = 1 - x
    K0 = pair.record(y).stresslet[0]
    strain = leading(_strain_of_rigid(pair, y))  # X's strain at Y, per f_X
    back = _mul(pair.order, strain, {(0, 0, 0, 0, -3): -4 * K0})
    return _mul(pair.order, _mono(x, 1), _scale(back, pair.record(x).strain_shape))


def shapes(pair: Pair) -> tuple[Table, Table]:
    """Both spheres' interaction shapes ``delta_2``, each driven by the other's flows including the
    other's P2-mode flow: iterated until the truncation in eps closes (none without ``deformation``)."""
    deltas: tuple[Table, Table] = ({}, {})
    if not pair.deformation:
        return deltas
    for _ in range(pair.order + 2):
        new = tuple(_deformation(pair, x, _jets(pair, x, deltas)) for x in (0, 1))
        if new == deltas:
            break
        deltas = new
    return deltas


def own_tables(pair: Pair, x: int) -> tuple[Table, Table]:
    """``(forces, rates)``: X alone, its mobility series and its sliding surface (a squirmer moving at
    ``(2/3) B1``, ``B1 = sliding eps_X df_X/dt``)."""
    rec, order = pair.record(x), pair.order
    forces = _add(_mono(x, 0, 1), *(_mono(x, n, n + 1, mu) for n, mu in rec.mobility if n <= order))
    rates = _mono(x, 1, 1, K.SQUIRMER_TRANSLATION * rec.sliding) if pair.sliding and order >= 1 else {}
    return forces, rates


def coupling_tables(pair: Pair, x: int, deltas=None) -> tuple[Table, Table]:
    """``(forces, rates)``: X's velocity from the other sphere's flows (terms 2-5 of the module docstring,
    and the rates), without X's own velocity; ``deltas`` the pair's ``shapes`` (computed if None)."""
    order = pair.order
    deltas = shapes(pair) if deltas is None else deltas
    y, rec, other = 1 - x, pair.record(x), pair.record(1 - x)
    jets = _jets(pair, x, deltas)
    u: Table = {}
    for j in jets.values():  # 2. Faxen's law
        u = _add(u, j.value, _scale(j.lap, pair.faxen_sphere))
    if pair.faxen:  # 4. the Faxen law of X's P2 shape
        delta_self = {}
        if order >= 2 and rec.shape(2).get(2):
            delta_self = _mono(x, 2, 2, rec.shape(2)[2])
        shape = _add(deltas[x], delta_self)
        lap_c, axial_c, quartic_c = rec.shape_faxen
        for j in jets.values():
            law = _add(_scale(j.lap, lap_c), _scale(j.dzz, axial_c), _scale(j.dzz_lap, quartic_c))
            u = _add(u, _mul(order, shape, law))
    u = _add(u, _mul(order, _mono(x, 0, 1), _scale(deltas[x], K.SHAPE_MODES[2].translation)))  # 3.
    if pair.strain:  # 5.
        for n, gamma in rec.strain_response:
            for j in jets.values():
                u = _add(u, _mul(order, _mono(x, n, n, gamma), j.dz))
    if pair.deformation and pair.reflection:
        # Y's stresslet in X's strain, changed by Y's P2 shape from X's rigid flow (leading powers only).
        strain_at_y = leading(_strain_of_rigid(pair, y))
        shape_y = leading(deformation_by_rigid(pair, y))
        seen = _mul(order, shape_y, strain_at_y, {(0, 0, 0, 0, -2): 2 * pair.side(x) * other.stresslet[1]})
        u = _add(u, seen)
    return u, _coupling_rates(pair, x)


def velocity_tables(pair: Pair) -> tuple[tuple[Table, Table], tuple[Table, Table]]:
    """``((U_A, U_B), (rates_A, rates_B))``: every term of the module docstring."""
    deltas = shapes(pair)
    velocities, rates = [], []
    for x in (0, 1):
        (own, own_rates), (u, r) = own_tables(pair, x), coupling_tables(pair, x, deltas)
        velocities.append(_add(own, u))
        rates.append(_add(own_rates, r))
    return (velocities[0], velocities[1]), (rates[0], rates[1])


def deformation_by_rigid(pair: Pair, x: int) -> Table:
    """X's P2 shape from Y's rigid flow alone (``AMBIENT_SHAPE2`` for an elastic B behind a rigid A)."""
    rec = pair.record(x)
    j = jet(_mono(1 - x, 0, 1), K.RIGID_VR, K.RIGID_VTH, pair.side(x), pair.order)
    law = _add(_scale(j.dz, rec.strain_shape), _scale(j.dz_lap, rec.cubic_shape))
    return _mul(pair.order, _mono(x, 1), law)


def _coupling_rates(pair: Pair, x: int) -> Table:
    """X's velocity linear in the rates from the other sphere (keys with the powers of ``df_A/dt``,
    ``df_B/dt``), O(eps): Y's squirmer at X, and with ``completed`` the two terms of the derivation."""
    y, rec, other, order = 1 - x, pair.record(x), pair.record(1 - x), pair.order
    if order < 1 or not pair.sliding:
        return {}
    translation = K.SQUIRMER_TRANSLATION
    squirmer = jet(_mono(y, 1, 1, other.sliding), K.SQUIRMER_VR, K.SQUIRMER_VTH, pair.side(x), order)
    out = _add(squirmer.value, _scale(squirmer.lap, pair.faxen_sphere))  # Y's squirmer at X
    if pair.completed:
        # X's surface slides in Y's flow curvature: a squirmer of B1 = curvature_sliding eps d(Lap v_z)/dt.
        curvature = jet(_mono(y, 0, 1), K.RIGID_VR, K.RIGID_VTH, pair.side(x), order).lap
        out = _add(out, _mul(order, _mono(x, 1, 0, translation * rec.curvature_sliding), curvature))
        # Y's P2 shape from X's strain changes in time: its surface moves at d(delta_Y)/dt (-x/2, -y/2, z),
        # whose far field is -K_0 d(delta_Y)/dt (3 C^2 - 1)/r^2; at X v_z = -2 K_0 side d(delta_Y)/dt / L^2.
        breathing = leading(deformation_by_rigid(pair, y))
        out = _add(out, _mul(order, breathing, {(0, 0, 0, 0, -2): -2 * other.stresslet[0] * pair.side(x)}))
    return out


# ----------------------------------------------------------------------------- one ordered pair of a scene


def _receiver_first(table: Table) -> Table:
    """B's table, keyed ``(nA, nB, a, b, m)``, as the receiver's ``(nB, nA, b, a, m)``."""
    return {(nB, nA, b, a, m): c for (nA, nB, a, b, m), c in table.items()}


@cache
def pair_monomials(receiver: Material, source: Material, side: int, config: SwimmerConfig):
    """``(forces, rates)``: the velocity a sphere of material ``receiver`` gets from one of material
    ``source`` on the first reflection, ``side = sign(z_receiver - z_source)``, as tables
    ``{(nR, nS, a, b, m): c}`` in (the receiver's, the source's) eps and force (or rate), and the centre
    distance; the couplings alone (``self_monomials`` is the isolated part). Variant "consistent" with
    ``config``'s order and switches (its orientation is the side's). The dicts are cached: do not mutate."""
    if not (isinstance(receiver, Material) and isinstance(source, Material)) or side not in (1, -1):
        raise ValueError(
            f"pair_monomials: two Material records and side +1 or -1, got {receiver!r}, {source!r}, {side!r}"
        )
    pair = Pair(source, receiver, orientation=side, config=config)  # the receiver is B
    forces, rates = coupling_tables(pair, 1)
    return _receiver_first(forces), _receiver_first(rates)


@cache
def self_monomials(material: Material, config: SwimmerConfig):
    """``(forces, rates)``: an isolated sphere's velocity as tables ``{(n, 0, a, 0, 0): c}`` in its own eps
    and force (or rate)."""
    if not isinstance(material, Material):
        raise ValueError(f"self_monomials: a Material record, got {material!r}")
    forces, rates = own_tables(Pair(Rigid(), material, config=config), 1)
    return _receiver_first(forces), _receiver_first(rates)


__all__ = [
    "Jet",
    "Key",
    "Pair",
    "Table",
    "coupling_tables",
    "deformation_by_rigid",
    "jet",
    "leading",
    "own_tables",
    "pair_monomials",
    "reflected_shape",
    "self_monomials",
    "shapes",
    "velocity_tables",
]
