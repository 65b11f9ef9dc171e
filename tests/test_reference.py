"""The finite-element reference (elastoswim.reference) against exact and asymptotic results.

Coarse meshes throughout; the whole file takes about a minute on 2 cores. The two ``slow`` tests (the
P3 shape on a finer mesh, ~3 min; the far-field fit over three separations, ~2 min) run with
``make test-all`` (``pytest -m slow``), not ``make test``.
"""

import math

import numpy as np
import pytest

pytest.importorskip("skfem")
pytest.importorskip("gmsh")

from elastoswim import constants, rigid_pair
from elastoswim.reference import ConvergenceError, OddFit, PairModel, even_part, mean_velocity, solve_pair

slow = pytest.mark.slow  # minutes of coupled solves: `make test-all` runs them, `make test` skips them

# Coarse meshes for the coupled solves: element size on the spheres (R0).
COARSE = 0.2


def legendre_coefficient(poly, n: int) -> float:
    """c of a stored shape ``c P_n(C)``: its C^n coefficient over P_n's leading one, (2n)!/(2^n n!^2)."""
    return float(poly.terms[(0, n)] / (math.factorial(2 * n) / (2**n * math.factorial(n) ** 2)))


U_2 = float(constants.CONSISTENT.velocity2)  # -37/380
SHAPE_2 = legendre_coefficient(constants.CONSISTENT.shape[2], 2)  # -37/76
SHAPE_3 = legendre_coefficient(constants.CONSISTENT.shape[3], 3)  # -1213/50160


def delta_2(L: float) -> float:
    """B's O(eps f_A) P2 shape in A's flow per unit eps f_A (constants.AMBIENT_SHAPE2)."""
    return sum(float(c) * L**m for m, c in constants.AMBIENT_SHAPE2.items())


def assert_converged(solution, tol):
    """Every nonlinear solve of a coupled solution ended below its tolerance, with balanced loads."""
    assert solution.residuals.converged(tol), solution.residuals
    # Newton's residual is relative to the load (rtol 1e-11 times loads of order eps f h).
    assert solution.residuals.newton <= 1e-12, solution.residuals
    # The gauge multiplier is the solid's net load: round-off when the fluid forces balance the body force.
    assert abs(solution.residuals.gauge) <= 1e-13, solution.residuals


@pytest.fixture(scope="module")
def far_pair():
    return PairModel(10.0, resolution=COARSE)


@pytest.mark.parametrize("L", [2.5, 3.0, 4.0, 6.0])
def test_rigid_pair_matches_the_exact_approach_mobility(L):
    # Measured at resolution 0.1: relative errors 7e-5 (L = 2.5), 3e-5 (3), 2e-5 (4), 2e-5 (6).
    solution = PairModel(L, resolution=0.1).solve(0.0, 1.0)
    exact = float(rigid_pair.approach_mobility(L))
    assert abs(solution.U_A / exact - 1) < 1e-4, (L, solution.U_A, exact)
    assert abs(-solution.U_B / exact - 1) < 1e-4, (L, solution.U_B, exact)
    # Nothing loads B at eps = 0: one fluid solve, the solid's Newton at round-off.
    assert solution.iterations == 1 and solution.residuals.fixed_point[0] < 1e-16


def test_rigid_pair_converges_at_third_order():
    L = 3.0
    exact = float(rigid_pair.approach_mobility(L))
    sizes = np.array([0.4, 0.2, 0.1])
    errors = np.array([abs(PairModel(L, resolution=h).solve(0.0, 1.0).U_A / exact - 1) for h in sizes])
    slope = np.polyfit(np.log(sizes), np.log(errors), 1)[0]
    # Taylor-Hood P2/P1 on curved P2 geometry: the drag converges like h^3 (measured slope 3.1); the outer
    # truncation at r_out = 300 and the far-field grading sit below the finest error.
    assert slope > 2.7, (sizes, errors, slope)


def test_single_sphere_second_order_coefficients():
    # B alone: U_B = f_B (1 - (37/380) s^2 + O(s^4)) and the shape a_2 = -(37/76) s^2 + O(s^4), s = eps f_B.
    model = PairModel(None, resolution=COARSE)
    rigid = model.solve(0.0, -1.0).U_B
    s = np.array([0.1, 0.15])
    solutions = [model.solve(s_k, -1.0) for s_k in s]
    for solution in solutions:
        assert_converged(solution, 1e-8)
        # Measured: centroid 3e-8, 5e-8 (the gauge holds to discretisation error); volume change 2e-15.
        assert abs(solution.centroid) < 1e-7 and abs(solution.volume_change) < 1e-10
    # Even in s: (value/s^2) = c2 + c4 s^2 through the two points.
    design = np.stack([np.ones_like(s), s**2], axis=1)
    # U differs from the rigid one on the same mesh: the outer circle's 9/(4 r_out) slowing cancels.
    c_U = np.linalg.solve(design, np.array([x.U_B - rigid for x in solutions]) / s**2)[0]
    c_shape = np.linalg.solve(design, np.array([x.shape[2] for x in solutions]) / s**2)[0]
    # Measured: 4.6e-4 and 2.1e-4 relative at this resolution (8.7e-6, 2.3e-6 at 0.05: docs/reference.md).
    assert abs(c_U / U_2 - 1) < 1e-3, (c_U, U_2)
    assert abs(c_shape / SHAPE_2 - 1) < 1e-3, (c_shape, SHAPE_2)


def test_b_deformed_by_a_flow_far_field(far_pair):
    # The odd part in f of B's P2 coefficient is B's deformation by A's flow, delta_2 = eps f_A (-(15/4)/L^2
    # + (105/19)/L^4) to leading order in eps and 1/L.
    L, s = 10.0, 0.05
    result = even_part(s, L, 1.0, model=far_pair)
    for solution in (result.plus, result.minus):
        assert_converged(solution, 1e-8)
    odd = 0.5 * (result.plus.shape[2] - result.minus.shape[2])
    # Measured 1.0075 at L = 10: +0.5 % from the next power of 1/L (O(L^-3) relative: see the slow fit
    # over L), +0.13 % from the s^3 term, the rest the coarse mesh.
    assert abs(odd / (s * delta_2(L)) - 1) < 1e-2, (odd, s * delta_2(L))


def test_even_part_vanishes_at_eps_zero(far_pair):
    result = even_part(0.0, 10.0, 0.7, model=far_pair)
    # The base mesh is not mirror symmetric, so U_mid itself is a discretisation error (3e-6 here) ...
    assert 0 < abs(result.plus.U_mid) < 1e-5
    # ... which is odd in f and cancels exactly.
    assert abs(result.value) <= 1e-16 * abs(result.plus.U_A)


def test_exact_scaling_in_eps_f():
    # The solid's load is proportional to eps f and the fluid is linear: U_mid(eps, f) = f Uhat(eps f),
    # also discretely (to the fixed-point tolerance).
    model = PairModel(4.0, resolution=0.3, r_out=100.0)
    a, b = model.solve(0.1, 0.5), model.solve(0.05, 1.0)
    assert abs(a.U_mid - 0.5 * b.U_mid) < 1e-9 * abs(a.U_A)
    assert np.abs(a.shape - b.shape).max() < 1e-9


def test_cycle_mean_and_odd_fit():
    eps, L = 0.1, 6.0
    mean = mean_velocity(eps, L, points=2, resolution=0.4, r_out=100.0)
    assert mean.value > 0 and mean.estimate < 1e-2 * mean.value
    # U_even(sin phi) = sin(phi) Uhat_odd(eps sin phi): the fit of these two points by c1 s + c3 s^3 gives the
    # same mean, since the two-node phase rule integrates sin^2 and sin^4 exactly.
    s = eps * np.sin(mean.phases)
    fit = OddFit.fit(L, s, mean.even_parts / np.sin(mean.phases), terms=2)
    assert abs(fit.mean_velocity(eps) - mean.value) < 1e-12 * mean.value
    with pytest.raises(ValueError):
        mean_velocity(eps, L, points=3)


@pytest.mark.parametrize(
    "bad",
    [
        {"L": 2.0},
        {"L": 1.5},
        {"L": math.nan},
        {"L": math.inf},
        {"eps": -0.1},
        {"eps": math.nan},
        {"f": math.inf},
        {"f": math.nan},
        {"f": "one"},
    ],
)
def test_bad_input_raises(bad):
    arguments = {"eps": 0.1, "L": 4.0, "f": 1.0} | bad
    with pytest.raises(ValueError):
        solve_pair(arguments["eps"], arguments["L"], arguments["f"], resolution=0.4)


def test_unconverged_fixed_point_raises_with_its_residual():
    model = PairModel(None, resolution=0.4, r_out=50.0)
    with pytest.raises(ConvergenceError) as error:
        model.solve(0.2, -1.0, max_iterations=2)
    # The error carries the last increment (R0): after two iterations at eps f = 0.2, ~1e-3, far above the
    # default tolerance 1e-8 |d|.
    assert error.value.residual > 1e-8 and "residual" in str(error.value)


def test_newton_tangent_is_the_derivative_of_the_residual(rng):
    model = PairModel(None, resolution=0.4, r_out=50.0)
    solid = model.solid
    x = np.concatenate(
        [1e-2 * rng.standard_normal(solid.n_u), 1 + 1e-2 * rng.standard_normal(solid.n_q), [0.3]]
    )
    direction = np.zeros_like(x)
    direction[solid.free] = rng.standard_normal(solid.free.size)
    load = np.zeros(solid.n_u)

    def residual(y):
        return solid._residual_and_tangent(y[: solid.n_u], y[solid.n_u : -1], y[-1], load)

    _, tangent = residual(x)
    h = 1e-6
    difference = (residual(x + h * direction)[0] - residual(x - h * direction)[0]) / (2 * h)
    # Central differences: truncation ~h^2 |third derivative|, round-off ~1e-16/h.
    assert np.abs(difference - tangent @ direction).max() < 1e-8 * np.abs(difference).max()
    assert abs(tangent - tangent.T).max() < 1e-14


def test_shape_of_an_affine_deformation():
    from elastoswim.reference.shape import surface_shape

    model = PairModel(None, resolution=0.2, r_out=50.0)
    mesh = model.meshes.solid
    # u = (-b R/2, b Z): the unit sphere becomes the spheroid with semi-axes 1 - b/2 (equator), 1 + b (axis).
    b = 0.1
    u = np.zeros(2 * mesh.doflocs.shape[1])
    u[0::2], u[1::2] = -0.5 * b * mesh.doflocs[0], b * mesh.doflocs[1]
    shape = surface_shape(mesh, u)
    mu, w = np.polynomial.legendre.leggauss(64)
    a, c = 1 - b / 2, 1 + b
    rho = 1 / np.sqrt((1 - mu**2) / a**2 + mu**2 / c**2)
    exact = [(n + 0.5) * np.sum(w * rho * np.polynomial.legendre.legval(mu, np.eye(5)[n])) for n in range(5)]
    # P2 geometry: the quadratic edges miss the spheroid by O(h^3); measured 1.5e-6 (coefficients) and
    # -4.6e-6 (volume) at h = 0.2.
    assert np.abs(shape.coefficients - exact).max() < 5e-6, (shape.coefficients, exact)
    assert abs(shape.volume / (4 * np.pi / 3 * a * a * c) - 1) < 1e-5
    assert abs(shape.centroid) < 1e-12


@slow
def test_single_sphere_third_order_shape():
    # a_3 = -(1213/50160) s^3 + O(s^5); fitted with a linear term, a discretisation artefact (physically
    # B's O(eps) shape is a sphere): 6e-6 s at this resolution. Measured c3 = -0.02408 (-0.4 %).
    model = PairModel(None, resolution=0.1)
    s = np.array([0.05, 0.1, 0.15, 0.2])
    odd = np.array([0.5 * (model.solve(x, -1.0).shape[3] - model.solve(x, 1.0).shape[3]) for x in s])
    c = np.linalg.lstsq(s[:, None] ** np.array([1, 3, 5]), odd, rcond=None)[0]
    assert abs(c[1] / SHAPE_3 - 1) < 1e-2, (c, SHAPE_3)


@slow
def test_b_deformed_by_a_flow_fitted_over_separations():
    # Per L, the linear response lim_{s -> 0} a_2,odd / s (two s, even in s beyond), then over L the
    # far-field form L^2 lim = c0 + c2/L^2 + c3/L^3: c0 = -15/4 (measured at resolution 0.1: -3.7510;
    # c2 = 6.1 against 105/19 = 5.53, c3 = -23: three separations pin c2 only loosely).
    Ls, s = np.array([10.0, 15.0, 20.0]), np.array([0.025, 0.05])
    limits = []
    for L in Ls:
        model = PairModel(L, resolution=0.1)
        odd = []
        for s_k in s:
            result = even_part(s_k, L, 1.0, model=model)
            odd.append(0.5 * (result.plus.shape[2] - result.minus.shape[2]) / s_k)
        limits.append(np.polyfit(s**2, odd, 1)[1] * L**2)
    c0, c2, _ = np.linalg.lstsq(Ls[:, None] ** -np.array([0.0, 2.0, 3.0]), limits, rcond=None)[0]
    assert abs(c0 / float(constants.AMBIENT_SHAPE2[-2]) - 1) < 1e-3, (c0, c2, limits)
    assert abs(c2 / float(constants.AMBIENT_SHAPE2[-4]) - 1) < 0.25, (c0, c2, limits)
