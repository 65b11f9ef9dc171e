"""Beyond the consistent model's first reflection: exact coefficients of the swimming speed.

Run ``python derivation/strain_coupling.py`` (15-30 minutes of sympy, most of it B's O(eps^3) problem
in a strain; ``--quick`` leaves that out; ``--degree5`` takes A's flow at B to degree 5, ~20 minutes
more, to show that the first reflection has no P2 shape at L^-5, L^-6). Notation of ``docs/physics.md``:
``U_even(f) = f M_odd(eps f)`` at fixed L, ``M_odd(s) = c1(L) s + c3(L) s^3 + ...``, orientation s = +1
(B ahead of A, at z = L), ``f_A = f = -f_B``.

The organising identity (Lorentz reciprocity; Happel & Brenner 1965). B is quasi-static: at each
instant it is a rigid body of its current shape, so the pair obeys ``U_A = M_AA F_A + M_AB F_B``,
``U_B = M_BA F_A + M_BB F_B`` with the symmetric ``M_AB = M_BA`` of the two current shapes. With
``F_A = -F_B`` the cross terms cancel in ``U_A + U_B``:

    U_A + U_B = f (M_AA - M_BB) = f (1 - mu_B[shape]) + O(f / L^4),

``mu_B`` B's isolated mobility for its current shape (A's self mobility and B's change only by a second
reflection, O(1/L^4)). So every O(1/L^2) and O(1/L^3) swimming term is B's mobility change through
the L-dependence of its shape, and for every frozen shape the stresslet at A cancels B's translation
in A's strain (the pair K_n, G_n of ``interactions.py`` is one instance, and so are B's P3, P4 shapes in
A's flow). Results (``elastoswim.constants``, the block after the coupling coefficients):

- ``c1 = (3/8) L^-2 + 0 L^-3 - (21/38) L^-4 + (15/8) L^-5 + (675/224) L^-6 + O(L^-7)``: the mobility
  ``-d_2/10`` of B's P2 shape ``delta_2 = s eps f d_2(L)`` (first reflection through L^-4, exact; the
  reflection of B's own flow by A, ``reflected_shape``, at L^-5) and, at L^-6, B's P2 shape changing its
  stresslet in A's strain, seen at A (``strained_shape_stresslet``).
- ``a_3 = lim L^2 c3 = 82533/161728 = 0.5103`` (``c3 = a_3/L^2 + O(L^-4)``), from B alone in a pure strain
  (``strained_sphere``), split in ``a3_terms``.

The pieces:

- ``shape_mobility``: ``r = 1 + delta P2`` (spatial, about the centre) moves under a fixed force at
  ``f (1 + delta/5 + beta delta^2)``, ``beta = -13/35``, by domain perturbation at second order, and the
  same from the exact drag of a spheroid (``spheroid_beta``; Oberbeck 1876). Volume conserved
  (``a_0 = -delta^2/5``): ``beta_V = beta + 1/5 = -6/35``.
- ``strained_sphere``: B alone, under its body force, in the ambient pure strain
  ``E (-x/2, -y/2, z)`` about its centroid, exactly in eps through O(eps^3), linear in E: its shape
  and translation (the machinery of ``elastic_sphere.py`` with the strain in the fluid at every order).
  A's strain at B is ``E = s f_A d/dL (3/(2L)) = -(3/2) f/L^2``.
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

import elastic_sphere as es
import interactions
from shape_modes import C, derive_rigid, pressure, r, solve_flow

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


def strained_shape_stresslet(n: int = 2):
    """``(K_0, K_n)``: a force-free rigid body ``r = 1 + a P_n`` held in the pure strain E has the far field
    ``r^2 v_r -> (K_0 + K_n a) E (3 C^2 - 1)`` (domain perturbation, as ``interactions.strain_translation``).
    ``K_0 = -5/4`` is the sphere's stresslet (Batchelor 1970); ``K_2`` is how B's P2 shape changes it."""
    strain_r, strain_th = r * P(2, C), -sp.Rational(3, 2) * r * C
    d_r, d_th, _ = solve_flow(
        lambda U: -P(2, C), lambda U: sp.Rational(3, 2) * C, 4, unknown_translation=False
    )
    slope_r = sp.diff(strain_r + d_r, r).subs(r, 1)
    slope_th = sp.diff(strain_th + d_th, r).subs(r, 1)
    v_r, _, _ = solve_flow(
        lambda U: U * C - P(n, C) * slope_r, lambda U: -U - P(n, C) * slope_th, n + 5, True
    )
    return interactions.stresslet(d_r), interactions.stresslet(v_r)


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
    F = sp.eye(3) + sum(
        (e**k * G.subs(y, 0) for k, G in enumerate(Gs) if k and G is not None), sp.zeros(3, 3)
    )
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
    us = [*us, u_n]
    qs = [*qs, q_n]
    G = [None] + [es.grad_vector(u) for u in us[1:]]
    I, zero = sp.eye(3), sp.zeros(3, 3)
    Finv = [I]
    for m in range(1, order + 1):
        Finv.append(_matrix_linear(-sum((G[k] * Finv[m - k] for k in range(1, m + 1)), zero)))
    FinvT = [M.T for M in Finv]
    qfull = [sp.Integer(1), *qs[1:]]
    Pn = G[order] - es.series_product(qfull, FinvT, order, zero)
    Pn = _matrix_linear(Pn)
    bulk = es.div_tensor(Pn) + (es.BODY_FORCE * es.E_Z if order == 1 else sp.zeros(3, 1))
    equations = []
    for component in (0, 2):
        equations += es.polynomial_equations(linear_in_E(es.meridian(bulk[component])), (x, z))
    equations += es.polynomial_equations(_meridian_det_coefficient(G, order), (x, z))
    N = sp.Matrix(es.XYZ)
    S = [
        _matrix_linear(es.taylor_at_deformed([fl.stress for fl in fluids], us, m, (3, 3)))
        for m in range(order)
    ]
    rhs = sum((S[m] * FinvT[order - 1 - m] * N for m in range(order)), sp.zeros(3, 1))
    a, b = es.vector_on_sphere(_matrix_linear(Pn * N - rhs))
    equations += es.polynomial_equations(linear_in_E(a), (z,)) + es.polynomial_equations(linear_in_E(b), (z,))
    equations.append(sp.expand(es.ball_integral(u_n[2]) / sp.pi))  # gauge: B's centroid at the origin
    solution = _solve_linear(equations, unknowns)
    return u_n.subs(solution).applyfunc(linear_in_E), linear_in_E(q_n.subs(solution))


def _scalar_laplacian(g):
    """Axisymmetric Laplacian of ``g(r, C)``."""
    return sp.diff(r**2 * sp.diff(g, r), r) / r**2 + sp.diff((1 - C**2) * sp.diff(g, C), C) / r**2


def fast_pressure(v_r, v_th, top):
    """``shape_modes.pressure`` in polynomial form: the decaying harmonic ``p = sum c_l r^-(l+1) P_l``
    with ``grad p = Lap v``, both components written in r and C (``d/dtheta = -sin d/dC``,
    ``v_theta = sin(theta) v_th``) and matched coefficient by coefficient."""
    c = sp.symbols(f"c0:{top + 1}")
    p = sum(c[l] * r ** (-(l + 1)) * P(l, C) for l in range(top + 1))
    lap_r = _scalar_laplacian(v_r) - 2 * v_r / r**2 + 2 * sp.diff((1 - C**2) * v_th, C) / r**2
    # theta component over sin: Lap v_theta - v_theta/(r^2 sin^2) + (2/r^2) d_theta v_r
    # = sin [Lap g - 2 C g_C / r^2 - 2 g / r^2 - 2 (v_r)_C / r^2] for v_theta = sin g, g = v_th.
    lap_t = (
        _scalar_laplacian(v_th)
        - 2 * C * sp.diff(v_th, C) / r**2
        - 2 * v_th / r**2
        - 2 * sp.diff(v_r, C) / r**2
    )
    radial = sp.expand((sp.diff(p, r) - lap_r) * r ** (top + 4))
    theta = sp.expand((-sp.diff(p, C) / r - lap_t) * r ** (top + 4))
    equations = sp.Poly(radial, r, C).coeffs()
    solution = sp.solve(equations, c, dict=True)
    (solution,) = solution
    p = p.subs(solution).subs({cl: 0 for cl in c})
    assert sp.expand(radial.subs(solution).subs({cl: 0 for cl in c})) == 0
    assert sp.expand(theta.subs(solution).subs({cl: 0 for cl in c})) == 0, "theta component of grad p = Lap v"
    return sp.expand(p)


def solve_fluid_strained(fluids, us, order):
    """``elastic_sphere.solve_fluid`` with fields linear in E: the order-n disturbance with
    ``v(X + u) = U e_z`` on |X| = 1 (v the total flow, the strain included) and no Stokeslet."""
    known = [fl.velocity for fl in fluids] + [sp.zeros(3, 1)]
    W = _matrix_linear(es.taylor_at_deformed(known, us, order, (3, 1)))
    a, b = es.vector_on_sphere(W)
    a, b = linear_in_E(a), linear_in_E(b)
    top = max(sp.Poly(a, z).degree(), sp.Poly(b, z).degree(), 0) + 3
    a_C, b_C = a.subs(z, C), b.subs(z, C)
    v_r, v_th, U = solve_flow(
        lambda U: U * C - (a_C + b_C * C), lambda U: -U + b_C, top, unknown_translation=True
    )
    v_r, v_th, U = linear_in_E(v_r), linear_in_E(v_th), linear_in_E(U)
    return es.Fluid.from_spherical(v_r, v_th, linear_in_E(fast_pressure(v_r, v_th, top)), U)


def strained_base_flow():
    """Order 0: the rigid sphere translating at e_z in fluid at rest at infinity, plus E times the
    pure strain about its centre and the disturbance of the (force-free, not translating) sphere in it."""
    rigid = es.rigid_fluid()
    d_r, d_th, _ = solve_flow(
        lambda U: -P(2, C), lambda U: sp.Rational(3, 2) * C, 4, unknown_translation=False
    )
    disturbance = es.Fluid.from_spherical(d_r, d_th, fast_pressure(d_r, d_th, 4), 0)
    ambient = sp.Matrix([-x / 2, -y / 2, z])
    velocity = rigid.velocity + E * (ambient + disturbance.velocity)
    return es.Fluid(velocity, rigid.pressure + E * disturbance.pressure, sp.Integer(1))


def strained_sphere(orders: int = 3, fluid_orders: int | None = None, log=print):
    """B alone (f = 1) in the ambient strain E, orders 1..orders of the solid, ``fluid_orders`` of the
    fluid (default: the same). Returns the displacements, pressures, fluids and the spatial shape about
    the centroid (``shape_legendre``: ``{degree: [coefficient per order]}``), all linear in E."""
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
    return {"displacement": us, "pressure": qs, "fluid": fluids, "shape": shape_legendre(us, orders)}


def shape_legendre(us, order, degrees=(0, 1, 2, 3, 4)):
    """Legendre coefficients of the spatial shape ``r_s(C_s) - 1`` per order, linear in E.

    An independent route to ``elastic_sphere.surface_shape`` (no series inversion): the surface point
    ``x = X + u(X) = a X + b e_z`` on |X| = 1 has ``r = |x|`` and ``C_s = (a z + b)/r``, both polynomials
    in the material z at each order, and ``a_l = (2l + 1)/2 int (r - 1) P_l(C_s) (dC_s/dz) dz``.
    """
    e = sp.Symbol("e")

    def truncate(expr):
        expr = sp.expand(expr)
        return linear_in_E(sum(expr.coeff(e, k) * e**k for k in range(order + 1)))

    def on_sphere(poly):
        return sp.expand(poly.subs(x, sp.sqrt(1 - z**2)))

    a, b = sp.Integer(1), sp.Integer(0)
    for k in range(1, order + 1):
        alpha, beta = es.vector_on_plane(us[k])
        a += e**k * on_sphere(alpha)
        b += e**k * on_sphere(beta)
    w = truncate(a**2 + 2 * a * b * z + b**2 - 1)
    radius = truncate(1 + w / 2 - w**2 / 8 + w**3 / 16)
    inverse = truncate(1 - w / 2 + 3 * w**2 / 8 - 5 * w**3 / 16)
    cos_s = truncate((a * z + b) * inverse)
    slope = truncate(sp.diff(cos_s, z))
    out = {}
    for l in degrees:
        integrand = truncate((radius - 1) * truncate(P(l, cos_s)) * slope)
        value = sp.expand(sp.Rational(2 * l + 1, 2) * sp.integrate(integrand, (z, -1, 1)))
        out[l] = [sp.expand(value.coeff(e, k)) for k in range(order + 1)]
    return out


def self_stresslet(fluid):
    """``K`` in ``r^2 v_r -> K (3 C^2 - 1)`` of a fluid order given in spherical form."""
    return interactions.stresslet(fluid.spherical[0])


# ----------------------------------------------------------------------------- assembly

# A's strain at B per f (s = +1): E = d/dL (3/(2L)) = -(3/2)/L^2; B's P2 shape in it, delta_2 = (5/2) eps E.
STRAIN_AT_B = sp.Rational(-3, 2)


def c1_terms(first=None, reflected=None, strained_stresslet=None):
    """``c1(L)`` through L^-6, as ``{power: coefficient}``.

    ``U_A + U_B = f (M_AA - M_BB)``: at O(eps) B's mobility under its P2 shape, ``-f_B delta_2/5`` in
    ``U_A + U_B``, gives ``c1 = -d_2(L)/10`` (``delta_2 = s eps f d_2``: the first reflection per f_A = f,
    the reflection per f_B = -f); the second reflection gains ``M_AA - 1 = -2 (K_0 + K_2 delta_2) E / L^2``
    (B's stresslet in A's strain, seen at A), whose part in delta_2 is O(eps/L^6). Nothing else reaches
    L^-6 (``first`` must hold the first reflection through L^-6: ``ambient_deformation(5, 6)``, else the
    L^-6 term stands for the stresslet part only; the first reflection has no P2 part at L^-5 or L^-6).
    """
    first = first if first is not None else interactions.ambient_deformation()[0]
    reflected = reflected if reflected is not None else reflected_shape()[0]
    K2 = strained_shape_stresslet(2)[1] if strained_stresslet is None else strained_stresslet
    d2 = sp.expand(first.get(2, 0) - reflected.get(2, 0))
    lead = sp.limit(first[2] * L**2, L, sp.oo)  # -15/4
    stresslet = -2 * K2 * lead * STRAIN_AT_B / 2 / L**6  # (1/2) of A's velocity, per eps f^2
    c1 = sp.expand(-d2 / 10 + stresslet)
    h = sp.Symbol("h")
    series = sp.expand(c1.subs(L, 1 / h))
    return {-k: series.coeff(h, k) for k in range(1, 7)}, d2


def a3_terms(strained=None, beta=None, stresslet3=None):
    """``a_3 = lim L^2 c3`` and its parts: ``{name: coefficient}`` and the checks.

    ``c3`` collects ``eps^3 f^4`` in ``U_mid``; at O(1/L^2) only A's strain E = -(3/2) f/L^2 at B enters.
    B's velocity gains ``gamma_3 eps^3 f_B^3 E`` (``strained_sphere``), split into B's mobility change
    through its shape (the P2 and P0 parts of the O(eps^3 E) shape, and the cross term of the O(delta^2)
    mobility between B's own P2 shape and the one A's strain gives it) and the strain translation of
    B's frozen O(eps^3) shape (``G_3 a_3``); A gains B's own O(eps^3) stresslet.
    """
    strained = strained if strained is not None else strained_sphere()
    a3_terms.last = strained
    beta = beta if beta is not None else shape_mobility()[1]
    gamma3 = sp.expand(strained["fluid"][3].translation).coeff(E, 1)
    shape3 = {l: sp.expand(c[3]).coeff(E, 1) for l, c in strained["shape"].items()}
    shape1 = {l: sp.expand(c[1]).coeff(E, 1) for l, c in strained["shape"].items()}
    if stresslet3 is None:
        stresslet3 = self_stresslet(strained["fluid"][3]).subs(E, 0)
    # U_mid per eps^3 f^4 / L^2: (1/2) x gamma_n part x f_B^3 E = (1/2)(-1)(-3/2) = 3/4 per gamma.
    per_gamma = -STRAIN_AT_B / 2
    parts = {
        "(ii) P2 shape of B prestressed by its own load, in A's strain: (1/5) a_2^(3)": per_gamma
        * shape3.get(2, 0)
        / 5,
        "     its volume term: -a_0^(3)": -per_gamma * shape3.get(0, 0),
        "(i) cross term of the O(delta^2) mobility: 2 beta delta_self delta_A": per_gamma
        * 2
        * beta
        * SELF_SHAPE2
        * shape1[2],
        "(iii) B's frozen P3 shape translating in A's strain: G_3 a_3": per_gamma
        * interactions.strain_translation(3)
        * SELF_SHAPE3,
        "(iii) B's own O(eps^3) stresslet at A": -stresslet3,  # v_z(A) = -2 K / L^2 per f_B^4 = f^4, halved
    }
    a3 = sum(parts.values())
    checks = {
        "U_B's strain response = mobility change + frozen-shape strain translation": sp.expand(
            per_gamma * gamma3 - sum(v for k, v in parts.items() if "stresslet" not in k)
        )
        == 0,
        "stresslet at A cancels the frozen-shape strain translation": sp.expand(
            sum(v for k, v in parts.items() if k.startswith("(iii)"))
        )
        == 0,
        "volume conserved: a_0^(3) = -(2/5) delta_self delta_A": sp.expand(
            shape3.get(0, 0) + sp.Rational(2, 5) * SELF_SHAPE2 * shape1[2]
        )
        == 0,
        "O(eps) strain shape (5/2) P2, U^(1) = E/2": shape1.get(2) == STRAIN_SHAPE1
        and sp.expand(strained["fluid"][1].translation - E / 2) == 0,
    }
    return a3, parts, gamma3, checks


def compare(strained: bool = True, computed: dict | None = None) -> list[str]:
    """Differences between these derivations and ``elastoswim.constants`` (empty when they agree);
    ``computed`` may hold results already derived (keys as in ``main``)."""
    from elastoswim import constants

    def fr(v):
        return Fraction(str(sp.nsimplify(v)))

    got = dict(computed or {})
    if "mobility" not in got:
        got["mobility"] = shape_mobility()
    if "reflected" not in got:
        got["reflected"] = reflected_shape()[0]
    U1, beta = got["mobility"]
    problems = []
    if (fr(U1), fr(beta)) != (Fraction(1, 5), constants.MOBILITY_P2_SQUARED) or fr(
        spheroid_beta()
    ) != constants.MOBILITY_P2_SQUARED:
        problems.append(f"mobility of the P2 shape: {U1}, {beta}, spheroid {spheroid_beta()}")
    stored = sum(
        sp.Rational(c.numerator, c.denominator) * L**m for m, c in constants.REFLECTED_SHAPE2.items()
    )
    if sp.expand(got["reflected"].get(2, 0) - stored) != 0:
        problems.append(f"B's reflected P2 shape {got['reflected'].get(2)} differs from {stored}")
    if fr(strained_shape_stresslet(2)[1]) != constants.STRAINED_STRESSLET_P2:
        problems.append("stresslet of the strained P2 shape differs")
    c1, _ = c1_terms(got.get("first"), got["reflected"])
    if {m: fr(c) for m, c in c1.items() if c != 0} != {m: c for m, c in constants.SWIM_C1.items() if c}:
        problems.append(f"c1 terms {c1} differ from {constants.SWIM_C1}")
    if strained or "strained" in got:
        a3, _, gamma3, checks = a3_terms(got.get("strained"), beta)
        problems += [f"check failed: {name}" for name, ok in checks.items() if not ok]
        if fr(a3) != constants.SWIM_A3 or fr(gamma3) != constants.STRAIN_RESPONSE3:
            problems.append(f"a_3 = {a3}, gamma_3 = {gamma3} differ from the stored values")
        shape = got.get("strained") or a3_terms.last
        shape3 = {l: fr(sp.expand(c[3]).coeff(E, 1)) for l, c in shape["shape"].items()}
        if {l: c for l, c in shape3.items() if c} != constants.STRAINED_SHAPE3:
            problems.append(f"B's O(eps^3 E) shape {shape3} differs from the stored one")
    return problems


def reference_fits() -> dict:
    """The stored full-order table's odd-part fits (``elastoswim.full_order``): L -> (c1 L^2, c3 L^2)."""
    from elastoswim.full_order import load_table

    parts = sorted(load_table().odd_parts(), key=lambda part: part.L)
    return {part.L: (part.coefficients[0] * part.L**2, part.coefficients[1] * part.L**2) for part in parts}


def reference_comparison(c1, a3):
    """Partial sums of ``L^2 c1`` (through each power) and ``a_3`` beside the reference's fits."""
    lines = []
    for separation, (c1_fem, c3_fem) in reference_fits().items():
        sums, total = [], 0.0
        for m in sorted(c1, reverse=True):
            total += float(c1[m]) * separation ** (m + 2)
            sums.append(f"{total:.5f}")
        lines.append(
            f"  L = {separation}: L^2 c1 through L^-2 .. L^-6: {', '.join(sums)}  (reference {c1_fem:.5f});"
            f" L^2 c3: a_3 = {float(a3):.4f}  (reference {c3_fem:.4f})"
        )
    return "\n".join(lines)


def main(quick: bool = False, degree5: bool = False):
    U1, U2 = shape_mobility()
    print(f"mobility of r = 1 + delta P2: U = f (1 + ({U1}) delta + ({U2}) delta^2)   (domain perturbation)")
    print(
        f"  the same from the spheroid's exact drag: beta = {spheroid_beta()};"
        f" volume conserved (a_0 = -delta^2/5): beta_V = {U2 + sp.Rational(1, 5)}"
    )
    K0, K2 = strained_shape_stresslet(2)
    print(
        f"stresslet of r = 1 + a P2 held force-free in the strain E: r^2 v_r -> ({K0} + ({K2}) a) E (3 C^2 - 1)"
    )
    first, _ = interactions.ambient_deformation(*((5, 6) if degree5 else ()))
    reflected, faxen_a = reflected_shape()
    print("B's O(eps) shape in A's flow, per eps f_A (first reflection):", first)
    print("B's O(eps) shape from its own flow reflected by A, per eps f_B:", reflected)
    print("  (A's Faxen velocity in B's flow, a check:", faxen_a, ")")
    c1, _d2 = c1_terms(first, reflected, K2)
    print("c1(L) = -d_2/10 - (45/8) K_2 / L^6 + O(L^-7):")
    for m, c in sorted(c1.items(), reverse=True):
        print(f"  L^{m}: {c}")
    if not degree5:
        print("  (the first reflection's P2 shape has no L^-5, L^-6 terms: run with --degree5 to see it)")
    computed = {"mobility": (U1, U2), "reflected": reflected}
    if not degree5:
        computed["first"] = first
    if quick:
        problems = compare(strained=False, computed=computed)
        print("\n".join(problems) or "the stored constants agree")
        return problems
    print("B alone in a pure strain E (per f = 1), exactly to O(eps^3), linear in E:")
    strained = strained_sphere()
    for n in range(1, 4):
        shape = {l: c[n] for l, c in strained["shape"].items() if c[n] != 0}
        print(f"  U^({n}) = {strained['fluid'][n].translation};  shape^({n}) = {shape}")
    a3, parts, gamma3, checks = a3_terms(strained, U2)
    print(f"gamma_3 = {gamma3}; U_mid per eps^3 f^4 / L^2:")
    for name, value in parts.items():
        print(f"  {name}: {value} = {float(value):.6f}")
    print(f"a_3 = lim L^2 c3 = {a3} = {float(a3):.6f}  (c3 = a_3/L^2 + O(L^-4): no L^-3 term)")
    print("against the finite-element reference (its c3 L^2 still moves with L as O(L^-2)):")
    print(reference_comparison(c1, a3))
    for name, ok in checks.items():
        print(f"  check: {name}: {ok}")
    computed["strained"] = strained
    problems = compare(strained=True, computed=computed)
    print("\n".join(problems) or "the stored constants agree")
    return problems


if __name__ == "__main__":
    sys.exit(1 if main(quick="--quick" in sys.argv, degree5="--degree5" in sys.argv) else 0)
