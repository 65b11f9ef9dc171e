"""Derive the linear dynamics (relaxation times, transfer functions) of the elastic sphere with sympy.

Run ``python derivation/dynamic_response.py``: it derives every field exactly, checks each one, prints
the results as ``fractions.Fraction`` and compares them with ``EXPECTED`` below; exit status 1 on any
difference. (No jax: nothing from ``elastoswim`` is imported.)

Method. The incompressible linear solid (``Lap u - grad p_s = -b``, ``div u = 0``, stresses over G) and
the Stokes fluid (``Lap v = grad p``, stresses over mu) obey the same equations, so both are built from
the axisymmetric stream function ``psi = (A r^a + B r^(a+2)) G_(l+1)(C)`` (Gegenbauer, as in
``shape_modes``; ``a = l + 1`` inside, ``a = -l`` outside) with ``v_r = psi_C/r^2``,
``v_theta = psi_r/(r sin)`` and the harmonic pressure ``c r^l P_l`` (inside) or ``c r^-(l+1) P_l``
(outside) solved from ``grad p = Lap v``. For the surface field ``a_r P_l e_r + a_t dP_l/dtheta e_theta``
the traction on r = 1 is ``t_r P_l e_r + t_t dP_l/dtheta e_theta``: this gives 2x2 Dirichlet-to-Neumann
matrices ``M_int`` (solid, per G) and ``M_E`` (fluid, per mu; ``M_ext = -M_E`` is the dissipative one).
Every field is checked symbolically: PDEs, incompressibility, boundary data, decay outside.
Traction continuity ``G M_int u = mu M_E (U e_z + du/dt) + forcing`` gives, for l >= 2, the
relaxation times ``tau = kappa mu/G`` (``kappa eps`` in model time) from ``M_ext a = kappa M_int a``;
for l = 1 the force on the sphere is prescribed and the translation U is a separate unknown.
"""

from __future__ import annotations

import sys
from fractions import Fraction

import sympy as sp

r, th = sp.symbols("r theta", positive=True)
s, eps, nu, t, x = sp.symbols("s epsilon nu t x", positive=True)  # s = i omega (Laplace variable)
C, S = sp.cos(th), sp.sin(th)
_c, _s = sp.symbols("c_ s_")
HALF = sp.Rational(1, 2)
GENERIC = {sp.cos(th): sp.Rational(1, 3), sp.sin(th): 2 * sp.sqrt(2) / 3}  # a generic angle


def is_zero(expr) -> bool:
    """Exact zero test for rational functions of r, sin, cos (reduced modulo sin^2 + cos^2 = 1)."""
    e = sp.expand(sp.expand(sp.expand_trig(expr)).subs({sp.sin(th): _s, sp.cos(th): _c}) * (r * _s) ** 12)
    assert e.is_polynomial(r, _s, _c), e  # the denominators are powers of r and sin only
    return sp.expand(sp.rem(e, _s**2 + _c**2 - 1, _s)) == 0


def P(l):
    return sp.legendre(l, C)


def dP(l):
    return sp.diff(P(l), th)


def lap(g):
    return sp.diff(r**2 * sp.diff(g, r), r) / r**2 + sp.diff(S * sp.diff(g, th), th) / (r**2 * S)


def vector_laplacian(vr, vt):
    return (
        lap(vr) - 2 * vr / r**2 - 2 / (r**2 * S) * sp.diff(vt * S, th),
        lap(vt) + 2 / r**2 * sp.diff(vr, th) - vt / (r**2 * S**2),
    )


def divergence(vr, vt):
    return sp.diff(r**2 * vr, r) / r**2 + sp.diff(S * vt, th) / (r * S)


def traction(vr, vt, p):
    """``(sigma_rr, sigma_rtheta)`` of ``sigma = -p I + grad v + grad v^T``."""
    return -p + 2 * sp.diff(vr, r), r * sp.diff(vt / r, r) + sp.diff(vr, th) / r


def coefficients(f_r, f_t, l):
    """``(c_r, c_t)`` with ``(f_r, f_t) = (c_r P_l, c_t dP_l/dtheta)`` on r = 1 (checked exactly)."""
    c_r, c_t = (
        sp.radsimp(sp.expand(sp.expand_trig(f.subs(r, 1)).subs(GENERIC) / sp.expand_trig(g).subs(GENERIC)))
        for f, g in ((f_r, P(l)), (f_t, dP(l)))
    )
    assert is_zero(f_r.subs(r, 1) - c_r * P(l)) and is_zero(f_t.subs(r, 1) - c_t * dP(l))
    return c_r, c_t


def stokes_field(l, inside, a_r, a_t, body=0):
    """The regular (inside) or decaying (outside) solution with surface data ``(a_r, a_t)`` on r = 1.

    ``body`` is the uniform body force ``b e_z`` (inside only): ``Lap u - grad p + b e_z = 0``; its
    particular solution is ``u = 0``, ``p = b z``. Returns ``(v_r, v_theta, p)``.
    """
    A, B, c = sp.symbols("A B c")
    power = l + 1 if inside else -l
    radial = A * r**power + B * r ** (power + 2)
    # psi = radial(r) G_(l+1)(C), G_(l+1) = (1 - C^2) P_l'(C)/(l(l+1)), so G' = -P_l, G/sin = -dP_l/(l(l+1)).
    vr = -radial * P(l) / r**2
    vt = -sp.diff(radial, r) * dP(l) / (r * l * (l + 1))
    equations = [sp.cancel(vr.subs(r, 1) / P(l)) - a_r, sp.cancel(vt.subs(r, 1) / dP(l)) - a_t]
    solution = sp.solve(equations, [A, B], dict=True)[0]
    vr, vt = (sp.expand(v.subs(solution)) for v in (vr, vt))
    p = c * (r**l if inside else r ** (-l - 1)) * P(l)
    lap_r, lap_t = vector_laplacian(vr, vt)
    residual = sp.expand_trig((sp.diff(p, r) - lap_r).subs(r, 1)).subs(GENERIC)
    p = sp.expand(p.subs(c, sp.solve(residual, c)[0]) + body * r * C)
    # Checks: momentum (both components), incompressibility, boundary data, decay outside.
    assert is_zero(sp.diff(p, r) - lap_r - body * C) and is_zero(sp.diff(p, th) / r - lap_t + body * S)
    assert is_zero(divergence(vr, vt))
    assert is_zero(vr.subs(r, 1) - a_r * P(l)) and is_zero(vt.subs(r, 1) - a_t * dP(l))
    if not inside:
        for field in (vr, vt, p):  # a rational function of r at a generic angle, decaying
            numerator, denominator = sp.fraction(sp.cancel(sp.expand_trig(field).subs(GENERIC)))
            assert sp.degree(numerator, r) < sp.degree(denominator, r)
    return vr, vt, p


def dtn(l, inside):
    """2x2 matrix: ``(a_r, a_t) -> (t_r, t_t)`` on r = 1."""
    a_r, a_t = sp.symbols("a_r a_t")
    t_r, t_t = coefficients(*traction(*stokes_field(l, inside, a_r, a_t)), l)
    return sp.Matrix([[sp.diff(v, a) for a in (a_r, a_t)] for v in (t_r, t_t)])


def ball_average_z(vr, vt):
    """``(1/V) int_ball u_z dV`` (the centroid displacement)."""
    c = sp.Symbol("c")  # cos(theta); sin(theta) d theta = -dc
    integrand = sp.expand(
        sp.expand_trig((vr * C - vt * S) * r**2).subs({sp.sin(th): sp.sqrt(1 - c**2), sp.cos(th): c})
    )
    assert not integrand.has(th), integrand
    return 2 * sp.pi * sp.integrate(integrand, (c, -1, 1), (r, 0, 1)) * 3 / (4 * sp.pi)


def periodic_lag(forcing, tau):
    """The periodic solution of ``tau y' + y = forcing`` for forcing in the harmonics nu, 2 nu."""
    basis = [trig(k * nu * t) for k in (1, 2) for trig in (sp.cos, sp.sin)]
    unknowns = sp.symbols("q0:4")
    y = sum(c * b for c, b in zip(unknowns, basis, strict=True))
    ode = sp.expand(tau * sp.diff(y, t) + y - forcing)
    (solution,) = sp.solve([ode.coeff(b) for b in basis], unknowns, dict=True)
    return y.subs(solution)


def cycle_mean(expr):
    """Mean over the period 2 pi/nu of a trigonometric polynomial in nu t: its constant Fourier term."""
    phase = sp.Symbol("phase", real=True)
    terms = sp.Add.make_args(sp.expand(sp.expand(expr).subs(t, phase / nu).rewrite(sp.exp)))
    return sp.simplify(sum(term for term in terms if not term.has(phase)))


def fr(v):
    return Fraction(int(sp.numer(v)), int(sp.denom(v)))


# The derived values (printed by main, compared here): kappa = tau G/mu, so tau = kappa eps in model time.
EXPECTED = {
    "kappa_1 (l = 1, sliding; force prescribed)": Fraction(2, 3),
    "kappa_2 (l = 2, homogeneous strain D.x, (1, 1/2))": Fraction(3, 2),
    "kappa_2' (l = 2, shape (1, -1/3))": Fraction(16, 19),
    "kappa_3 (l = 3, shape (1, -1/4))": Fraction(10, 11),
    "kappa_3' (l = 3, shape (1, 1/3))": Fraction(19, 16),
}


def main() -> int:
    results = {}
    mats = {}
    for l in (1, 2, 3):
        M_int, M_E = dtn(l, True), dtn(l, False)
        W = sp.diag(1, l * (l + 1))  # surface L2 weights of the two basis fields
        assert (W * M_int).is_symmetric() and (W * M_E).is_symmetric()  # reciprocity
        mats[l] = (M_int, -M_E)
        print(f"l = {l}: M_int = {M_int.tolist()}, M_ext = {(-M_E).tolist()}")

    # --- l = 2, 3: generalised eigenproblem M_ext a = kappa M_int a.
    kappa = sp.Symbol("kappa")
    for l in (2, 3):
        M_int, M_ext = mats[l]
        roots = sp.solve(sp.det(M_ext - kappa * M_int), kappa)
        for k in roots:
            vec = (M_ext - k * M_int).nullspace()[0]
            print(f"  l = {l}: kappa = {k} ~ {float(k):.6f}, shape (a_r, a_t) = {list(vec / vec[0])}")
        results[l] = sorted(roots, key=float)
    assert set(results[2]) == {sp.Rational(3, 2), sp.Rational(16, 19)}
    # Both maps are diagonal on the two harmonic-gradient shapes: grad(r^l P_l) (a_t = 1/l, interior
    # potential; l = 2: D.x) and grad(r^-(l+1) P_l) (a_t = -1/(l+1); l = 1: the sliding mode mod translation).
    for l in (1, 2, 3):
        M_int, M_ext = mats[l]
        inner, outer = sp.Matrix([1, sp.Rational(1, l)]), sp.Matrix([1, -sp.Rational(1, l + 1)])
        assert (
            M_int * inner == 2 * (l - 1) * inner
            and M_ext * inner == sp.Rational(2 * l * l + 1, l + 1) * inner
        )
        assert (
            M_int * outer == sp.Rational(2 * l * l + 4 * l + 3, l) * outer
            and M_ext * outer == 2 * (l + 2) * outer
        )
        if l > 1:
            assert set(results[l]) == {
                sp.Rational(2 * l * l + 1, 2 * (l * l - 1)),
                sp.Rational(2 * l * (l + 2), 2 * l * l + 4 * l + 3),
            }
    homogeneous = sp.Matrix([1, HALF])  # l = 2 inner: M_int -> 2, M_ext -> 3, kappa_2 = 3/2

    # --- (i) by construction: rigid sphere in pure strain E.x, exterior W.x, interior D.x.
    strain = (r * P(2), r / 2 * dP(2), sp.Integer(0))  # E.x for E = diag(-1/2, -1/2, 1)
    assert all(is_zero(v) for v in vector_laplacian(*strain[:2])) and is_zero(divergence(*strain[:2]))
    disturbance = stokes_field(2, False, -1, -HALF)
    total = [a + b for a, b in zip(strain, disturbance, strict=True)]
    assert is_zero(total[0].subs(r, 1)) and is_zero(total[1].subs(r, 1))  # rigid sphere at rest
    assert coefficients(*traction(*total), 2) == (5, sp.Rational(5, 2))  # 5 mu E.n
    exterior = stokes_field(2, False, 1, HALF)
    assert coefficients(*traction(*exterior), 2) == (-3, -sp.Rational(3, 2))  # -3 mu W.n
    interior = stokes_field(2, True, 1, HALF)
    assert all(
        is_zero(a - b) for a, b in zip(interior, strain, strict=True)
    )  # the interior solution is D.x, p = 0
    assert coefficients(*traction(*interior), 2) == (2, 1)  # 2 G D.n
    # Strain forcing: M_int a = eps (5 E (1, 1/2) + M_E s a), a = delta (1, 1/2).
    delta, E = sp.symbols("delta E")
    balance = mats[2][0] * delta * homogeneous - eps * (
        5 * E * homogeneous - mats[2][1] * s * delta * homogeneous
    )
    H2 = sp.simplify(sp.solve(balance[0], delta)[0] / (sp.Rational(5, 2) * eps * E))
    assert (
        sp.simplify(balance[1] - balance[0] / 2) == 0
        and sp.simplify(H2 - 1 / (1 + sp.Rational(3, 2) * eps * s)) == 0
    )
    print(f"  (i) strain mode: delta_2 = (5/2) eps E_zz * {H2}; kappa_2 = 3/2 confirmed by construction")

    # --- (ii) l = 1 under the uniform body force (9/2) eps f e_z, force prescribed; gauge a_r = 0.
    assert ball_average_z(*stokes_field(1, True, 0, 1)[:2]) == 0  # a_r = 0 is the centroid gauge
    assert ball_average_z(*stokes_field(1, True, 1, 0)[:2]) == 1
    f, a_t, U = sp.symbols("f a_t U")
    M_int, M_ext = mats[1]
    body_traction = sp.Matrix([-sp.Rational(9, 2) * eps * f, 0])  # of the particular solution p = b z
    w = U * sp.Matrix([1, 1]) + s * sp.Matrix([0, a_t])  # fluid velocity on r = 1: U e_z + du/dt
    eqs = M_int * sp.Matrix([0, a_t]) + body_traction + eps * M_ext * w
    sol = sp.solve(list(eqs), [a_t, U], dict=True)[0]
    H_slip = sp.simplify(sol[a_t] / f)
    H_U = sp.simplify(sol[U] / f)
    slip_B1 = sp.simplify(-s * sol[a_t] / f)  # w = U (1, 1) + (0, -B1): B1 sin(theta) e_theta slip
    print(f"  (ii) l = 1: a_t/f = {H_slip}, U/f = {H_U}, B1/f = {slip_B1}")
    k1 = sp.Rational(2, 3)
    assert sp.simplify(H_slip + eps / (2 * (1 + k1 * eps * s))) == 0
    assert sp.simplify(H_U - (1 + eps * s / 3 / (1 + k1 * eps * s))) == 0
    series = sp.series(H_U.subs(s, x / eps), x, 0, 3).removeO()
    assert sp.expand(series - (1 + x / 3 - 2 * x**2 / 9)) == 0  # U = f + eps f'/3 - (2/9) eps^2 f'' + ...
    assert sp.limit(H_U, s, sp.oo) == sp.Rational(3, 2)  # nu eps >> 1: tangentially stress-free (bubble) drag
    (kappa_1,) = sp.solve(sp.denom(sp.together(H_U)).subs(s, -1 / (kappa * eps)), kappa)  # the pole
    assert kappa_1 == k1 == sp.solve(sp.det(M_ext - kappa * M_int), kappa)[0]  # = the bare l = 1 eigenvalue
    # Quasi-static interior field under the body force: u = eps f [(z/2) x + (1/2 - r^2) e_z], p = -eps f z/2.
    qs = stokes_field(1, True, 0, sol[a_t].subs(s, 0), body=sp.Rational(9, 2) * eps * f)
    closed = (eps * f * (1 - r**2) * C / 2, eps * f * (r**2 - HALF) * S, -eps * f * r * C / 2)
    assert all(is_zero(a - b) for a, b in zip(qs, closed, strict=True))
    t_qs = sp.Matrix(coefficients(*traction(*qs), 1))
    assert sp.simplify(t_qs + eps * M_ext * sp.Matrix([f, f])) == sp.zeros(
        2, 1
    )  # = eps x Stokes drag traction
    print("  (ii) quasi-static: u = eps f [(z/2) x + (1/2 - r^2) e_z], p_s = -eps f z/2 (centroid gauge)")

    # --- 3. Frequency response of the mean velocity: tau_2 delta' + delta = delta_qs.
    k2 = sp.Rational(3, 2)
    Gx = 1 / (1 + (k2 * x) ** 2)
    assert Gx.subs(x, 0) == 1 and sp.diff(Gx, x).subs(x, 0) == 0
    assert sp.limit(Gx * (k2 * x) ** 2, x, sp.oo) == 1
    L = sp.Symbol("L", positive=True)
    a1, b1, a2, b2 = sp.symbols("a1 b1 a2 b2", real=True)
    f_t = a1 * sp.cos(nu * t) + b1 * sp.sin(nu * t) + a2 * sp.cos(2 * nu * t) + b2 * sp.sin(2 * nu * t)
    harmonics = ((1, a1, b1), (2, a2, b2))
    f_B = -f_t  # f_A = f, f_B = -f, orientation s = +1
    delta_t = periodic_lag(
        -sp.Rational(15, 4) * eps * f_t / L**2, k2 * eps
    )  # tau_2 delta' + delta = delta_qs
    Ubar = cycle_mean(f_B * delta_t / 5 / 2)  # <(U_A + U_B)/2>: the mobility term f_B delta_2/5 of U_B
    lag_mean = {
        k: sum((a**2 + b**2) / 2 / (1 + (n * nu * k * eps) ** 2) for n, a, b in harmonics) for k in (k1, k2)
    }
    assert sp.simplify(Ubar - sp.Rational(3, 8) * eps / L**2 * lag_mean[k2]) == 0
    print(
        "  3. Ubar = (3/8)(eps/L^2) sum_k (a_k^2 + b_k^2)/2 / (1 + (k nu (3/2) eps)^2)  [checked, k = 1, 2]"
    )
    # The sliding mode at fixed L: U_B gains w = f_B (H_U - 1), i.e. (1 + kappa_1 eps d/dt) w = (eps/3) f_B',
    # linear in f with H_U(0) = 1: cycle mean zero. With the first-reflection Stokeslets, g(L) = 3/(2L) - 1/L^3,
    # U_A + U_B = (f_A + f_B)(1 + g(L)) + w = w for any L(t): Ubar is unchanged at leading order in 1/L.
    assert sp.simplify(H_U.subs(s, 0)) == 1
    # The drift of L: dL/dt = U_B - U_A = (f_B - f_A)(1 - g(L)) + f_B delta/5 + w, L = L0 + dL(t), dL' = w.
    dL = periodic_lag(eps * f_B / 3, k1 * eps)  # integral of w (w = d/dt of the lagged (eps/3) f_B)
    g_slope = sp.diff(3 / (2 * L) - 1 / L**3, L)
    drift = cycle_mean(-(f_B - f_t) * g_slope * dL + f_B * delta_t / 5)
    claim = eps / L**2 * (sp.Rational(3, 4) * lag_mean[k2] + lag_mean[k1])
    assert (
        sp.simplify(sp.expand(drift - claim).subs(L, 1 / x).series(x, 0, 3).removeO()) == 0
    )  # leading 1/L^2
    print(
        "  3. d<L>/dt = (eps/L^2) sum_k (a_k^2+b_k^2)/2 [(3/4)/(1 + (k nu 3 eps/2)^2) + 1/(1 + (k nu 2 eps/3)^2)]"
    )

    values = [kappa_1, k2, *(k for k in results[2] if k != k2), *results[3]]
    derived = dict(zip(EXPECTED, (fr(v) for v in values), strict=True))
    for name, value in derived.items():
        print(f"{name}: {value!r}")
    problems = [f"{k}: derived {derived[k]}, expected {v}" for k, v in EXPECTED.items() if derived[k] != v]
    print("\n".join(problems) or "all derived values agree with EXPECTED")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
