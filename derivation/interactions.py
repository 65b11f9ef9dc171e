"""Coefficients of the complete first-reflection coupling of the swimmer, derived exactly.

Run by ``make derive``. Three single-body problems, each solved with the machinery of
``shape_modes`` (exterior Stokes flow) and ``elastic_sphere`` (the solid):

- ``strain_translation(n)``: a force-free rigid body ``r = 1 + a P_n`` in the axisymmetric pure strain
  ``v = E_zz (-x/2, -y/2, z)`` translates at ``U = G_n a E_zz + O(a^2)`` (domain perturbation);
- ``stresslet(n)``: the far field ``r^2 v_r -> K_n a (3 C^2 - 1)`` of the unit shape-mode flow;
- ``ambient_deformation(order)``: the O(eps) shape of the elastic sphere B (force-free part) in the flow
  of a rigid sphere A with unit force a distance L behind it, Taylor-expanded about B to cubic order,
  as ``{Legendre degree: Laurent polynomial in L}``, exact through ``1/L^4``; also B's Faxen velocity.
"""

from __future__ import annotations

import sys
from pathlib import Path

import sympy as sp

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import elastic_sphere as solid
from shape_modes import C, derive_rigid, pressure, r, solve_flow

L = sp.Symbol("L", positive=True)
P = sp.legendre


def strain_translation(n: int):
    """``G_n``: velocity per ``a E_zz`` of the force-free body ``r = 1 + a P_n`` in pure strain."""
    # O(a^0): the sphere at rest in the strain; disturbance with v_d = -v_strain on r = 1.
    strain_r, strain_th = r * P(2, C), -sp.Rational(3, 2) * r * C  # (v_r, v_theta/sin) of the strain
    d_r, d_th, _ = solve_flow(
        lambda U: -P(2, C), lambda U: sp.Rational(3, 2) * C, 4, unknown_translation=False
    )
    slope_r = sp.diff(strain_r + d_r, r).subs(r, 1)
    slope_th = sp.diff(strain_th + d_th, r).subs(r, 1)
    # O(a): v1 + a P_n d(v0)/dr = U e_z on r = 1, no Stokeslet (force-free).
    _, _, U = solve_flow(lambda U: U * C - P(n, C) * slope_r, lambda U: -U - P(n, C) * slope_th, n + 5, True)
    return sp.nsimplify(U)


def stresslet(velocity_r) -> sp.Rational:
    """``K`` in ``r^2 v_r -> K (3 C^2 - 1)`` for a velocity given as a sympy expression in r and C."""
    far = sp.expand(sp.limit(sp.expand(velocity_r * r**2), r, sp.oo))
    K = sp.Poly(far, C).coeff_monomial(C**2) / 3
    assert sp.expand(far - K * (3 * C**2 - 1)) == 0, far
    return K


def _taylor(expr, degree):
    """Taylor polynomial of ``expr(x, y, z)`` about the origin, through total degree ``degree``."""
    X = (solid.x, solid.y, solid.z)
    origin = {v: 0 for v in X}
    out = 0
    for i in range(degree + 1):
        for j in range(degree + 1 - i):
            for k in range(degree + 1 - i - j):
                derivative = sp.diff(expr, X[0], i, X[1], j, X[2], k).subs(origin)
                out += (
                    sp.simplify(derivative)
                    * X[0] ** i
                    * X[1] ** j
                    * X[2] ** k
                    / (sp.factorial(i) * sp.factorial(j) * sp.factorial(k))
                )
    return sp.expand(out)


def ambient_deformation(degree: int = 3, keep: int = 4):
    """B's O(eps) response (per eps f_A) to A's rigid flow, A at -L e_z; Taylor degree ``degree``.

    Returns ``(shape, faxen)``: ``shape`` maps Legendre degree -> coefficient of the O(eps) surface
    shape ``s^(1) = u_r`` on r = 1 (a Laurent polynomial in L, terms through ``L^-keep``), and ``faxen``
    is B's force-free translation in that flow (through ``L^-keep``). Every step is linear in the
    ambient flow, so each power of 1/L is solved on its own, in rational arithmetic.
    """
    v_r, v_th, p = derive_rigid()
    # A's field, Cartesian about A, moved to A = -L e_z; then about B (the origin) as a Taylor polynomial.
    vA = solid.cartesian_from_spherical(v_r, v_th).subs(solid.z, solid.z + L)
    pA = p.subs({r: solid.RADIUS, C: solid.z / solid.RADIUS}).subs(solid.z, solid.z + L)
    ambient_v = vA.applyfunc(lambda e: _truncate(_taylor(e, degree), keep))
    ambient_p = _truncate(_taylor(pA, degree), keep)
    h = sp.Symbol("h")
    shape, faxen = {}, sp.Integer(0)
    for k in range(1, keep + 1):
        v_k = ambient_v.applyfunc(lambda e: sp.expand(e.subs(L, 1 / h)).coeff(h, k))
        p_k = sp.expand(ambient_p.subs(L, 1 / h)).coeff(h, k)
        if v_k == sp.zeros(3, 1) and p_k == 0:
            continue
        modes, U = _rigid_then_elastic(v_k, p_k, degree)
        faxen += U / L**k
        for n, c in modes.items():
            shape[n] = shape.get(n, 0) + c / L**k
    return {n: c for n, c in shape.items() if c != 0}, faxen


def _rigid_then_elastic(ambient_v, ambient_p, degree):
    """Force-free rigid sphere in an ambient polynomial Stokes flow, then the O(eps) solid response."""
    a, b = solid.vector_on_sphere(ambient_v)
    a, b = a.subs(solid.z, C), b.subs(solid.z, C)
    top = degree + 4
    d_r, d_th, U = solve_flow(lambda U: U * C - (a + b * C), lambda U: -U + b, top, unknown_translation=True)
    disturbance = solid.Fluid.from_spherical(d_r, d_th, pressure(d_r, d_th, top), U)
    total = solid.Fluid(ambient_v + disturbance.velocity, ambient_p + disturbance.pressure, U)
    u1, _ = solid.solve_solid([None], [None], [total], 1, "piola", body_force=False, degree=degree + 2)
    radial = solid.on_sphere(sum(u1[i] * (solid.x, solid.y, solid.z)[i] for i in range(3)))
    return solid.legendre_coefficients(radial.subs(solid.z, C)), U


def _truncate(expr, keep):
    """Drop powers of 1/L beyond ``L^-keep`` (the Taylor degree leaves them incomplete)."""
    expr = sp.expand(expr)
    return sum(
        (
            term
            for term in sp.Add.make_args(expr)
            if sp.degree(term.subs(L, 1 / sp.Symbol("h")), sp.Symbol("h")) <= keep
        ),
        sp.Integer(0),
    )


def squirmer():
    """``(v_r, v_theta/sin, U)`` of a force-free sphere whose surface slips at ``sin(theta) e_theta``."""
    return solve_flow(lambda U: U * C, lambda U: -U + 1, 3, unknown_translation=True)


def compare(ambient: bool = True) -> list[str]:
    """Differences between these derivations and ``elastoswim.constants`` (empty when they agree)."""
    from shape_modes import to_poly

    from elastoswim import constants

    problems = []
    for n, G in constants.STRAIN_TRANSLATION.items():
        if strain_translation(n) != sp.Rational(G.numerator, G.denominator):
            problems.append(f"G_{n} = {strain_translation(n)} differs from {G}")
    v_r, v_th, U = squirmer()
    if (to_poly(v_r), to_poly(v_th)) != (constants.SQUIRMER_VR, constants.SQUIRMER_VTH) or U != sp.Rational(
        2, 3
    ):
        problems.append(f"squirmer field differs: {v_r}, {v_th}, U = {U}")
    if ambient:
        shape, faxen = ambient_deformation()
        stored = sum(
            sp.Rational(c.numerator, c.denominator) * L**m for m, c in constants.AMBIENT_SHAPE2.items()
        )
        if sp.expand(shape.get(2, 0) - stored) != 0:
            problems.append(f"B's P2 shape in A's flow {shape.get(2)} differs from {stored}")
        if sp.expand(faxen - (sp.Rational(3, 2) / L - 1 / L**3)) != 0:
            problems.append(f"B's Faxen velocity in A's flow {faxen} is not Rotne-Prager")
    return problems


if __name__ == "__main__":
    for n in (1, 2, 3):
        print(f"G_{n} =", strain_translation(n))
    shape, faxen = ambient_deformation()
    print("B's Faxen velocity in A's flow:", faxen)
    print("B's O(eps) shape in A's flow, per eps f_A (Legendre degree: coefficient):", shape)
    problems = compare()
    print("\n".join(problems) or "the coupling coefficients agree with elastoswim.constants")
    sys.exit(1 if problems else 0)
