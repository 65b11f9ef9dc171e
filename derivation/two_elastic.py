"""Two deformable spheres: the first-reflection coupling of two neo-Hookean spheres, each with its own eps.

Run ``python derivation/two_elastic.py`` (a few seconds; ``--derive`` adds the sympy derivation of the
records' laws, about a minute). Notation of ``docs/physics.md``: unit spheres A and B on the z axis,
``z_B = z_A + s L``, axial force densities ``(9/2) eps_X f_X`` per volume (``f_X`` the isolated rigid
velocity), ``eps_X = eta_f U_ch / (G_X R0)`` each sphere's viscous/elastic stress ratio. The tables are
``{(nA, nB, a, b, m): c}``, meaning ``sum c eps_A^nA eps_B^nB f_A^a f_B^b L^m``; the rate tables the same
with ``a, b`` the powers of ``df_A/dt``, ``df_B/dt``.

## The problem

Today's consistent model (docs/physics.md sections 2.2, 2.5) couples a rigid A to an elastic B. With both
elastic, every term of that model exists for each ordered pair (receiver X, source Y), and new terms
appear where an elastic receiver meets an elastic source's fields. Each term is built from two *sphere
records* (``SphereRecord``: what one material must carry) and the axial data of the source's flows at the
receiver (``v_z``, ``Lap v_z`` on the axis, exact Laurent polynomials: ``elastoswim.axial``).

## The record of one sphere

- ``mobility``: ``U = f (1 + sum mu_n (eps f)^n)``, ``mu_2 = -37/380`` (docs/physics.md section 1.2).
- ``shapes``: its isolated shape ``s^(n)`` per ``(eps f)^n``; the fluid field of order n is
  ``sum a_l SHAPE_MODES[l]`` per ``eps^n f^(n+1)`` (``-37/76 P2``, ``-1213/50160 P3``), and the P2 part of
  ``s^(2)`` enters its own Faxen law.
- ``strain_shape``, ``cubic_shape``: **its P2 shape in any ambient flow regular at its centre,
  exactly**, ``delta_2 = eps [(5/2) dv_z/dz + (15/76) d(Lap v_z)/dz]`` (derived: ``deformation_law``). The
  O(eps) solid is linear and spherical, so surface harmonics decouple; the l = 2 content of a regular
  axisymmetric Stokes flow is the pure strain (degree 1) and the non-harmonic cubic (degree 3; Lamb's
  flow of the pressure ``r^2 P2``) only, and the quintic and higher drive l >= 4. Applied to A's rigid flow
  it gives the stored ``AMBIENT_SHAPE2`` exactly, ``-(15/4)/L^2 + (105/19)/L^4`` and nothing more.
- ``shape_faxen``: the Faxen law of ``r = 1 + delta P2``, per delta, on ``(Lap v_z, d_zz v_z,
  d_zz Lap v_z)``: ``(-1/6, 1/2, 1/20)`` (derived: ``shape_faxen_law``; ``faxen.faxen_deformed``). The
  l = 3 content of a flow is the quadratic potential flow and Lamb's quartic flow of ``r^3 P3``: a law of
  the first two terms alone is exact on the quadratic flows only (the package's law lacked the third until
  this derivation found it; ``tests/test_faxen.py`` checks it against the prolate spheroid's exact law).
- ``stresslet``: ``(K_0, K_2)``, the far field ``r^2 v_r -> (K_0 + K_2 delta) E (3 C^2 - 1)`` of the
  body held force-free in a pure strain: ``(-5/4, -15/28)``.
- ``strain_response``: ``U += gamma_n (eps f)^n E``, ``gamma_3 = 192019/277970`` (the O(eps) part is the
  mobility of ``delta_2``, not listed).
- ``sliding``: the O(eps) tangential surface displacement per eps f, ``1/2 sin(theta) e_theta`` (a
  squirmer with ``B1 = eps (df/dt)/2``, moving at ``(2/3) B1``).
- ``curvature_sliding``: the same displacement in an ambient flow's curvature: ``u_theta/sin =
  -(1/6) eps Lap v_z`` on the surface (derived: ``deformation_law``), a squirmer when the curvature changes.

A rigid sphere's record is the zero of every material entry (``RIGID``); the fluid's entries
(``shape_faxen``, ``stresslet``) are the same for both.

## The terms, receiver X from source Y (``c = sign(z_X - z_Y)``)

Y's flows at X: its rigid flow (``f_Y``), its own fields of orders 2 and 3 (``eps_Y^n f_Y^(n+1)``), the
P2-mode flow of its interaction shape ``delta_Y`` (``f_Y delta_Y``), its squirmer (``eps_Y df_Y/dt``) and,
at leading power, its stresslet in X's strain changed by ``delta_Y`` (``c 2 K_2 delta_Y E / L^2``). X
answers with:

1. its own velocity, ``f_X (1 + sum mu_n (eps_X f_X)^n) + (2/3) B1_X``;
2. Faxen's law ``v + (1/6) Lap v`` in each of Y's flows;
3. its interaction shape ``delta_X``: the deformation law in Y's flows (rigid, orders 2-3, Y's P2-mode
   flow, iterated until the order in eps closes) plus, at leading power, its own flow reflected by Y,
   ``-4 K_0 E_X(Y) / L^3`` (``REFLECTED_SHAPE2``); it moves X by ``f_X delta_X / 5``, enters X's Faxen law
   and makes X's own P2-mode flow and stresslet, which act on Y;
4. the Faxen law of its shape ``delta_X + delta_self`` in Y's flows (rigid, orders 2-3, P2-mode);
5. ``gamma_3 (eps_X f_X)^3 E`` in Y's strain.

With ``eps_A = 0`` this is today's consistent model term by term; the new, cross terms are
``delta_X`` in Y's order-2 field (``(1, 2)``: ``eps_X eps_Y^2 f_X f_Y^3 / L^4``, the leading cross swimming
term), ``delta_X`` in Y's P2-mode flow (``(1, 1)``, from 1/L^6), and X's shape Faxen law in Y's order-2
and P2-mode flows (from 1/L^7). The (1, 1) terms are odd in f and leave the mean at fixed L for any
forcing with ``<f^3> = 0``; their leading coefficient (``-45/4 eps_A eps_B f_A^2 f_B / L^6`` in ``U_A``,
s = +1) is partial: Y's P3 shape in X's flow (``63/16 eps_Y f_X / L^3``, derived but not coupled in the
consistent model) strains X at the same power, ``+81/32``. Cross terms in the rates (X deformed or slid
by Y's squirmer: ``eps_X eps_Y f df/dt``) are O(eps^2 nu), the order of the P2 shape's relaxation, which
the quasi-static model drops: they are left out, as that is.

## The swimming speed at fixed L

Exchange symmetry (the spheres swapped and the scene mirrored) gives ``U_B(eA, eB, fA, fB) =
-U_A(eB, eA, -fB, -fA)``; at ``f_A = -f_B = f`` the midpoint velocity is odd in the exchange,
``M(eA, eB) = -M(eB, eA)``, at every instant, so two identical spheres never move their midpoint. The
reciprocal theorem makes ``U_A + U_B = f_A mu_A[shape_A] + f_B mu_B[shape_B] + O(1/L^4)``: at 1/L^2 and
1/L^3 each sphere swims by its own mobility alone, and the cross terms start at 1/L^4. For ``f = sin(nu t)``,
``s = +1``:

    Ubar = (eB - eA) [3/16 L^-2 - 21/76 L^-4 + 15/16 L^-5 + 675/448 L^-6]
           + (3/8) a_3 (eB^3 - eA^3) L^-2 + (333/1216) eA eB (eB - eA) L^-4 + ...,

``a_3 = 82533/161728``: the one-elastic terms are today's (``SWIM_C1``, ``SWIM_A3``) once per sphere, with
opposite signs (the pair swims towards its softer sphere), and the cross term is A's P2 shape in B's O(eps^2)
P2-mode flow (and the reverse), through each one's mobility. Exact: the single-sphere part through
``eps/L^6`` and ``eps^3/L^2`` (as today's), the cross part at its leading ``eps^3/L^4``; the next cross
powers (1/L^5) need Y's O(eps^2) P3 shape in X's strain and Y's stresslet changed by its own shape, which
the consistent model does not carry.

## What the one-elastic model needed, and what it still omits

- The quartic term of the P2 Faxen law (now in the model, docs/physics.md section 1.4): with it
  ``U_B``'s ``eps^2 f_A f_B^2 / L^5`` term is ``222/95``, equal to A's ``eps^2 f_B^3 / L^5`` in B's order-2
  field, as the reciprocal theorem requires (``M_AB = M_BA`` for B's frozen own shape); without it the
  model had ``111/76``, a spurious ``-(333/760) eps^2 <f^3> / L^5`` in the midpoint velocity, and c1
  leftovers at 1/L^7, 1/L^9, 1/L^10 (``-27/8``, ``189/38``, ``-135/8``): with it, B's P2-mode flow at A
  and B's Faxen law in A's flow cancel at every power and c1 ends at 1/L^6.
- Two rate terms, O(eps nu) like the sliding surface the model keeps (``completed=True`` adds them):
  B's sliding in A's flow curvature, ``U_B += (eps_B/3) (df_A/dt) / L^3``, the reciprocal partner of the
  kept squirmer flow at A, ``U_A += (eps_B/3)(df_B/dt)/L^3``, at the same order; and B's breathing, its
  P2 shape changing in time moving its surface, whose stresslet reaches A:
  ``U_A += (75/8) eps_B (df_A/dt) / L^4`` (``s = +1``), larger than the kept squirmer term below L = 28.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from fractions import Fraction as Fr
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from elastoswim import constants as K
from elastoswim._poly import Poly
from elastoswim.axial import axial_of

Key = tuple[int, int, int, int, int]  # (nA, nB, a, b, m)
Table = dict[Key, Fr]


# ----------------------------------------------------------------------------- the sphere record


@dataclass(frozen=True)
class SphereRecord:
    """What one sphere's material contributes to the first reflection (module docstring)."""

    kind: str
    mobility: tuple[tuple[int, Fr], ...] = ()  # (n, mu_n): U = f (1 + sum mu_n (eps f)^n)
    shapes: tuple[tuple[int, tuple[tuple[int, Fr], ...]], ...] = ()  # (n, ((l, a_l), ...)) per (eps f)^n
    strain_shape: Fr = Fr(0)  # delta_2 per eps dv_z/dz
    cubic_shape: Fr = Fr(0)  # delta_2 per eps d(Lap v_z)/dz
    shape_faxen: tuple[Fr, Fr, Fr] = (K.FAXEN_P2_LAPLACIAN, K.FAXEN_P2_AXIAL, K.FAXEN_P2_QUARTIC)
    stresslet: tuple[Fr, Fr] = (Fr(-5, 4), K.STRAINED_STRESSLET_P2)  # (K_0, K_2)
    strain_response: tuple[tuple[int, Fr], ...] = ()  # (n, gamma_n): U += gamma_n (eps f)^n E
    sliding: Fr = Fr(0)  # u_theta/sin on r = 1 per eps f
    curvature_sliding: Fr = Fr(0)  # u_theta/sin on r = 1 per eps Lap v_z

    def shape(self, n: int) -> dict[int, Fr]:
        return dict(dict(self.shapes).get(n, ()))


RIGID = SphereRecord("rigid")
NEO_HOOKEAN = SphereRecord(
    "neo-Hookean",
    mobility=((2, K.CONSISTENT.velocity2),),
    shapes=tuple((n, tuple(sorted(K.CONSISTENT.shape[n].legendre().items()))) for n in (2, 3)),
    strain_shape=Fr(5, 2),
    cubic_shape=Fr(15, 76),
    strain_response=((3, K.STRAIN_RESPONSE3),),
    sliding=K.CONSISTENT.solid[1][1].at_r(1).terms.get((0, 0), Fr(0)),
    curvature_sliding=-Fr(1, 6),
)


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
    """``c eps_X^eps f_X^force`` for sphere index X (0 = A, 1 = B)."""
    key = [0, 0, 0, 0, 0]
    key[sphere] += eps
    key[2 + sphere] += force
    return {tuple(key): Fr(c)}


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


@dataclass(frozen=True)
class Pair:
    """Two spheres, the orientation ``s`` (``z_B = z_A + s L``), the order in eps (``nA + nB``) and whether to
    add the three terms the one-elastic model omits (module docstring)."""

    a: SphereRecord = RIGID
    b: SphereRecord = NEO_HOOKEAN
    order: int = 3
    orientation: int = 1
    completed: bool = False

    def record(self, x: int) -> SphereRecord:
        return (self.a, self.b)[x]

    def side(self, x: int) -> int:
        """``sign(z_X - z_other)``."""
        return self.orientation if x == 1 else -self.orientation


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
    if rec.strain_shape:
        delta = _add(delta, _reflected(pair, x))
    return delta


def _strain_of_rigid(pair: Pair, x: int) -> Table:
    """``E_zz`` of Y's rigid flow at X (per f_Y: the table carries it)."""
    return jet(_mono(1 - x, 0, 1), K.RIGID_VR, K.RIGID_VTH, pair.side(x), pair.order).dz


def _reflected(pair: Pair, x: int) -> Table:
    """X's own rigid flow strains Y, whose stresslet ``K_0 E`` strains X back: ``-4 K_0 E / L^3``, leading."""
    y = 1 - x
    K0 = pair.record(y).stresslet[0]
    strain = leading(_strain_of_rigid(pair, y))  # X's strain at Y, per f_X
    back = _mul(pair.order, strain, {(0, 0, 0, 0, -3): -4 * K0})
    return _mul(pair.order, _mono(x, 1), _scale(back, pair.record(x).strain_shape))


def shapes(pair: Pair) -> tuple[Table, Table]:
    """Both spheres' interaction shapes ``delta_2``, each driven by the other's flows including the
    other's P2-mode flow: iterated until the truncation in eps closes."""
    deltas: tuple[Table, Table] = ({}, {})
    for _ in range(pair.order + 2):
        new = tuple(_deformation(pair, x, _jets(pair, x, deltas)) for x in (0, 1))
        if new == deltas:
            break
        deltas = new
    return deltas


def velocity_tables(pair: Pair) -> tuple[tuple[Table, Table], tuple[Table, Table]]:
    """``((U_A, U_B), (rates_A, rates_B))``: every term of the module docstring."""
    order = pair.order
    deltas = shapes(pair)
    velocities, rates = [], []
    for x in (0, 1):
        y, rec, other = 1 - x, pair.record(x), pair.record(1 - x)
        jets = _jets(pair, x, deltas)
        u = _add(_mono(x, 0, 1), *(_mono(x, n, n + 1, mu) for n, mu in rec.mobility if n <= order))
        for j in jets.values():  # 2. Faxen's law
            u = _add(u, j.value, _scale(j.lap, K.FAXEN_SPHERE))
        delta_self = {}
        if order >= 2 and rec.shape(2).get(2):
            delta_self = _mono(x, 2, 2, rec.shape(2)[2])
        shape = _add(deltas[x], delta_self)
        lap_c, axial_c, quartic_c = rec.shape_faxen
        for j in jets.values():  # 4. the Faxen law of X's P2 shape
            law = _add(_scale(j.lap, lap_c), _scale(j.dzz, axial_c), _scale(j.dzz_lap, quartic_c))
            u = _add(u, _mul(order, shape, law))
        u = _add(u, _mul(order, _mono(x, 0, 1), _scale(deltas[x], K.SHAPE_MODES[2].translation)))  # 3.
        for n, gamma in rec.strain_response:  # 5.
            for j in jets.values():
                u = _add(u, _mul(order, _mono(x, n, n, gamma), j.dz))
        # Y's stresslet in X's strain, changed by Y's P2 shape from X's rigid flow (leading powers only).
        strain_at_y = leading(_strain_of_rigid(pair, y))
        shape_y = leading(_deformation_by_rigid(pair, y))
        seen = _mul(order, shape_y, strain_at_y, {(0, 0, 0, 0, -2): 2 * pair.side(x) * other.stresslet[1]})
        u = _add(u, seen)
        velocities.append(u)
        rates.append(_rates(pair, x))
    return (velocities[0], velocities[1]), (rates[0], rates[1])


def _deformation_by_rigid(pair: Pair, x: int) -> Table:
    """X's P2 shape from Y's rigid flow alone (``AMBIENT_SHAPE2`` for an elastic B behind a rigid A)."""
    rec = pair.record(x)
    j = jet(_mono(1 - x, 0, 1), K.RIGID_VR, K.RIGID_VTH, pair.side(x), pair.order)
    law = _add(_scale(j.dz, rec.strain_shape), _scale(j.dz_lap, rec.cubic_shape))
    return _mul(pair.order, _mono(x, 1), law)


def _rates(pair: Pair, x: int) -> Table:
    """X's velocity linear in the rates (keys with the powers of ``df_A/dt``, ``df_B/dt``), O(eps)."""
    y, rec, other, order = 1 - x, pair.record(x), pair.record(1 - x), pair.order
    if order < 1:
        return {}
    translation = K.SQUIRMER_TRANSLATION
    out = _mono(x, 1, 1, translation * rec.sliding)  # its own sliding surface
    squirmer = jet(_mono(y, 1, 1, other.sliding), K.SQUIRMER_VR, K.SQUIRMER_VTH, pair.side(x), order)
    out = _add(out, squirmer.value, _scale(squirmer.lap, K.FAXEN_SPHERE))  # Y's squirmer at X
    if pair.completed:
        # X's surface slides in Y's flow curvature: a squirmer of B1 = curvature_sliding eps d(Lap v_z)/dt.
        curvature = jet(_mono(y, 0, 1), K.RIGID_VR, K.RIGID_VTH, pair.side(x), order).lap
        out = _add(out, _mul(order, _mono(x, 1, 0, translation * rec.curvature_sliding), curvature))
        # Y's P2 shape from X's strain changes in time: its surface moves at d(delta_Y)/dt (-x/2, -y/2, z),
        # whose far field is -K_0 d(delta_Y)/dt (3 C^2 - 1)/r^2; at X v_z = -2 K_0 side d(delta_Y)/dt / L^2.
        breathing = leading(_deformation_by_rigid(pair, y))
        out = _add(out, _mul(order, breathing, {(0, 0, 0, 0, -2): -2 * other.stresslet[0] * pair.side(x)}))
    return out


# ----------------------------------------------------------------------------- identities and Ubar


def exchanged(pair: Pair) -> Pair:
    return replace(pair, a=pair.b, b=pair.a)


def mirror_exchange(table: Table) -> Table:
    """``-T(eB, eA, -fB, -fA)``: sphere X's table read as the other sphere's after the exchange and a mirror
    (rate tables alike: the rates flip with the forces)."""
    return {(nB, nA, b, a, m): -((-1) ** (a + b)) * c for (nA, nB, a, b, m), c in table.items()}


def swimmer(table: Table) -> dict[tuple[int, int, int, int], Fr]:
    """``f_A = f``, ``f_B = -f``: ``{(nA, nB, k, m): c}``."""
    out: dict = {}
    for (nA, nB, a, b, m), c in table.items():
        key = (nA, nB, a + b, m)
        out[key] = out.get(key, 0) + (-1) ** b * c
    return {key: c for key, c in out.items() if c}


SINE_MOMENTS = {0: Fr(1), 1: Fr(0), 2: Fr(1, 2), 3: Fr(0), 4: Fr(3, 8), 5: Fr(0), 6: Fr(5, 16)}


def mean_velocity(pair: Pair, moments=None) -> dict[tuple[int, int, int], Fr]:
    """``Ubar(eps_A, eps_B, L)`` at fixed L, ``{(nA, nB, m): c}``: the cycle mean of ``(U_A + U_B)/2``
    with the forcing's moments ``<f^k>`` (default ``f = sin(nu t)``); the rates average to zero."""
    moments = SINE_MOMENTS if moments is None else moments
    (u_a, u_b), _ = velocity_tables(pair)
    out: dict = {}
    for table in (swimmer(u_a), swimmer(u_b)):
        for (nA, nB, k, m), c in table.items():
            out[(nA, nB, m)] = out.get((nA, nB, m), 0) + c * moments[k] / 2
    return {key: c for key, c in out.items() if c}


# The leading cross term of Ubar: B's O(eps^2) field (the P2 mode, -37/76) strains A at
# 6 (37/76) eps_B^2 f_B^3 / L^4, A's P2 shape (5/2) eps_A E moves it by f_A delta_A/5 (111/76), and B
# likewise in A's field; the midpoint's mean with <f^4> = 3/8: (1/2)(3/8)(111/76) per eps_A eps_B^2 / L^4.
UBAR_CROSS = Fr(333, 1216)


def ubar_law() -> dict[tuple[int, int, int], Fr]:
    """The closed form of ``Ubar(eps_A, eps_B, L)`` for ``f = sin(nu t)``, ``s = +1``, at the orders that are
    exact: ``{(nA, nB, m): c}`` (module docstring)."""
    law: dict = {}
    for m, c in K.SWIM_C1.items():
        if c:
            law[(0, 1, m)], law[(1, 0, m)] = c / 2, -c / 2
    law[(0, 3, -2)], law[(3, 0, -2)] = Fr(3, 8) * K.SWIM_A3, -Fr(3, 8) * K.SWIM_A3
    law[(1, 2, -4)], law[(2, 1, -4)] = UBAR_CROSS, -UBAR_CROSS
    return law


# ----------------------------------------------------------------------------- the records' laws (sympy)


def _sympy():
    import elastic_sphere as es
    import sympy as sp
    from shape_modes import C, pressure, solve_flow

    return sp, es, C, pressure, solve_flow


def lamb_flow(n: int):
    """Lamb's regular Stokes flow of the pressure ``r^n P_n``: ``(v, p)``, Cartesian (l = n - 1, degree n)."""
    sp, es, *_ = _sympy()
    X = sp.Matrix(es.XYZ)
    r2 = sum(q**2 for q in es.XYZ)
    p = sp.expand(sp.simplify(es.RADIUS**n * sp.legendre(n, es.z / es.RADIUS)))
    grad = sp.Matrix([sp.diff(p, q) for q in es.XYZ])
    v = (
        sp.Rational(n + 3, 2 * (n + 1) * (2 * n + 3)) * r2 * grad
        - sp.Rational(n, (n + 1) * (2 * n + 3)) * X * p
    )
    return v.applyfunc(sp.expand), p


def potential_flow(n: int):
    """``grad(r^n P_n)`` (l = n, degree n - 1, pressure zero)."""
    sp, es, *_ = _sympy()
    phi = sp.expand(sp.simplify(es.RADIUS**n * sp.legendre(n, es.z / es.RADIUS)))
    return sp.Matrix([sp.diff(phi, q) for q in es.XYZ]).applyfunc(sp.expand), sp.Integer(0)


def axis_data(v):
    """``(d_z v_z, d_z Lap v_z, Lap v_z, d_zz v_z, d_zz Lap v_z)`` at the origin."""
    sp, es, *_ = _sympy()
    x, y, z = es.XYZ
    lap = sp.expand(sum(sp.diff(v[2], q, 2) for q in es.XYZ))
    at = {x: 0, y: 0, z: 0}
    return tuple(sp.diff(e, z, k).subs(at) for e, k in ((v[2], 1), (lap, 1), (lap, 0), (v[2], 2), (lap, 2)))


def _check_stokes(v, p):
    sp, es, *_ = _sympy()
    lap = [sp.expand(sum(sp.diff(e, q, 2) for q in es.XYZ)) for e in v]
    assert all(sp.expand(sp.diff(p, q) - lap[i]) == 0 for i, q in enumerate(es.XYZ))
    assert sp.expand(sum(sp.diff(v[i], q) for i, q in enumerate(es.XYZ))) == 0


def elastic_response(v, p, degree: int):
    """The O(eps) response of the force-free elastic sphere (no body force) to the ambient flow ``(v, p)``:
    ``(radial Legendre coefficients of u on r = 1, u_theta/sin on r = 1, Faxen velocity)``."""
    sp, es, C, pressure, solve_flow = _sympy()
    _check_stokes(v, p)
    a, b = es.vector_on_sphere(v)
    a, b = a.subs(es.z, C), b.subs(es.z, C)
    top = degree + 4
    d_r, d_th, U = solve_flow(lambda U: U * C - (a + b * C), lambda U: -U + b, top, unknown_translation=True)
    disturbance = es.Fluid.from_spherical(d_r, d_th, pressure(d_r, d_th, top), U)
    total = es.Fluid(v + disturbance.velocity, p + disturbance.pressure, U)
    u1, _ = es.solve_solid([None], [None], [total], 1, "piola", body_force=False, degree=degree + 2)
    ua, ub = es.vector_on_sphere(u1)
    radial = es.legendre_coefficients(sp.expand(ua + ub * es.z).subs(es.z, C))
    return radial, sp.expand(-ub).subs(es.z, C), U


def deformation_law() -> dict:
    """The record's shape laws, from the elastic sphere in three regular flows: the pure strain (l = 2),
    Lamb's cubic (l = 2, ``d_z Lap v_z = 2``) and the quadratic flow of ``r P1`` (l = 1, ``Lap v_z = 1``).
    Returns ``strain_shape``, ``cubic_shape``, ``curvature_sliding`` and the checks."""
    sp, _, C, *_ = _sympy()
    strain_v, strain_p = potential_flow(2)  # (-x, -y, 2z): d_z v_z = 2
    shape_s, _, _ = elastic_response(strain_v, strain_p, 1)
    cubic_v, cubic_p = lamb_flow(2)
    shape_c, _, _ = elastic_response(cubic_v, cubic_p, 3)
    curved_v, curved_p = lamb_flow(1)
    shape_q, slide_q, U = elastic_response(curved_v, curved_p, 2)
    dz_s, *_ = axis_data(strain_v)
    dz_c, dlap_c, *_ = axis_data(cubic_v)
    _, _, lap_q, *_ = axis_data(curved_v)
    strain_shape = shape_s[2] / dz_s
    cubic_shape = (shape_c[2] - strain_shape * dz_c) / dlap_c
    checks = {
        "pure strain: a P2 shape only": set(shape_s) == {2},
        "cubic: a P2 shape only": set(shape_c) == {2},
        "curvature: no radial shape, a uniform tangential displacement": not shape_q and not slide_q.has(C),
        "curvature: Faxen's 1/6": U == sp.Rational(1, 6) * lap_q,
    }
    return {
        "strain_shape": strain_shape,
        "cubic_shape": cubic_shape,
        "curvature_sliding": slide_q / lap_q,
        "checks": checks,
    }


def p2_translation(v, top: int = 8):
    """``(U0, U1)``: a force-free rigid body ``r = 1 + delta P2`` in the ambient flow v moves at
    ``U0 + delta U1`` (domain perturbation, as ``interactions.strain_translation``)."""
    sp, es, C, _, solve_flow = _sympy()
    a0, b0 = es.vector_on_sphere(v)
    a0, b0 = a0.subs(es.z, C), b0.subs(es.z, C)
    d_r, d_th, U0 = solve_flow(
        lambda U: U * C - (a0 + b0 * C), lambda U: -U + b0, top, unknown_translation=True
    )
    total = v + es.cartesian_from_spherical(d_r, d_th)
    X = sp.Matrix(es.XYZ)
    slope = sp.Matrix(3, 1, lambda i, _: sp.expand(sum(X[j] * sp.diff(total[i], X[j]) for j in range(3))))
    sa, sb = es.vector_on_sphere(slope.applyfunc(lambda e: sp.expand(e.subs(es.RADIUS, 1))))
    sa, sb = sa.subs(es.z, C), sb.subs(es.z, C)
    P2 = sp.legendre(2, C)
    _, _, U1 = solve_flow(
        lambda U: U * C - P2 * (sa + sb * C), lambda U: -U + P2 * sb, top + 2, unknown_translation=True
    )
    return sp.nsimplify(U0), sp.nsimplify(U1)


def shape_faxen_law() -> tuple:
    """``(c_lap, c_zz, c_zzlap)`` of ``U1 = c_lap Lap v_z + c_zz d_zz v_z + c_zzlap d_zz Lap v_z`` from the
    three flows with l = 1 or 3 content (the others do not move a P2 body at O(delta)): Lamb's quadratic
    (l = 1), the quadratic potential flow (l = 3), Lamb's quartic (l = 3)."""
    sp, *_ = _sympy()
    c = sp.symbols("c0:3")
    equations = []
    for v, p in (lamb_flow(1), potential_flow(3), lamb_flow(3)):
        _check_stokes(v, p)
        _, _, lap, dzz, dzzlap = axis_data(v)
        _, U1 = p2_translation(v)
        equations.append(c[0] * lap + c[1] * dzz + c[2] * dzzlap - U1)
    (solution,) = sp.solve(equations, c, dict=True)
    return tuple(solution[k] for k in c)


def compare_laws(derive_elastic: bool = True) -> list[str]:
    """Differences between the derived laws and ``NEO_HOOKEAN`` (empty when they agree)."""

    def fr(v):
        return Fr(str(v))

    problems = []
    faxen = tuple(fr(v) for v in shape_faxen_law())
    if faxen != NEO_HOOKEAN.shape_faxen:
        problems.append(f"P2 Faxen law {faxen} differs from {NEO_HOOKEAN.shape_faxen}")
    if derive_elastic:
        law = deformation_law()
        problems += [f"check failed: {name}" for name, ok in law["checks"].items() if not ok]
        got = tuple(fr(law[k]) for k in ("strain_shape", "cubic_shape", "curvature_sliding"))
        want = (NEO_HOOKEAN.strain_shape, NEO_HOOKEAN.cubic_shape, NEO_HOOKEAN.curvature_sliding)
        if got != want:
            problems.append(f"deformation law {got} differs from {want}")
    return problems


def _print_table(name: str, table: Table) -> None:
    print(name)
    for key, c in sorted(table.items()):
        print(f"  {key}: {c}")


def main(derive: bool = False) -> int:
    pair = Pair(NEO_HOOKEAN, NEO_HOOKEAN)
    (u_a, u_b), (r_a, r_b) = velocity_tables(pair)
    for name, table in (("U_A", u_a), ("U_B", u_b), ("rates U_A", r_a), ("rates U_B", r_b)):
        _print_table(f"{name}  {{(nA, nB, a, b, m): c}}, s = +1:", table)
    print("Ubar (f = sin): {(nA, nB, m): c}")
    ubar = mean_velocity(pair)
    for key, c in sorted(ubar.items()):
        print(f"  {key}: {c}")
    problems = [
        f"Ubar{key} = {ubar.get(key)}, the law {c}" for key, c in ubar_law().items() if ubar.get(key) != c
    ]
    problems += compare_laws() if derive else []
    print(
        "\n".join(problems)
        or "the tables give the Ubar law" + (", the derived laws the records'" if derive else "")
    )
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(derive="--derive" in sys.argv))
