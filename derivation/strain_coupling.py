"""Beyond the consistent model's first reflection: exact coefficients of the swimming speed.

Run ``python derivation/strain_coupling.py`` (about half an hour of sympy; ``--quick`` skips the
O(eps^3) solid problem in a strain and prints the rest in a minute or two). Notation of
``docs/physics.md``: ``U_even(f) = f M_odd(eps f)`` at fixed L, ``M_odd(s) = c1(L) s + c3(L) s^3 + ...``,
orientation s = +1 (B ahead of A, at z = L), ``f_A = f = -f_B``.

The organising identity (Lorentz reciprocity; Happel & Brenner 1965, section 3.5). B is quasi-static:
at each instant it is a rigid body of its current shape, so the pair obeys ``U_A = M_AA F_A + M_AB F_B``,
``U_B = M_BA F_A + M_BB F_B`` with the symmetric ``M_AB = M_BA`` of the two current shapes. With
``F_A = -F_B`` the cross terms cancel in ``U_A + U_B``:

    U_A + U_B = f (M_AA - M_BB) = f (1 - mu_B[shape]) + O(f / L^4),

``mu_B`` B's isolated mobility for its current shape (A's self mobility and B's change only by a second
reflection, O(1/L^4)). So every O(1/L^2) and O(1/L^3) swimming term is B's mobility change through
the L-dependence of its shape, and for every frozen shape the stresslet at A cancels B's translation
in A's strain (the reciprocal pair K_n, G_n of ``interactions.py`` is one instance). The coefficients:

- ``shape_mobility``: ``r = 1 + delta P2`` (spatial, about the centre) moves under a fixed force at
  ``f (1 + delta/5 + beta delta^2)``, ``beta = -13/35``, by domain perturbation at second order, and the
  same from the exact drag of a spheroid (Oberbeck 1876; Happel & Brenner 1965, section 4.30). Volume
  conserved (``a_0 = -delta^2/5``): ``beta_V = beta + 1/5 = -6/35``.
- ``reflected_shape``: B's P2 shape from A's stresslet in B's own flow (second reflection), the first
  O(eps/L^5) term of c1; with the first reflection's ``delta_2`` (``interactions.ambient_deformation``)
  ``c1 = -d_2(L)/10 + O(L^-6)`` with ``delta_2 = s eps f d_2(L)``.
- ``strained_sphere``: B alone, under its body force, in the ambient pure strain
  ``E (-x/2, -y/2, z)`` about its centroid, exactly in eps through O(eps^3), linear in E: its shape
  and translation. A's strain at B is ``E = s f_A d/dL (3/(2L)) = -(3/2) f/L^2``.
- ``self_stresslet``: the far field of B's own O(eps^3) flow (the paper's mechanism, at A).
"""

from __future__ import annotations

import sys
import time
from fractions import Fraction
from pathlib import Path

import sympy as sp
from sympy.polys.domains import QQ
from sympy.polys.matrices import DomainMatrix

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import elastic_sphere as es  # noqa: E402
import interactions  # noqa: E402
from shape_modes import C, derive_rigid, pressure, r, solve_flow  # noqa: E402

x, y, z = es.x, es.y, es.z
E = sp.Symbol("E")  # the ambient strain rate E_zz (fluid units), kept to first order
L = interactions.L
P = sp.legendre

# The consistent model's numbers this module builds on (derivation/elastic_sphere.py, interactions.py).
SELF_SHAPE2 = sp.Rational(-37, 76)  # s^(2) = -(37/76) f_B^2 P2
SELF_SHAPE3 = sp.Rational(-1213, 50160)  # s^(3) = -(1213/50160) f_B^3 P3
STRAIN_SHAPE1 = sp.Rational(5, 2)  # O(eps) P2 shape per eps E (delta_2 = -(15/4) eps f_A / L^2)


def linear_in_E(expr):
    """Drop E^2 and beyond (the response is wanted to first order in the strain)."""
    expr = sp.expand(expr)
    return sp.expand(expr.coeff(E, 0) + E * expr.coeff(E, 1)) if expr.has(E) else expr


def _matrix_linear(M):
    return M.applyfunc(linear_in_E)


# ----------------------------------------------------------------------------- drag of a P2 shape


def shape_mobility():
    """``(U1, U2)``: ``r = 1 + delta P2(C)`` under the unit sphere's force moves at ``1 + U1 delta + U2 delta^2``.

    Domain perturbation to second order with ``elastic_sphere.solve_fluid``: the radial displacement
    ``u = delta P2(z) X`` of the unit sphere (material and spatial angles agree) and no Stokeslet at
    orders 1 and 2 (the force is prescribed).
    """
    X = sp.Matrix(es.XYZ)
    us = [None, P(2, z) * X, sp.zeros(3, 1)]
    fluids = [es.rigid_fluid()]
    for n in (1, 2):
        fluids.append(es.solve_fluid(fluids, us, n))
    return fluids[1].translation, fluids[2].translation


def spheroid_beta():
    """``beta`` from the exact axial drag of a spheroid, ``F = 6 pi mu U c K(e^2)`` with
    ``K = (8/3) e^3 / [(1 + e^2) ln((1 + e)/(1 - e)) - 2 e]`` (semi-axis c along the axis, a across,
    ``e^2 = 1 - a^2/c^2``; analytic in e^2, so oblate too). Both semi-axes are free, ``c = 1 + t p``,
    ``a = 1 + t q``: the shape's Legendre coefficients a_0, a_2 (a_4 does not enter at this order) fix
    ``mu = 1 - a_0 + a_2/5 + a_0^2 - (2/5) a_0 a_2 + beta a_2^2`` (the a_0 terms are exact rescaling),
    three equations (t^2 p^2, p q, q^2) for one beta: a consistency check as well."""
    w, e2, t, p, q, beta = sp.symbols("w e2 t p q beta")
    denominator = sp.expand(sp.series((1 + w**2) * 2 * sp.atanh(w) - 2 * w, w, 0, 12).removeO())
    K = sp.expand(sp.series(sp.Rational(8, 3) * w**3 / denominator, w, 0, 8).removeO()).subs(w, sp.sqrt(e2))
    c, a = 1 + t * p, 1 + t * q
    mobility = sp.series(1 / (c * K.subs(e2, 1 - a**2 / c**2)), t, 0, 3).removeO()
    radius = ((1 - C**2) / a**2 + C**2 / c**2) ** sp.Rational(-1, 2)
    h = sp.expand(sp.series(radius, t, 0, 3).removeO() - 1)
    a0, a2 = (sp.expand(sp.Rational(2 * l + 1, 2) * sp.integrate(h * P(l, C), (C, -1, 1))) for l in (0, 2))
    model = 1 - a0 + a2 / 5 + a0**2 - sp.Rational(2, 5) * a0 * a2 + beta * a2**2
    residual = sp.expand(sp.series(mobility - model, t, 0, 3).removeO())
    (solution,) = sp.solve(sp.Poly(residual, t, p, q).coeffs(), [beta], dict=True)
    return solution[beta]


# ----------------------------------------------------------------------------- second reflection


def _ambient_about(field_r, field_th, field_p, shift, degree, keep):
    """A field given about a centre at ``shift e_z`` as Taylor polynomials about the origin, per 1/L power."""
    v = es.cartesian_from_spherical(field_r, field_th).subs(z, z - shift)
    pr = field_p.subs({r: es.RADIUS, C: z / es.RADIUS}).subs(z, z - shift)
    h = sp.Symbol("h")
    v = v.applyfunc(lambda e: interactions._truncate(interactions._taylor(e, degree), keep))
    pr = interactions._truncate(interactions._taylor(pr, degree), keep)
    per_power = {}
    for k in range(1, keep + 1):
        v_k = v.applyfunc(lambda e: sp.expand(e.subs(L, 1 / h)).coeff(h, k))
        p_k = sp.expand(pr.subs(L, 1 / h)).coeff(h, k)
        if v_k != sp.zeros(3, 1) or p_k != 0:
            per_power[k] = (v_k, p_k)
    return per_power


def _force_free_disturbance(ambient_v, degree):
    """The disturbance ``(d_r, d_th/sin, p, U)`` of a force-free rigid unit sphere in a polynomial flow."""
    a, b = es.vector_on_sphere(ambient_v)
    a, b = a.subs(z, C), b.subs(z, C)
    top = degree + 4
    d_r, d_th, U = solve_flow(lambda U: U * C - (a + b * C), lambda U: -U + b, top, unknown_translation=True)
    return d_r, d_th, pressure(d_r, d_th, top), U


def reflected_shape(keep: int = 6):
    """B's O(eps) shape (per eps f_B) from its own flow reflected by the force-free sphere A.

    B (unit velocity, force 6 pi) at the origin, A at ``-L e_z``: B's rigid flow about A (degree 2),
    A's force-free disturbance in it, that disturbance about B (degree 3), and B's elastic response
    (``interactions._rigid_then_elastic``). Returns ``{Legendre degree: Laurent polynomial in L}`` through
    ``L^-keep``, and A's Faxen velocity in B's flow (a check: Rotne-Prager).
    """
    v_r, v_th, p = derive_rigid()
    at_a = _ambient_about(v_r, v_th, p, L, 2, keep - 3)  # B's flow about A (A at the origin, B at +L)
    shape, faxen_a = {}, sp.Integer(0)
    for k, (v_k, _) in at_a.items():
        d_r, d_th, d_p, U = _force_free_disturbance(v_k, 2)
        faxen_a += U / L**k
        at_b = _ambient_about(d_r, d_th, d_p, -L, 3, keep - k)  # A's disturbance about B (A at -L)
        for j, (w, q) in at_b.items():
            modes, _ = interactions._rigid_then_elastic(w, q, 3)
            for n, c in modes.items():
                shape[n] = sp.expand(shape.get(n, 0) + c / L ** (k + j))
    return {n: c for n, c in shape.items() if c != 0}, sp.expand(faxen_a)


# ----------------------------------------------------------------------------- B in a strain


def _meridian_det_coefficient(Gs, order):
    """``[det(I + sum_k e^k G_k)]^(order)`` in the meridian plane y = 0, where an axisymmetric F is
    block diagonal: ``det F = F_yy (F_xx F_zz - F_xz F_zx)``."""
    e = sp.Symbol("e")
    F = sp.eye(3) + sum((e**k * G.subs(y, 0) for k, G in enumerate(Gs) if k and G is not None), sp.zeros(3, 3))
    det = F[1, 1] * (F[0, 0] * F[2, 2] - F[0, 2] * F[2, 0])
    return linear_in_E(sp.expand(det).coeff(e, order))


def _solve_linear(equations, unknowns):
    """Exact solution of a consistent linear system whose right side is linear in E."""
    A, b = sp.linear_eq_to_matrix([linear_in_E(q) for q in equations], unknowns)
    b0 = b.applyfunc(lambda v: sp.expand(v).coeff(E, 0))
    b1 = b.applyfunc(lambda v: sp.expand(v).coeff(E, 1))
    M = DomainMatrix.from_Matrix(A.row_join(b0).row_join(b1)).convert_to(QQ)
    reduced, pivots = M.rref()
    n = len(unknowns)
    if any(col >= n for col in pivots):
        raise RuntimeError("inconsistent system: the ansatz is too small")
    if len(pivots) != n:
        raise RuntimeError(f"{n - len(pivots)} undetermined coefficients")
    R = reduced.to_Matrix()
    return {u: R[i, n] + E * R[i, n + 1] for i, u in enumerate(unknowns)}


def solve_solid_strained(us, qs, fluids, order, degree):
    """``elastic_sphere.solve_solid`` (first-Piola balance, Nanson traction at the deformed point,
    centroid gauge), with fields linear in the ambient strain E."""
    u_n, q_n, unknowns = es.axisymmetric_ansatz(degree, f"c{order}")
    us = us + [u_n]
    qs = qs + [q_n]
    G = [None] + [es.grad_vector(u) for u in us[1:]]
    I, zero = sp.eye(3), sp.zeros(3, 3)
    Finv = [I]
    for m in range(1, order + 1):
        Finv.append(_matrix_linear(-sum((G[k] * Finv[m - k] for k in range(1, m + 1)), zero)))
    FinvT = [M.T for M in Finv]
    qfull = [sp.Integer(1)] + qs[1:]
    Pn = G[order] - es.series_product(qfull, FinvT, order, zero)
    Pn = _matrix_linear(Pn)
    bulk = es.div_tensor(Pn) + (es.BODY_FORCE * es.E_Z if order == 1 else sp.zeros(3, 1))
    equations = []
    for component in (0, 2):
        equations += es.polynomial_equations(linear_in_E(es.meridian(bulk[component])), (x, z))
    equations += es.polynomial_equations(_meridian_det_coefficient(G, order), (x, z))
    N = sp.Matrix(es.XYZ)
    S = [_matrix_linear(es.taylor_at_deformed([fl.stress for fl in fluids], us, m, (3, 3))) for m in range(order)]
    rhs = sum((S[m] * FinvT[order - 1 - m] * N for m in range(order)), sp.zeros(3, 1))
    a, b = es.vector_on_sphere(_matrix_linear(Pn * N - rhs))
    equations += es.polynomial_equations(linear_in_E(a), (z,)) + es.polynomial_equations(linear_in_E(b), (z,))
    equations.append(sp.expand(es.ball_integral(u_n[2]) / sp.pi))  # gauge: B's centroid at the origin
    solution = _solve_linear(equations, unknowns)
    return u_n.subs(solution).applyfunc(linear_in_E), linear_in_E(q_n.subs(solution))


def solve_fluid_strained(fluids, us, order):
    """``elastic_sphere.solve_fluid`` with fields linear in E: the order-n disturbance with
    ``v(X + u) = U e_z`` on |X| = 1 (v the total flow, the strain included) and no Stokeslet."""
    known = [fl.velocity for fl in fluids] + [sp.zeros(3, 1)]
    W = _matrix_linear(es.taylor_at_deformed(known, us, order, (3, 1)))
    a, b = es.vector_on_sphere(W)
    a, b = linear_in_E(a), linear_in_E(b)
    top = max(sp.Poly(a, z).degree(), sp.Poly(b, z).degree(), 0) + 3
    a_C, b_C = a.subs(z, C), b.subs(z, C)
    v_r, v_th, U = solve_flow(lambda U: U * C - (a_C + b_C * C), lambda U: -U + b_C, top, unknown_translation=True)
    v_r, v_th, U = linear_in_E(v_r), linear_in_E(v_th), linear_in_E(U)
    return es.Fluid.from_spherical(v_r, v_th, linear_in_E(pressure(v_r, v_th, top)), U)


def strained_base_flow():
    """Order 0: the rigid sphere translating at e_z in fluid at rest at infinity, plus E times the
    pure strain about its centre and the disturbance of the (force-free, not translating) sphere in it."""
    rigid = es.rigid_fluid()
    d_r, d_th, _ = solve_flow(lambda U: -P(2, C), lambda U: sp.Rational(3, 2) * C, 4, unknown_translation=False)
    disturbance = es.Fluid.from_spherical(d_r, d_th, pressure(d_r, d_th, 4), 0)
    ambient = sp.Matrix([-x / 2, -y / 2, z])
    velocity = rigid.velocity + E * (ambient + disturbance.velocity)
    return es.Fluid(velocity, rigid.pressure + E * disturbance.pressure, sp.Integer(1))


def strained_sphere(orders: int = 3, fluid_orders: int | None = None, log=print):
    """B alone (f = 1) in the ambient strain E, orders 1..orders of the solid, ``fluid_orders`` of the
    fluid (default: the same). Returns the displacements, pressures, fluids and the spatial shapes about
    the centroid (``elastic_sphere.surface_shape``), all linear in E."""
    fluid_orders = orders if fluid_orders is None else fluid_orders
    start = time.time()
    us, qs, fluids = [None], [None], [strained_base_flow()]
    for n in range(1, orders + 1):
        u_n, q_n = solve_solid_strained(us, qs, fluids, n, 2 * n + 2)
        us.append(u_n)
        qs.append(q_n)
        log(f"  solid order {n} ({time.time() - start:.0f} s)")
        if n <= fluid_orders:
            fluids.append(solve_fluid_strained(fluids, us, n))
            log(f"  fluid order {n}: U^({n}) = {fluids[n].translation} ({time.time() - start:.0f} s)")
    shapes = [linear_in_E(s) for s in es.surface_shape(us, orders)]
    return {"displacement": us, "pressure": qs, "fluid": fluids, "shape": shapes}


def self_stresslet(fluid):
    """``K`` in ``r^2 v_r -> K (3 C^2 - 1)`` of a fluid order given in spherical form."""
    return interactions.stresslet(fluid.spherical[0])


# ----------------------------------------------------------------------------- assembly


def c1_terms(first=None, reflected=None):
    """``c1(L)`` through L^-5 from ``c1 = -d_2(L)/10``, ``delta_2 = s eps f d_2(L)``."""
    first = first if first is not None else interactions.ambient_deformation()[0]
    reflected = reflected if reflected is not None else reflected_shape()[0]
    # d_2 per eps f: the first reflection is per f_A = f, the reflection per f_B = -f.
    d2 = sp.expand(first.get(2, 0) - reflected.get(2, 0))
    return sp.expand(-d2 / 10), d2


def main(quick: bool = False):
    U1, U2 = shape_mobility()
    beta = spheroid_beta()
    print(f"mobility of r = 1 + delta P2: 1 + ({U1}) delta + ({U2}) delta^2 (domain perturbation);"
          f" spheroid: beta = {beta}; volume-conserving beta_V = {U2 + sp.Rational(1, 5)}")
    first, faxen = interactions.ambient_deformation()
    reflected, faxen_a = reflected_shape()
    print("B's O(eps) shape in A's flow, per eps f_A (first reflection):", first)
    print("B's O(eps) shape from its own flow reflected by A, per eps f_B:", reflected)
    print("A's Faxen velocity in B's flow:", faxen_a)
    c1, d2 = c1_terms(first, reflected)
    print(f"c1(L) = -d_2/10 = {c1} + O(L^-6)   (d_2 = {d2})")
    if quick:
        return
    print("B in a pure strain E, exactly to O(eps^3):")
    result = strained_sphere()
    U = [fl.translation for fl in result["fluid"]]
    shape = [es.legendre_coefficients(s) if s != 0 else {} for s in result["shape"]]
    for n in range(1, 4):
        print(f"  U^({n}) = {U[n]};  shape^({n}) = {shape[n]}")
    gamma3 = sp.expand(U[3]).coeff(E, 1)
    shape3 = {l: sp.expand(c).coeff(E, 1) for l, c in shape[3].items()}
    stresslet3 = self_stresslet(result["fluid"][3]).subs(E, 0)
    report(gamma3, shape3, stresslet3, U2)


def report(gamma3, shape3, stresslet3, beta):
    """a_3 = lim L^2 c3 and its parts, with the reciprocity check."""
    mobility = shape3.get(2, 0) / 5 - shape3.get(0, 0) + 2 * beta * SELF_SHAPE2 * STRAIN_SHAPE1
    frozen = interactions.strain_translation(3) * SELF_SHAPE3
    print(f"gamma_3 = {gamma3}: mobility of the shape change {mobility} + frozen-shape strain translation {frozen}"
          f" -> check {sp.simplify(gamma3 - mobility - frozen) == 0}")
    # U_B gains gamma_3 eps^3 f_B^3 E = (3/2) gamma_3 eps^3 f^4 / L^2; A gains B's stresslet flow,
    # r^2 v_r -> K (3 C^2 - 1) at C = -1: v_z(A) = -2 K f_B^4 eps^3 / L^2 = -2 K eps^3 f^4 / L^2.
    u_a = -2 * stresslet3
    a3 = sp.Rational(3, 4) * gamma3 + u_a / 2
    print(f"self stresslet K^(3) = {stresslet3}; A's velocity {u_a} eps^3 f^4/L^2")
    print(f"a_3 = (3/4) gamma_3 + (1/2) ({u_a}) = {a3} = {float(a3):.6f};"
          f" (3/4) x mobility part = {sp.Rational(3, 4) * mobility}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
