"""The time-dependent reference (elastoswim.reference.dynamic) against B's derived relaxation.

docs/physics.md section 2.7: the l = 1 sliding mode relaxes with tau_1 = (2/3) eps (a body-force step:
U jumps to 3/2 f and settles to f), the homogeneous P2 mode with tau_2 = (3/2) eps (an ambient-strain
step: delta rises to (5/2) eps E0). One coarse model (resolution 0.2, ~21k unknowns) for the file:
about 40 s on 2 cores; the fine check (resolution 0.1, BDF2 at dt = tau/40, 20-30 s) is ``slow``. The
pair in the frequency domain (``DynamicPair``, L = 6, resolution 0.2, ~22k unknowns, ~45 s) against the
model's single P2 relaxation, its quasi-static shape, the rigid pair's mobility and tau_1's sliding.
"""

import math

import numpy as np
import pytest

pytest.importorskip("skfem")
pytest.importorskip("gmsh")

from elastoswim.reference import solve_single
from elastoswim.reference.dynamic import DynamicSphere, fit_relaxation, step_response

slow = pytest.mark.slow  # `make test-all` runs it, `make test` skips it

COARSE = 0.2
EPS = 0.1
TAU_1, TAU_2 = 2.0 / 3.0 * EPS, 1.5 * EPS


@pytest.fixture(scope="module")
def coarse():
    return DynamicSphere(resolution=COARSE)


def test_body_force_step_relaxes_with_tau_1(coarse):
    dt = TAU_1 / 10
    response = coarse.step_response("force", EPS, 1.0, dt, 42)
    fit = response.fit()
    # Measured: tau_1/eps = 0.66461 (-0.3 %: the BDF2 step, -0.35 %, over the mesh's +0.05 %).
    assert abs(fit.tau / TAU_1 - 1) < 0.02, fit
    # The jump to 3/2 f: the first (backward Euler) step keeps 1/(1 + dt/tau_1) of it, the outer circle
    # slows the sphere by 9/(4 r_out) = 2.3e-3.
    assert abs(response.velocity[0] / (1 + 0.5 / (1 + dt / TAU_1)) - 1) < 5e-3, response.velocity[0]
    # Rigid translation at the end: the surface's own rate has decayed to the translation's.
    assert abs(fit.limit - 1) < 5e-3, fit


def test_body_force_long_time_limit_is_the_static_drag(coarse):
    # 30 tau_1 with 2 steps per tau_1: the sliding mode has decayed below round-off of U.
    response = coarse.step_response("force", EPS, 1.0, TAU_1 / 2, 60)
    static = solve_single(0.0, 1.0, resolution=COARSE)  # the same mesh: _mesh.build(None, 0.2, 1000)
    assert abs(response.velocity[-1] - static.U_B) < 1e-9, (response.velocity[-1], static.U_B)


def test_strain_step_relaxes_with_tau_2(coarse):
    response = coarse.step_response("strain", EPS, 1.0, TAU_2 / 10, 62)
    fit = response.fit()
    # Measured: tau_2/eps = 1.49642 (-0.24 %; the mesh's own tau_h is -0.10 %, the rest is BDF2's step and
    # the pole-localised discrete modes near kappa = 3/2 that the strain also excites at this mesh).
    assert abs(fit.tau / TAU_2 - 1) < 0.02, fit
    assert abs(fit.limit / (2.5 * EPS) - 1) < 2e-3, fit
    # A pure strain on a sphere: no net force, no translation (the mesh is not mirror symmetric).
    assert np.abs(response.velocity).max() < 1e-4


def test_strain_long_time_limit_is_the_static_shape(coarse):
    steady = coarse.steady_strain(EPS)
    # The quasi-static shape (surface at rest): (5/2) eps E0, to the mesh's 4e-4.
    assert abs(steady / (2.5 * EPS) - 1) < 1e-3, steady
    response = coarse.step_response("strain", EPS, 1.0, TAU_2 / 2, 60)  # 30 tau_2
    assert abs(response.delta[-1] - steady) < 1e-10 * steady, (response.delta[-1], steady)


def test_linear_in_the_load_and_relaxing_on_eps(coarse):
    # Linear: delta scales with eps E0 and time with eps (the same discrete problem at dt/eps fixed).
    a = coarse.step_response("strain", EPS, 1.0, TAU_2 / 4, 8)
    b = coarse.step_response("strain", 2 * EPS, -3.0, 2 * TAU_2 / 4, 8)
    np.testing.assert_allclose(b.delta, -6.0 * a.delta, rtol=1e-9)
    np.testing.assert_allclose(b.t, 2 * a.t, rtol=1e-14)


def test_discrete_relaxation_time_of_the_pencil(coarse):
    # The pencil's own relaxation time (no time step): the space discretisation's tau_2.
    tau_h = coarse.relaxation_times(EPS, TAU_2, 1)[0]
    assert abs(tau_h / TAU_2 - 1) < 2e-3, tau_h  # measured -1.0e-3 at resolution 0.2


def test_step_convergence_at_the_schemes_orders(coarse):
    # Successive differences of the fitted tau_1 as dt halves (tau_1/5, /10, /20): their ratio is 2^order.
    # Measured: backward Euler 1.96, BDF2 4.26 (4.21 at /10, /20, /40).
    for scheme, order in (("euler", 1), ("bdf2", 2)):
        taus = [
            coarse.step_response("force", EPS, 1.0, TAU_1 / n, 4 * n + 2, scheme=scheme).fit().tau
            for n in (5, 10, 20)
        ]
        ratio = (taus[0] - taus[1]) / (taus[1] - taus[2])
        assert abs(math.log2(ratio) - order) < 0.15, (scheme, taus, ratio)


@pytest.mark.parametrize(
    "bad",
    [
        {"load": "twist"},
        {"scheme": "rk4"},
        {"eps": 0.0},
        {"eps": -0.1},
        {"eps": math.nan},
        {"amplitude": math.inf},
        {"amplitude": "one"},
        {"dt": 0.0},
        {"dt": math.nan},
        {"steps": 0},
        {"steps": 2.0},
        {"steps": True},
        {"resolution": 0.6},
        {"resolution": -0.1},
        {"r_out": 5.0},
        {"r_out": math.inf},
        {"growth": 2.5},
    ],
)
def test_bad_input_raises_before_meshing(bad, monkeypatch):
    from elastoswim.reference import _mesh

    def no_meshing(*args, **kwargs):
        raise AssertionError("meshed before checking the inputs")

    monkeypatch.setattr(_mesh, "build", no_meshing)
    arguments = {"load": "strain", "eps": 0.1, "amplitude": 1.0, "dt": 0.01, "steps": 3} | bad
    with pytest.raises(ValueError):
        step_response(**arguments)


def test_fit_refuses_what_does_not_relax():
    t = 0.1 * np.arange(1, 30)
    tau = fit_relaxation(t, 1 - np.exp(-t / 0.5), 0.5, 2.0).tau
    assert abs(tau / 0.5 - 1) < 1e-12
    with pytest.raises(ValueError, match="decay"):
        fit_relaxation(t, t**2, 0.5, 2.0)  # growing increments
    with pytest.raises(ValueError, match="decay"):
        fit_relaxation(t, np.ones_like(t), 0.5, 2.0)  # no increments at all
    with pytest.raises(ValueError, match="samples"):
        fit_relaxation(t, 1 - np.exp(-t), 0.5, 0.6)
    with pytest.raises(ValueError, match="uniformly"):
        fit_relaxation(t**2, 1 - np.exp(-t), 0.5, 2.0)
    with pytest.raises(ValueError, match="finite"):
        fit_relaxation(t, np.full_like(t, np.nan), 0.5, 2.0)


@slow
def test_fine_setting_meets_tau_2_to_1e_3():
    # Resolution 0.1, BDF2 at dt = tau/40: measured tau_2/eps = 1.49986 (-9.4e-5), tau_1/eps = 0.66656
    # (-1.6e-4); the mesh's own tau_h: +1.3e-4 and +4.9e-5, BDF2's step about -2.2e-4.
    model = DynamicSphere(resolution=0.1)
    fit = model.step_response("strain", EPS, 1.0, TAU_2 / 40, 242).fit()
    assert abs(fit.tau / TAU_2 - 1) < 1e-3, fit
    fit = model.step_response("force", EPS, 1.0, TAU_1 / 40, 162).fit()
    assert abs(fit.tau / TAU_1 - 1) < 2e-3, fit


# --- The pair in the frequency domain (DynamicPair): B's P2 shape and the velocities against the model ---

from elastoswim.reference.dynamic import (  # noqa: E402
    DynamicPair,
    frequency_response,
    model_shape,
    model_sliding,
    model_transfer,
)

PAIR_L = 6.0


@pytest.fixture(scope="module")
def coarse_pair():
    # Resolution 0.2 at L = 6 (r_out = 600): ~22k unknowns, ~1 s per complex factorisation.
    model = DynamicPair(PAIR_L, resolution=COARSE)
    omegas = np.array([1e-6, 0.3, 1.0, 3.0]) / EPS  # omega eps = 1e-6, 0.3, 1, 3
    return model, model.frequency_response(EPS, omegas)


def test_pair_shape_relaxes_as_the_model_at_omega_eps_1(coarse_pair):
    _, response = coarse_pair
    error = np.abs(response.transfer / model_transfer(response.omega, EPS) - 1)
    # Measured at L = 6, resolution 0.2: 1.5e-4, 1.2e-3, 2.1e-3 at omega eps = 0.3, 1, 3.
    assert error[2] < 0.01, error
    assert np.all(error[1:] < 0.02), error


def test_pair_zero_frequency_limit_is_the_quasi_static_response(coarse_pair):
    from elastoswim.reference.fluid import Stokes
    from elastoswim.reference.pair import BODY_FORCE
    from elastoswim.reference.shape import surface_shape

    model, response = coarse_pair
    # omega -> 0 is continuous (the translation's 1/omega displacement is not among the unknowns).
    np.testing.assert_allclose(response.mobility[0], response.static, rtol=0, atol=1e-6)
    # The quasi-static linear response by the partitioned path of pair.py on the same meshes: rigid unit
    # flows, force balance, then the neo-Hookean Newton under eps times those loads; the odd part in the
    # load (+-eps, eps f = 1e-4) is the linear response and cancels the discrete sphere's own a_2.
    eps = 1e-4
    stokes = Stokes(model.meshes.fluid, ("A", "B"))
    flow = stokes.flow()
    U = flow.velocities(6.0 * np.pi * np.array([1.0, -1.0]))
    solid = model.solid
    loads = np.empty((2, solid.surface_nodes.size))
    to_solid = np.argmin(
        np.linalg.norm(
            model.meshes.fluid.doflocs[:, stokes.body_nodes["B"], None]
            - model.meshes.solid.doflocs[:, solid.surface_nodes][:, None, :],
            axis=0,
        ),
        axis=1,
    )
    loads[:, to_solid] = np.tensordot(U, flow.loads, axes=1)
    body = BODY_FORCE * -1.0 * (2.0 / 3.0) / solid.volume  # f_B = -1
    delta = 0.5 * sum(
        sign
        * surface_shape(
            model.meshes.solid, solid.solve(sign * eps * body, sign * eps * loads).u
        ).coefficients[2]
        for sign in (1.0, -1.0)
    )
    static = response.static
    # Measured 1.1e-5 apart: u.n on the reference sphere against shape.py's radius about the centroid.
    assert abs((static[2, 0] - static[2, 1]).real / EPS - delta / eps) < 1e-4 * abs(delta / eps)
    assert abs((static[0, 0] - static[0, 1]).real - U[0]) < 1e-9
    assert abs((static[1, 0] - static[1, 1]).real - U[1]) < 1e-9


def test_pair_static_shape_and_velocities_against_the_model(coarse_pair):
    from elastoswim import rigid_pair

    _, response = coarse_pair
    delta = (response.static[2, 0] - response.static[2, 1]).real / EPS
    # Measured +1.0e-4 at resolution 0.2 (the model's next term, O(L^-6), and the mesh).
    assert abs(delta / model_shape(PAIR_L) - 1) < 2e-3, delta
    exact = float(rigid_pair.approach_mobility(PAIR_L))
    U_A, U_B = (response.static[i, 0] - response.static[i, 1] for i in (0, 1))
    # Measured -1.5e-4 at resolution 0.2 (-1.8e-5 at 0.1).
    assert abs(U_A.real / exact - 1) < 5e-4, (U_A, exact)
    assert abs(-U_B.real / exact - 1) < 5e-4, (U_B, exact)


def test_pair_sliding_part_of_U_B_follows_tau_1(coarse_pair):
    _, response = coarse_pair
    static = response.static[1, 0] - response.static[1, 1]
    sliding = response.U_B[1:] - static
    model = -(model_sliding(response.omega[1:], EPS) - 1)  # f_B = -f_A = -1
    # Measured 3.8e-3 at omega eps = 1: the pair's interaction with B's sliding surface.
    assert np.all(np.abs(sliding / model - 1) < 0.02), sliding / model


@slow
def test_pair_eps_only_scales_time(coarse_pair):
    model, _ = coarse_pair
    omegas = np.array([0.5, 5.0]) / EPS
    a = model.frequency_response(EPS, omegas)
    b = model.frequency_response(2 * EPS, omegas / 2)
    np.testing.assert_allclose(b.mobility[:, :2], a.mobility[:, :2], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.mobility[:, 2], 2 * a.mobility[:, 2], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(b.transfer, a.transfer, rtol=1e-9)


@pytest.mark.parametrize(
    "bad",
    [
        {"L": None},
        {"L": 2.0},
        {"L": math.nan},
        {"eps": 0.0},
        {"eps": math.inf},
        {"omegas": [-1.0]},
        {"omegas": [math.nan]},
        {"omegas": []},
        {"omegas": [[1.0]]},
        {"omegas": "fast"},
        {"resolution": 0.6},
        {"r_out": 12.0},
        {"growth": 1.0},
    ],
)
def test_pair_bad_input_raises_before_meshing(bad, monkeypatch):
    from elastoswim.reference import _mesh

    def no_meshing(*args, **kwargs):
        raise AssertionError("meshed before checking the inputs")

    monkeypatch.setattr(_mesh, "build", no_meshing)
    arguments = {"L": 6.0, "eps": 0.1, "omegas": [1.0]} | bad
    with pytest.raises(ValueError):
        frequency_response(**arguments)


def test_pair_model_functions():
    assert model_shape(6.0) == pytest.approx(-15 / 4 / 36 + 105 / 19 / 6**4 - 75 / 4 / 6**5, rel=1e-14)
    assert model_transfer(0.0, EPS) == 1.0
    assert model_sliding(1e9, EPS) == pytest.approx(1.5, rel=1e-6)
    with pytest.raises(ValueError):
        model_shape(None)


@slow
def test_pair_fine_table_within_1_percent_of_the_model():
    # Resolution 0.1: |H/H_model - 1| at omega eps <= 1 for L = 6 and 10 (the docs' table).
    for L in (6.0, 10.0):
        response = frequency_response(L, EPS, np.array([0.1, 0.3, 1.0]) / EPS, resolution=0.1)
        error = np.abs(response.transfer / model_transfer(response.omega, EPS) - 1)
        assert np.all(error < 0.01), (L, error)
