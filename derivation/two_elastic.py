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
records* (``SphereRecord``: what one material must carry, ``elastoswim.materials.Material``) and the axial
data of the source's flows at the receiver (``v_z``, ``Lap v_z`` on the axis, exact Laurent polynomials:
``elastoswim.axial``). The builder of the tables is the package's (``elastoswim.pair_tables``, which the
scenes use); this script keeps the sympy derivations of the records' laws, the identities and Ubar.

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

A rigid sphere's record is the zero of every material entry (``RIGID = Rigid()``); the fluid's entries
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
from dataclasses import replace
from fractions import Fraction as Fr
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from elastoswim import constants as K
from elastoswim.materials import Material, NeoHookean, Rigid
from elastoswim.pair_tables import (  # noqa: F401 (the builder lives in the package; re-exported)
    Key,
    Pair,
    Table,
    deformation_by_rigid,
    leading,
    reflected_shape,
    shapes,
    velocity_tables,
)

# ----------------------------------------------------------------------------- the sphere records

# What one sphere's material contributes (the module docstring): ``elastoswim.materials``.
SphereRecord = Material
RIGID = Rigid()
NEO_HOOKEAN = NeoHookean()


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
