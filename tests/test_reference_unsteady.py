"""The nonlinear time-dependent pair (elastoswim.reference.unsteady) against its limits and its scheme.

One coarse model for the file: L = 4, resolution 0.3, r_out = 40 (the quasi-static reference on the same
meshes, so that the comparison is of the time stepping alone); eps = 0.1. The low-frequency limit is the
quasi-static fixed-L cycle mean (cycle.py); the periodic state's first harmonic is the linear frequency
response (dynamic.py); the frequency trend is compared with B's derived shape gain G(nu eps) of
docs/physics.md 2.7 where it holds. About 45 s on one (shared) core; BDF2's second order on Ubar (~4 min)
and the step load's relaxation time (~50 s; resolution 0.3, L = 10) are ``slow``.
"""

import math

import numpy as np
import pytest

pytest.importorskip("skfem")
pytest.importorskip("gmsh")

from elastoswim.reference import ConvergenceError
from elastoswim.reference.cycle import mean_velocity
from elastoswim.reference.dynamic import fit_relaxation
from elastoswim.reference.fluid import _assemble
from elastoswim.reference.unsteady import UnsteadyPair, cycle_mean, stokes_rows

slow = pytest.mark.slow

L, EPS, COARSE, R_OUT = 4.0, 0.1, 0.3, 40.0


@pytest.fixture(scope="module")
def model():
    return UnsteadyPair(L, resolution=COARSE, r_out=R_OUT)


@pytest.fixture(scope="module")
def quasi_static():
    return mean_velocity(EPS, L, points=2, resolution=COARSE, r_out=R_OUT)


def richardson(model, x, steps):
    """Ubar at ``nu eps = x`` with BDF2's dt^2 error removed (runs at ``steps`` and ``steps/2`` a period),
    and the finer run."""
    fine, coarse = (model.periodic(EPS, x / EPS, n) for n in (steps, steps // 2))
    return fine.value + (fine.value - coarse.value) / 3.0, fine


def first_harmonic(run, nu) -> np.ndarray:
    """Complex amplitudes ``a`` of ``Re(a e^{i nu t})`` in the last period of ``U_A``, ``U_B``, ``delta``."""
    phase = np.exp(-1j * nu * run.t)
    return np.array([2.0 * np.mean(v * phase) for v in (run.U_A, run.U_B, run.delta)])


def test_stokes_rows_are_the_matrix_on_a_moved_mesh(model, rng):
    u = 0.05 * rng.standard_normal(model.solid.n_u)
    mesh = model.moved_fluid_mesh(u)
    state = rng.standard_normal(2 * mesh.doflocs.shape[1] + mesh.nvertices)
    exact = _assemble(mesh) @ state
    assert np.abs(stokes_rows(mesh, state) - exact).max() < 1e-13 * np.abs(exact).max()


def test_residual_linearises_to_the_pencil(model, rng):
    # The quasi-Newton's operator is the exact Jacobian at rest: the misfit is second order in the state.
    M0, M1 = model.pencil(EPS)
    y, rate = rng.standard_normal(model.dofs), rng.standard_normal(model.dofs)
    misfits = []
    for s in (1e-3, 1e-4):
        linear = M0 @ (s * y) + M1 @ (s * rate)
        residual = model.residual(EPS, s * y, s * rate, 0.0)
        misfits.append(np.abs(residual - linear).max() / np.abs(linear).max())
    assert misfits[0] < 1e-3, misfits  # measured 1.9e-4
    assert abs(misfits[0] / misfits[1] - 10) < 0.5, misfits


def test_low_frequency_limit_is_the_quasi_static_mean(model, quasi_static):
    # nu eps = 0.003: the relaxation's own effect on Ubar is ~(nu eps)^2 = 1e-5 relative.
    value, fine = richardson(model, 0.003, 16)
    # Measured +1.4e-4 (16 steps a period alone: -2.0e-4, 8: -1.2e-3); the reference's quadrature
    # estimate (points=2) is 3e-3 of it.
    assert abs(value / quasi_static.value - 1) < 5e-4, (value, quasi_static.value)
    assert fine.periods == 2  # the transient (tau_2 = T/1400) is gone within the first period


def test_periodic_state_is_the_linear_response_and_follows_the_gain(model, quasi_static):
    x = 0.1
    nu = x / EPS
    value, fine = richardson(model, x, 16)
    # The first harmonic: the linear frequency response of the same discretisation (f = sin: f_hat = -i);
    # the rest is the O((eps f)^2) nonlinearity and BDF2's (nu dt)^2 / 3 = 5 % of the (small) rate terms.
    linear = model.linear.frequency_response(EPS, [nu])
    expected = -1j * np.array([linear.U_A[0], linear.U_B[0], linear.delta[0]])
    error = np.abs(first_harmonic(fine.last, nu) / expected - 1)
    assert np.all(error < 0.02), error  # measured 3.7e-4, 2.8e-3, 7.9e-3
    # Ubar against the quasi-static mean times G(nu eps) = 1/(1 + (9/4)(nu eps)^2), G(0.1) = 0.978: within
    # a few per cent here, but not beyond: the full solution falls faster (unsteady.py's docstring).
    gain = 1.0 / (1.0 + 2.25 * x**2)
    ratio = value / quasi_static.value
    assert abs(ratio / gain - 1) < 0.05, (ratio, gain)  # measured 0.9896


def test_non_convergence_raises_with_the_residual(model):
    with pytest.raises(ConvergenceError, match="did not converge") as error:
        model.march(EPS, lambda t: 1.0, 0.01, 1, max_iterations=1)
    assert error.value.residual > 0.1  # the predictor (rest) misses the whole load


@pytest.mark.parametrize(
    "bad",
    [
        {"eps": 0.0},
        {"eps": math.inf},
        {"L": 2.0},
        {"L": None},
        {"L": math.nan},
        {"nu": 0.0},
        {"nu": -1.0},
        {"nu": "fast"},
        {"steps_per_period": 7},
        {"steps_per_period": 16.0},
        {"steps_per_period": True},
        {"resolution": 0.6},
        {"resolution": 0.0},
        {"tol": 0.0},
        {"tol": math.nan},
        {"max_iterations": 0},
        {"cycle_tol": -1.0},
        {"max_periods": 1},
        {"r_out": 12.0},
    ],
)
def test_bad_input_raises_before_meshing(bad, monkeypatch):
    from elastoswim.reference import _mesh

    def no_meshing(*args, **kwargs):
        raise AssertionError("meshed before checking the inputs")

    monkeypatch.setattr(_mesh, "build", no_meshing)
    arguments = {"eps": EPS, "L": L, "nu": 1.0} | bad
    with pytest.raises(ValueError):
        cycle_mean(**arguments)


@slow
def test_cycle_mean_converges_at_second_order_in_the_step():
    # Ubar at nu eps = 1, L = 10 with 16, 32, 64 steps a period: successive differences fall by 2^2.
    # Measured (resolution 0.3): -9.33e-7, 2.170e-6, 2.970e-6, 3.167e-6 (128): slopes 1.96, 2.02.
    far = UnsteadyPair(10.0, resolution=COARSE)
    values = [far.periodic(EPS, 1.0 / EPS, n).value for n in (16, 32, 64)]
    order = math.log2((values[0] - values[1]) / (values[1] - values[2]))
    assert abs(order - 2) < 0.15, (values, order)


@slow
def test_step_load_relaxes_with_tau_2():
    # The part of B's P2 shape odd in the load after a step at eps = 0.02, L = 10: tau_2 = (3/2) eps. The
    # even part is B's own O((eps f)^2) shape, a quarter of the whole at L = 10, and relaxes otherwise.
    # Measured: tau/tau_2 = 1.00077 (spread 3e-3); 1.0109 at L = 4 (the pair's reflections).
    far = UnsteadyPair(10.0, resolution=COARSE)
    eps = 0.02
    tau = 1.5 * eps
    runs = [far.march(eps, lambda t, sign=sign: sign, tau / 10, 70) for sign in (1.0, -1.0)]
    fit = fit_relaxation(runs[0].t, 0.5 * (runs[0].delta - runs[1].delta), 2 * tau, 6 * tau)
    assert abs(fit.tau / tau - 1) < 5e-3, fit
