"""Solve the elastic sphere order by order in eps, exactly, with sympy.

Run ``make derive`` (or ``python derivation/elastic_sphere.py``). The problem, in material coordinates X
of the reference unit sphere (solid scaling: stresses over the shear modulus; f = 1, each order
scales as a power of f):

- incompressible neo-Hookean solid, ``sigma = -p I + F F^T - I``, ``F = I + Grad u``, ``det F = 1``;
- momentum balance ``Div_X P + b = 0`` with the first Piola stress ``P = sigma cof F = F - (p + 1) F^-T``
  and ``b = (9/2) eps f e_z`` (docs/physics.md section 1.1);
- traction continuity per reference area on |X| = 1: ``P N = eps sigma_f(X + u) F^-T N`` (Nanson),
  the fluid stress taken at the deformed point;
- exterior Stokes flow with no-slip on the deformed surface, ``v(X + u(X)) = U e_z`` on |X| = 1, and no
  Stokeslet beyond order 0 (the force is prescribed), which fixes U at each order;
- gauge: B's centroid at the origin, ``int_ball u dV = 0`` (det F = 1, so this is the deformed centroid).

Order n of the solid needs the fluid up to order n - 1; order n of the fluid needs u up to order n.
``balance="paper"`` swaps in the paper's formulation (material divergence of the Cauchy stress; traction
``sigma N = eps sigma_f(X) N`` on the reference sphere at orders 1-2 and the printed s^(2)-perturbed
rr and r-theta conditions at order 3; the paper's gauge ``u^(3)(0) = -(45/38) f^3 e_z``): it reproduces
every printed solid field and shape, which shows where the published numbers come from.
"""

from __future__ import annotations

import sys
from fractions import Fraction
from functools import cache
from pathlib import Path

import sympy as sp

sys.path.insert(0, str(Path(__file__).resolve().parent))

from shape_modes import C as C_sym
from shape_modes import derive_rigid, pressure, solve_flow, to_poly
from shape_modes import r as r_sym

x, y, z = sp.symbols("x y z", real=True)
XYZ = (x, y, z)
RADIUS = sp.sqrt(x**2 + y**2 + z**2)
E_Z = sp.Matrix([0, 0, 1])
BODY_FORCE = sp.Rational(9, 2)
# The paper's gauge of the O(eps^3) displacement, u^(3)(0) = -(45/38) f^3 e_z (docs/physics.md section 1.3).
PAPER_CENTRE_DISPLACEMENT3 = sp.Rational(-45, 38)
ORDERS = 3


# ----------------------------------------------------------------------------- helpers


def grad_vector(u):
    return sp.Matrix(3, 3, lambda i, j: sp.diff(u[i], XYZ[j]))


def div_tensor(P):
    return sp.Matrix(3, 1, lambda i, _: sum(sp.diff(P[i, j], XYZ[j]) for j in range(3)))


def meridian(expr):
    """Restrict to the half-plane y = 0 (axisymmetry makes it enough)."""
    return sp.expand(expr.subs(y, 0))


def on_sphere(expr):
    """A scalar on |X| = 1 as a polynomial in z = cos(theta)."""
    s = sp.sqrt(1 - z**2)
    return sp.expand(sp.simplify(sp.expand(meridian(expr).subs(x, s))))


def vector_on_sphere(v):
    """``(a, b)`` with ``v = a X + b e_z`` on |X| = 1, polynomials in z."""
    s = sp.sqrt(1 - z**2)
    a = sp.expand(sp.simplify(sp.expand(meridian(v[0]).subs(x, s)) / s))
    b = sp.expand(on_sphere(v[2]) - a * z)
    return a, b


def polynomial_equations(expr, variables):
    return [c for c in sp.Poly(sp.expand(expr), *variables).coeffs() if c != 0]


def series_product(a, b, order, zero):
    """``[a * b]^(order)`` for eps-series stored as lists (index = order)."""
    return sum((a[i] * b[order - i] for i in range(order + 1)), zero)


def cartesian_from_spherical(v_r, v_th_over_sin):
    """Sympy ``v = alpha x + beta e_z`` from ``(v_r, v_theta/sin)`` given in r and C."""
    sub = {r_sym: RADIUS, C_sym: z / RADIUS}
    radial, polar = v_r.subs(sub), v_th_over_sin.subs(sub)
    alpha = (radial + polar * z / RADIUS) / RADIUS
    return sp.Matrix([alpha * x, alpha * y, alpha * z - polar])


def poly_to_sympy(poly):
    return sum(
        sp.Rational(c.numerator, c.denominator) * r_sym**m * C_sym**n for (m, n), c in poly.terms.items()
    )


def ball_integral(expr):
    """``int`` over the unit ball of a polynomial in x, y, z."""
    rho, c, phi = sp.symbols("rho c phi", nonnegative=True)
    s = sp.sqrt(1 - c**2)
    sub = {x: rho * s * sp.cos(phi), y: rho * s * sp.sin(phi), z: rho * c}
    integrand = sp.expand(expr.subs(sub) * rho**2)
    return sp.integrate(sp.integrate(sp.integrate(integrand, (phi, 0, 2 * sp.pi)), (c, -1, 1)), (rho, 0, 1))


def axisymmetric_ansatz(degree, name):
    """Regular axisymmetric fields of the given polynomial degree with unknown coefficients."""
    R2 = x**2 + y**2 + z**2
    unknowns = []

    def scalar(top, tag):
        out = 0
        for i in range(top // 2 + 1):
            for j in range(top - 2 * i + 1):
                c = sp.Symbol(f"{name}{tag}_{i}_{j}")
                unknowns.append(c)
                out += c * R2**i * z**j
        return out

    alpha, beta, q = scalar(degree - 1, "a"), scalar(degree, "b"), scalar(degree - 1, "q")
    u = sp.Matrix([alpha * x, alpha * y, alpha * z + beta])
    return u, q, unknowns


# ----------------------------------------------------------------------------- fluid


class Fluid:
    """One fluid order: Cartesian sympy velocity and pressure, the stress, and the translation U."""

    def __init__(self, velocity, pressure_field, translation, spherical=None):
        self.spherical = spherical
        self.translation = translation
        self.velocity = velocity
        self.pressure = pressure_field
        G = grad_vector(velocity)
        self.stress = -pressure_field * sp.eye(3) + G + G.T

    @staticmethod
    def from_spherical(v_r, v_th, p, translation):
        """From ``(v_r, v_theta/sin, p)`` in r and C."""
        p_xyz = p.subs({r_sym: RADIUS, C_sym: z / RADIUS})
        return Fluid(cartesian_from_spherical(v_r, v_th), p_xyz, translation, spherical=(v_r, v_th, p))


def _compositions(total):
    """Ordered tuples of positive integers summing to ``total``."""
    if total == 0:
        yield ()
        return
    for first in range(1, total + 1):
        for rest in _compositions(total - first):
            yield (first, *rest)


def taylor_at_deformed(fields, u, order, shape):
    """``[sum_k eps^k field_k(X + u(X))]^(order)``; ``fields[k]`` and ``u[k]`` are eps-series terms.

    ``(1/j!) d^j field [u_k1, ..., u_kj]`` over ordered (k1, ..., kj): the derivatives act on the field
    alone, so they are taken along constant placeholder vectors that are replaced by u afterwards.
    """
    placeholders = [sp.Matrix(sp.symbols(f"w{m}_0:3")) for m in range(order + 1)]
    total = sp.zeros(*shape)
    for k, field in enumerate(fields[: order + 1]):
        for parts in _compositions(order - k):
            term = field
            for m in parts:
                term = sum((sp.diff(term, XYZ[i]) * placeholders[m][i] for i in range(3)), sp.zeros(*shape))
            total += term / sp.factorial(len(parts))
    values = {placeholders[m][i]: u[m][i] for m in range(1, order + 1) for i in range(3)}
    return total.subs(values).applyfunc(sp.expand)


def solve_fluid(fluids, u, order):
    """Order-n fluid flow from ``v(X + u) = U e_z`` on |X| = 1 and no Stokeslet."""
    known = [fl.velocity for fl in fluids] + [sp.zeros(3, 1)]  # v^(order) itself enters as its value on r = 1
    W = taylor_at_deformed(known, u, order, (3, 1))
    a, b = vector_on_sphere(W)
    top = max(sp.Poly(a, z).degree(), sp.Poly(b, z).degree(), 0) + 3
    a_C, b_C = a.subs(z, C_sym), b.subs(z, C_sym)
    v_r, v_th, U = solve_flow(
        lambda U: U * C_sym - (a_C + b_C * C_sym), lambda U: -U + b_C, top, unknown_translation=True
    )
    return Fluid.from_spherical(v_r, v_th, pressure(v_r, v_th, top), U)


def rigid_fluid():
    return Fluid.from_spherical(*derive_rigid(), sp.Integer(1))


# ----------------------------------------------------------------------------- solid


def solve_solid(us, qs, fluids, order, balance, body_force=True, degree=None):
    """Order-n solid: displacement and pressure with unknown coefficients, solved exactly.

    ``body_force=False`` drops b (for the response to an ambient flow alone, which is force-free).
    """
    u_n, q_n, unknowns = axisymmetric_ansatz(degree or 2 * order + 1, f"c{order}")
    us = [*us, u_n]
    qs = [*qs, q_n]
    G = [None] + [grad_vector(u) for u in us[1:]]
    I = sp.eye(3)
    zero = sp.zeros(3, 3)
    # F^-1 as an eps-series: Finv_0 = I, Finv_m = -sum_k G_k Finv_(m-k).
    Finv = [I]
    for m in range(1, order + 1):
        Finv.append(-sum((G[k] * Finv[m - k] for k in range(1, m + 1)), zero))
    FinvT = [M.T for M in Finv]
    Fs = [I, *G[1:]]
    equations = []
    if balance == "piola":
        # P = F - q F^-T with q = p + 1 (q_0 = 1).
        qfull = [sp.Integer(1), *qs[1:]]
        P = Fs[order] - series_product(qfull, FinvT, order, zero) if order else zero
        stress = P
    else:
        # The paper's: sigma = -p I + F F^T - I, its material divergence.
        FFt = sum((Fs[i] * Fs[order - i].T for i in range(order + 1)), zero)
        stress = -qs[order] * I + FFt
        P = stress
    bulk = div_tensor(P) + (BODY_FORCE * E_Z if order == 1 and body_force else sp.zeros(3, 1))
    for component in (0, 2):
        equations += polynomial_equations(meridian(bulk[component]), (x, z))
    # det F = 1, order by order (axisymmetric: the meridian plane suffices).
    Ffull = I + sum((sp.Symbol("e") ** k * G[k] for k in range(1, order + 1)), zero)
    det = sp.expand(Ffull.det())
    det_n = det.coeff(sp.Symbol("e"), order)
    equations += polynomial_equations(meridian(det_n), (x, z))
    # Traction on |X| = 1.
    N = sp.Matrix(XYZ)
    lhs = P * N
    if balance == "piola":
        S = [taylor_at_deformed([fl.stress for fl in fluids], us, m, (3, 3)) for m in range(order)]
        rhs = sum((S[m] * FinvT[order - 1 - m] * N for m in range(order)), sp.zeros(3, 1))
        a, b = vector_on_sphere(lhs - rhs)
        equations += polynomial_equations(a, (z,)) + polynomial_equations(b, (z,))
    elif order < 3:
        # The paper's sigma_s^(n) e_r = sigma_f^(n-1) e_r on r = 1.
        a, b = vector_on_sphere(lhs - fluids[order - 1].stress * N)
        equations += polynomial_equations(a, (z,)) + polynomial_equations(b, (z,))
    else:
        # The paper's O(eps^3) conditions: rr and r-theta components perturbed by its s^(2) (section 2).
        sigma1 = -qs[1] * I + G[1] + G[1].T
        s2 = paper_shape(us, 2)
        for solid_part, fluid_part in zip(
            _paper_perturbed_traction(stress, sigma1, s2),
            _paper_perturbed_traction(fluids[2].stress, fluids[0].stress, s2),
            strict=True,
        ):
            equations += polynomial_equations(solid_part - fluid_part, (z,))
    if balance == "paper" and order == 3:
        equations.append(u_n[2].subs({x: 0, y: 0, z: 0}) - PAPER_CENTRE_DISPLACEMENT3)  # the paper's gauge
    else:
        equations.append(ball_integral(u_n[2]))  # gauge: B's centroid at the origin
    solution = sp.solve(equations, unknowns, dict=True)
    if len(solution) != 1:
        raise RuntimeError(f"order {order}: {len(solution)} solutions")
    (solution,) = solution
    missing = set(unknowns) - set(solution)
    if missing:
        raise RuntimeError(f"order {order}: undetermined coefficients {missing}")
    return u_n.subs(solution).applyfunc(sp.expand), sp.expand(q_n.subs(solution))


def _paper_perturbed_traction(upper, lower, s2):
    """``[upper_rr + s2 d_r lower_rr - s2' lower_rt, upper_rt + s2 d_r lower_rt - s2' lower_tt]`` on r = 1
    (``s2' = d s2/d theta``), the r-theta one divided by sin(theta): polynomials in z."""
    X = sp.Matrix(XYZ)
    radial = sum((sp.diff(lower, XYZ[i]) * X[i] for i in range(3)), sp.zeros(3, 3))
    e_r, e_t = sp.Matrix([x, 0, z]), sp.Matrix([z, 0, -x])
    sine = sp.sqrt(1 - z**2)

    def component(tensor, a, b):
        return sp.expand(meridian((a.T * tensor * b)[0]).subs(x, sine))

    ds2 = -sine * sp.diff(s2, z)
    rr = component(upper, e_r, e_r) + s2 * component(radial, e_r, e_r) - ds2 * component(lower, e_r, e_t)
    rt = component(upper, e_r, e_t) + s2 * component(radial, e_r, e_t) - ds2 * component(lower, e_t, e_t)
    return sp.expand(sp.simplify(rr)), sp.expand(sp.simplify(sp.expand(rt) / sine))


def paper_shape(us, order):
    """The paper's geometric relations on r = 1: ``s^(2) = u_r^(2) + (u_theta^(1))^2/2`` and
    ``s^(3) = u_r^(3) + u_theta^(1) u_theta^(2)`` (without the angle shift, docs/physics.md section 1.2), in z."""
    sine = sp.sqrt(1 - z**2)

    def parts(u):
        radial = sp.expand(meridian(u[0] * x + u[2] * z).subs(x, sine))
        polar = sp.expand(meridian(u[0] * z - u[2] * x).subs(x, sine))
        return radial, polar

    (_, t1), (r2, t2) = parts(us[1]), parts(us[2])
    if order == 2:
        return sp.expand(sp.simplify(r2 + t1**2 / 2))
    r3, _ = parts(us[3])
    return sp.expand(sp.simplify(r3 + t1 * t2))


# ----------------------------------------------------------------------------- shape


def surface_shape(us, order):
    """``r_s(C_s) - 1`` per order, C_s the spatial cos(theta), from ``x = X + u(X)`` on |X| = 1."""
    e = sp.Symbol("e")
    X = sp.Matrix(XYZ)
    point = X + sum((e**k * us[k] for k in range(1, order + 1)), sp.zeros(3, 1))
    a, b = vector_on_sphere(point)  # point = a X + b e_z on the sphere
    radius2 = sp.expand(a**2 + 2 * a * b * z + b**2)
    radius = sp.series(sp.sqrt(radius2), e, 0, order + 1).removeO()
    cos_spatial = sp.series((a * z + b) / sp.sqrt(radius2), e, 0, order + 1).removeO()
    # Invert C_s = cos_spatial(z) for z as a series in C_s.
    Cs = sp.Symbol("Cs")
    guess = Cs
    for _ in range(order):
        guess = sp.expand(Cs - (cos_spatial.subs(z, guess) - guess))
        guess = sp.series(guess, e, 0, order + 1).removeO()
    shape = sp.expand(sp.series(radius.subs(z, guess), e, 0, order + 1).removeO())
    return [sp.expand(shape.coeff(e, k)).subs(Cs, C_sym) for k in range(order + 1)]


# ----------------------------------------------------------------------------- driver


@cache
def derive(balance: str = "piola", orders: int = ORDERS):
    us, qs, fluids = [None], [None], [rigid_fluid()]
    for n in range(1, orders + 1):
        u_n, q_n = solve_solid(us, qs, fluids, n, balance)
        us.append(u_n)
        qs.append(q_n)
        fluids.append(solve_fluid(fluids, us, n))
        print(f"[{balance}] order {n}: U^({n}) = {fluids[n].translation}", flush=True)
    shapes = surface_shape(us, orders)
    return {"displacement": us, "pressure": qs, "fluid": fluids, "shape": shapes}


def spherical_fields(u, q):
    """``(u_r, u_theta/sin, p)`` of ``u = alpha X + beta e_z``, ``q = p`` as exact Polys in r and C."""
    a, b = vector_on_plane(u)
    to_rc = {x: sp.sqrt(r_sym**2 * (1 - C_sym**2)), z: r_sym * C_sym}
    u_r = sp.expand((a * sp.sqrt(x**2 + z**2) + b * z / sp.sqrt(x**2 + z**2)).subs(to_rc))
    return to_poly(u_r), to_poly(sp.expand(-b.subs(to_rc))), to_poly(sp.expand(meridian(q).subs(to_rc)))


def vector_on_plane(v):
    """``(alpha, beta)`` with ``v = alpha X + beta e_z`` in the meridian plane (polynomials in x, z)."""
    alpha = sp.cancel(meridian(v[0]) / x)
    return sp.expand(alpha), sp.expand(meridian(v[2]) - alpha * z)


def legendre_coefficients(expr):
    """``{l: a_l}`` with ``expr = sum a_l P_l(C)`` (coefficients may hold other symbols)."""
    expr = sp.expand(expr)
    top = sp.Poly(expr, C_sym).degree() if expr.has(C_sym) else 0
    out = {}
    for l in range(top + 1):
        a = sp.expand(sp.Rational(2 * l + 1, 2) * sp.integrate(expr * sp.legendre(l, C_sym), (C_sym, -1, 1)))
        if a != 0:
            out[l] = a
    return out


def poly_source(poly) -> str:
    """Python source for a Poly in the style of ``elastoswim.constants`` (R, C, Fr)."""
    terms = []
    for (m, n), c in sorted(poly.terms.items()):
        factors = [f"Fr({abs(c.numerator)}, {c.denominator})"]
        factors += [f"R**{m}" if m > 0 else f"R**{m}".replace("**-", "**-")] if m else []
        factors += [f"C**{n}"] if n else []
        terms.append(("-" if c < 0 else "+") + " " + " * ".join(factors))
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else "-" + text[2:]


def derived_constants(orders: int = ORDERS, balance: str = "piola"):
    """The derivation as the objects ``elastoswim.constants`` stores: solid Polys, shapes, U_2.

    ``shape`` is the exact geometry of ``x = X + u(X)``; with the paper's balance, ``paper_shape`` adds
    the shapes of the paper's own geometric relations (which omit the angle shift at O(eps^3)).
    """
    result = derive(balance, orders)
    solid = {
        n: spherical_fields(result["displacement"][n], result["pressure"][n]) for n in range(1, orders + 1)
    }
    shapes = {n: to_poly(result["shape"][n]) for n in range(2, orders + 1)}
    out = {"solid": solid, "shape": shapes, "velocity2": Fraction(str(result["fluid"][2].translation))}
    if balance == "paper":
        out["paper_shape"] = {
            n: to_poly(paper_shape(result["displacement"], n).subs(z, C_sym)) for n in range(2, orders + 1)
        }
    return out


def compare(orders: int = ORDERS) -> list[str]:
    """Differences between the derivation and ``elastoswim.constants`` (empty when they agree)."""
    from elastoswim import constants

    problems = []
    for balance, stored in (("piola", constants.CONSISTENT), ("paper", constants.PAPER)):
        derived = derived_constants(orders, balance)
        for n, fields in derived["solid"].items():
            if stored.solid.get(n) != fields:
                problems.append(f"[{balance}] solid fields of order {n} differ from {stored.name}: {fields}")
        for n, shape in derived.get("paper_shape", derived["shape"]).items():
            if stored.shape[n] != shape:
                problems.append(f"[{balance}] s^({n}) differs from {stored.name}: {shape}")
        if derived["velocity2"] != stored.velocity2:
            problems.append(f"[{balance}] U_2 = {derived['velocity2']} differs from {stored.name}")
    # The paper's fields with the exact geometry (the angle shift kept) give the s^(3) of docs/physics.md 1.2.
    exact = derived_constants(orders, "paper")["shape"].get(3)
    if orders >= 3 and exact != constants.SHAPE3_PAPER_FIELDS_WITH_ANGLE_SHIFT:
        problems.append(
            f"[paper] exact s^(3) of the paper's fields {exact} differs from docs/physics.md section 1.2"
        )
    return problems


if __name__ == "__main__":
    if "--emit" in sys.argv:
        for n, fields in derived_constants()["solid"].items():
            print(f"    {n}: (")
            for name, poly in zip(("u_r", "u_theta/sin", "p_s"), fields, strict=True):
                print(f"        {poly_source(poly)},  # {name}")
            print("    ),")
        sys.exit(0)
    problems = compare()
    print(
        "\n".join(problems) or "the derivation reproduces elastoswim.constants (both variants, to O(eps^3))"
    )
    sys.exit(1 if problems else 0)
