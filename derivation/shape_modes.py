"""Derive the exact Stokes flows of ``constants.SHAPE_MODES`` (and the rigid sphere) with sympy.

Run ``make derive`` (or ``python derivation/shape_modes.py``): it re-derives every field and checks
it, coefficient by coefficient, against ``elastoswim.constants``; exit status 1 on any difference.

Method. Exterior axisymmetric Stokes flow from the stream function
``psi = sum_n (A_n r^(1-n) + B_n r^(3-n)) G_n(C)`` (Gegenbauer G_n, Happel & Brenner 4-23), with
``v_r = psi_C / r^2`` and ``v_theta = psi_r / (r sin)``. For a unit shape mode ``r = 1 + P_l`` the
no-slip data on r = 1 are ``v = U e_z - P_l dv^(0)/dr`` with ``dv^(0)/dr = (3/2) sin e_theta``; U is
fixed by the absence of a Stokeslet (``B_2 = 0``: the force on the sphere is prescribed). The
pressure is the decaying harmonic ``sum_l c_l r^-(l+1) P_l`` that satisfies ``grad p = Lap v``.
"""

from __future__ import annotations

import sys
from fractions import Fraction
from pathlib import Path

import sympy as sp

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from elastoswim import constants
from elastoswim._poly import Poly

r, C, theta = sp.symbols("r C theta", positive=True)


def gegenbauer(n):
    return sp.expand((sp.legendre(n - 2, C) - sp.legendre(n, C)) / (2 * n - 1))


def _velocity(psi):
    v_r = sp.expand(sp.diff(psi, C) / r**2)
    v_th_over_sin = sp.expand(sp.cancel(sp.diff(psi, r) / (r * (1 - C**2))))
    return v_r, v_th_over_sin


def _coefficients(expr):
    return sp.Poly(sp.expand(expr), C).all_coeffs()


def solve_flow(data_r, data_th_over_sin, top, unknown_translation):
    """Stokeslet-free exterior flow with ``v_r = data_r`` and ``v_theta/sin = data_th`` on r = 1."""
    A = sp.symbols(f"A2:{top + 1}")
    B = sp.symbols(f"B2:{top + 1}")
    U = sp.Symbol("U")
    psi = sum(
        (A[i] * r ** (1 - n) + B[i] * r ** (3 - n)) * gegenbauer(n) for i, n in enumerate(range(2, top + 1))
    )
    v_r, v_th = _velocity(psi)
    equations = _coefficients(v_r.subs(r, 1) - data_r(U)) + _coefficients(
        v_th.subs(r, 1) - data_th_over_sin(U)
    )
    unknowns = list(A) + list(B)
    if unknown_translation:
        equations.append(B[0])
        unknowns.append(U)
    (solution,) = sp.solve(equations, unknowns, dict=True)
    return sp.expand(v_r.subs(solution)), sp.expand(v_th.subs(solution)), solution.get(U, sp.Integer(0))


def pressure(v_r, v_th_over_sin, top):
    """The decaying harmonic pressure with ``grad p = Lap v`` (checked in both components)."""
    s = sp.sin(theta)
    vr = v_r.subs(C, sp.cos(theta))
    vt = v_th_over_sin.subs(C, sp.cos(theta)) * s

    def lap(g):
        return sp.diff(r**2 * sp.diff(g, r), r) / r**2 + sp.diff(s * sp.diff(g, theta), theta) / (r**2 * s)

    lap_r = lap(vr) - 2 * vr / r**2 - 2 / (r**2 * s) * sp.diff(vt * s, theta)
    lap_t = lap(vt) + 2 / r**2 * sp.diff(vr, theta) - vt / (r**2 * s**2)
    c = sp.symbols(f"c0:{top + 1}")
    p = sum(c[l] * r ** (-(l + 1)) * sp.legendre(l, sp.cos(theta)) for l in range(top + 1))
    residual_r = sp.simplify(sp.expand_trig(sp.diff(p, r) - lap_r))
    (solution,) = sp.solve(
        [
            residual_r.subs({r: rv, theta: tv})
            for rv in (1, 2, 3)
            for tv in (sp.pi / 3, sp.pi / 4, sp.pi / 5, sp.pi / 7)
        ],
        c,
        dict=True,
    )
    p = p.subs(solution)
    assert sp.simplify(sp.diff(p, r) - lap_r) == 0
    assert sp.simplify(sp.diff(p, theta) / r - lap_t) == 0
    return sp.expand(sp.expand_trig(p).subs(sp.cos(theta), C))


def to_poly(expr) -> Poly:
    """A sympy polynomial in C and (1/)r to an exact ``Poly``."""
    terms = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        coefficient, rest = term.as_coeff_Mul()
        powers = rest.as_powers_dict()
        key = (int(powers.get(r, 0)), int(powers.get(C, 0)))
        assert set(powers) <= {r, C, sp.Integer(1)}, term
        terms[key] = terms.get(key, Fraction(0)) + Fraction(int(coefficient.p), int(coefficient.q))
    return Poly(terms)


def derive_rigid():
    """Sympy ``(v_r, v_theta/sin, p)`` of the rigid unit sphere moving at e_z."""
    v_r, v_th, _ = solve_flow(lambda U: C, lambda U: sp.Integer(-1), 2, unknown_translation=False)
    return v_r, v_th, pressure(v_r, v_th, 2)


def derive():
    """Return ``{"rigid": (v_r, v_th, p), l: (v_r, v_th, p, U)}`` as exact Polys."""
    fields = {"rigid": tuple(to_poly(e) for e in derive_rigid())}
    for degree in (1, 2, 3):
        v_r, v_th, U = solve_flow(
            lambda U: U * C,
            lambda U, d=degree: -U - sp.Rational(3, 2) * sp.legendre(d, C),
            degree + 2,
            unknown_translation=True,
        )
        fields[degree] = (
            to_poly(v_r),
            to_poly(v_th),
            to_poly(pressure(v_r, v_th, degree + 2)),
            Fraction(str(U)),
        )
    return fields


def compare(fields) -> list[str]:
    """Differences between a derivation and ``elastoswim.constants`` (empty when they agree)."""
    problems = []
    if fields["rigid"] != (constants.RIGID_VR, constants.RIGID_VTH, constants.RIGID_P):
        problems.append("rigid sphere field differs")
    for degree, mode in constants.SHAPE_MODES.items():
        stored = (mode.velocity_r, mode.velocity_theta, mode.pressure, mode.translation)
        if fields[degree] != stored:
            problems.append(f"shape mode P{degree} differs: derived {fields[degree]}")
    return problems


if __name__ == "__main__":
    derived = derive()
    for key, value in derived.items():
        print(key, *value, sep="\n  ")
    problems = compare(derived)
    print("\n".join(problems) or "all fields agree with elastoswim.constants")
    sys.exit(1 if problems else 0)
