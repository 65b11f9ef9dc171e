"""The nonlinear time-dependent pair at fixed centres: rigid A and neo-Hookean B stepped in time, monolithic.

The problem is ``pair.py``'s with B's deformation rate kept (docs/physics.md 2.7): rigid unit sphere A
at z = 0 (velocity ``U_A`` unknown, force ``6 pi f_A e_z`` in fluid units), incompressible inertialess
neo-Hookean sphere B (``solid.py``) with its deformed centroid held at z = L (gauge ``int w dV = 0``, as
the package's quadrature method holds L: B's centroid velocity ``U_B`` is an unknown but its translation
is not integrated, the mesh does not translate), the dead body force ``(9/2) eps f_B`` per reference
volume on B, ``f_A = f(t)``, ``f_B = -f(t)``. No slip on B's *deformed* surface with its material
velocity ``U_B e_z + dw/dt`` (w: B's displacement about its reference, centroid at rest); the fluid mesh
follows B's surface through ``pair.py``'s harmonic extension. Package units: lengths in R0, time in
R0/U_ch, fluid stresses in eta_f U_ch/R0, solid stresses in the shear modulus, ``sigma_s n = eps sigma_f n``.

Time: BDF2 (its first step backward Euler) from rest, ``dw/dt ~ (alpha w^{n+1} + beta w^n + gamma
w^{n-1})/dt``. Each step is one coupled nonlinear system in the unknowns of ``DynamicPair`` (fluid
velocity and pressure, B's displacement w and solid pressure ``p = q - 1``, ``U_A``, ``U_B``), solved
monolithically: a partitioned fluid/solid iteration diverges once dt is below the relaxation time
``tau_2 = (3/2) eps``. The exact residual (Stokes on the moved mesh, the neo-Hookean solid, B's fluid
rows added to its solid rows for traction continuity, A's force balance, the gauge) is driven to zero by
a quasi-Newton iteration whose linear solve is the linearised monolithic operator of ``DynamicPair``,
``M0 + (alpha/dt) M1`` on the reference geometry, factorised once per (eps, dt) and reused at every step
and iteration, accelerated with Anderson (``_anderson.py``) on the preconditioned residual. Converged when
the residual's inf-norm is below ``tol`` times ``3 eps`` (A's force row per unit force; every row is a
force per radian in solid units), else ``ConvergenceError``.

The periodic state (``UnsteadyPair.periodic``, ``cycle_mean``): ``f = sin(nu t)`` over whole periods of
``steps_per_period`` steps until the cycle mean ``Ubar = <(U_A + U_B)/2>`` (the swimmer's mean velocity
at fixed L) repeats: the transient decays at worst like ``exp(-t/tau_2)`` (the slowest shape mode), so
the mean of period k is ``Ubar + c rho^k``, ``rho = exp(-T/tau_2)``, and ``|Ubar_k - Ubar_{k-1}| rho/(1 -
rho)`` estimates what is left; converged when that is below ``cycle_tol |Ubar_k|`` (plus the solve's
``tol``). ``python -m elastoswim.reference.unsteady`` writes the table of Ubar against nu eps (``main``).

Accuracy (measured, eps = 0.1; the quasi-static reference on the same meshes). nu eps = 0.003: Ubar equals
``cycle.mean_velocity``'s fixed-L mean to 7e-6 relative at L = 10 (resolution 0.3; 16 and 32 steps a period,
Richardson in dt^2; -2e-4 at 16 steps alone) and to 1.4e-4 at L = 4 (r_out = 40), within that
reference's quadrature estimate. BDF2's order on Ubar at nu eps = 1, L = 10 (16, 32, 64, 128 steps a
period): slopes 1.96, 2.02. The periodic state's first harmonic is ``DynamicPair``'s linear frequency
response to 0.04-0.8 % at nu eps = 0.1 (the rest nonlinear). A step load at eps = 0.02, L = 10: the
part of B's P2 shape odd in the load relaxes with tau/tau_2 = 1.0008 (1.011 at L = 4). The solves'
tolerance (1e-9) moves Ubar by ~5e-11 U_ch.

What it finds (resolution 0.2, L = 10, 32/64 steps a period with Richardson): Ubar/Ubar_qs = 0.964, 0.729,
0.015 at nu eps = 0.1, 0.3, 1 (and -0.07 at 3, 32 steps only), against the shape gain G = 0.978, 0.832,
0.308, 0.047 of docs/physics.md 2.7 (the relaxing model: 0.979, 0.834, 0.316, 0.057). The mean falls much
faster than G beyond nu eps ~ 0.1 and changes sign between 1 and 3: at nu eps = 1 its O(eps) part is ~1 %
of the quasi-static one (resolution 0.3, 64 steps: 1.21e-6 and 2.97e-6 at eps = 0.05 and 0.1). A
mechanism the model leaves out would be B swimming by its own stroke: the P2 shape in A's strain and the
sliding surface of its own load relax with different times, so they fall out of phase (a squirmer's
non-reciprocal stroke, O(eps nu eps / L^2)); not derived here.

Cost (on 2 cores shared with other work, ~0.7 of one core): 5-6 quasi-Newton iterations a step (~0.1-0.15
s each), 0.6-0.8 s a step at resolution 0.2 (25k unknowns), 1.0-1.2 s at 0.1 (34k); periods to repeat to
1e-4: 2 at nu eps <= 0.3, 4 at 1, 8 at 3 (from rest, the first period carries a transient ~10^3 Ubar).
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu
from skfem import Basis, ElementTriP1, ElementTriP2, ElementVector, LinearForm

from . import _mesh
from ._anderson import Anderson
from ._checks import ConvergenceError, check_iteration, check_positive
from .cycle import mean_velocity as quasi_static_mean
from .dynamic import _COEFFICIENTS, KAPPA, DynamicPair, _check_pair_geometry
from .fluid import INTORDER as FLUID_INTORDER
from .pair import _laplace
from .shape import surface_shape
from .solid import _stress_power, _volume_change

# BDF2 is second order only once the cycle is resolved; below 8 steps a period the sine is not.
MIN_STEPS_PER_PERIOD = 8
# Anderson memory on the preconditioned residual: as pair.py's fixed point (10 converged no faster, measured).
ANDERSON_MEMORY = 5
# A's force row per unit force, per radian: 6 pi f_A over 2 pi (the residual's scale, times eps).
_FORCE_PER_RADIAN = 3.0
TAU_2_PER_EPS = KAPPA["strain"]
# Changes of the cycle mean below this (U_ch) are the solves' noise (~0.05 tol U_ch a step, measured).
_MEAN_FLOOR = 1e-12


# The rows of fluid.py's Stokes matrix applied to a state, as linear forms of the interpolated velocity and
# pressure: a quarter of the cost of assembling the matrix on every moved mesh (0.05 against 0.2 s measured,
# 12 test functions an element against 144 pairs), equal to it to round-off (the tests).
@LinearForm
def _momentum_rows(eta, w):
    r, v, p = w.x[0], w["v"], w["p"]
    dv, de = v.grad, eta.grad
    meridian = 2.0 * (dv[0][0] * de[0][0] + dv[1][1] * de[1][1]) + (dv[0][1] + dv[1][0]) * (
        de[0][1] + de[1][0]
    )
    return meridian * r + 2.0 * v[0] * eta[0] / r - p * ((de[0][0] + de[1][1]) * r + eta[0])


@LinearForm
def _continuity_rows(q, w):
    r, v = w.x[0], w["v"]
    return -((v.grad[0][0] + v.grad[1][1]) * r + v[0]) * q


def stokes_rows(mesh, state: np.ndarray) -> np.ndarray:
    """``fluid._assemble(mesh) @ state`` (``state``: vector P2 velocity, then P1 pressure) without the
    matrix."""
    velocity = Basis(mesh, ElementVector(ElementTriP2()), intorder=FLUID_INTORDER)
    pressure = velocity.with_element(ElementTriP1())
    fields = {"v": velocity.interpolate(state[: velocity.N]), "p": pressure.interpolate(state[velocity.N :])}
    return np.concatenate(
        [_momentum_rows.assemble(velocity, **fields), _continuity_rows.assemble(pressure, **fields)]
    )


def check_count(name: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ValueError(f"{name} must be an int >= {minimum}, got {value!r}")
    return value


def _check_run(eps, nu, steps_per_period, tol, max_iterations, cycle_tol, max_periods):
    """The inputs of a periodic run, checked (ValueError) before anything is meshed."""
    eps, nu = check_positive("eps", eps), check_positive("nu", nu)
    steps_per_period = check_count("steps_per_period", steps_per_period, MIN_STEPS_PER_PERIOD)
    tol, max_iterations = check_iteration(tol, max_iterations)
    cycle_tol = check_positive("cycle_tol", cycle_tol)
    max_periods = check_count("max_periods", max_periods, 2)
    return eps, nu, steps_per_period, tol, max_iterations, cycle_tol, max_periods


@dataclass(frozen=True)
class March:
    """Steps from rest under ``force(t)``. ``t``: the times ``dt, 2 dt, ..`` after each step (R0/U_ch);
    ``U_A``, ``U_B``: the velocities there (U_ch); ``delta``: B's P2 shape (the Legendre coefficient
    ``a_2`` of its radius about the deformed centroid, less the discrete rest sphere's; R0);
    ``histories``: each step's residuals (inf-norm over ``3 eps``) per iteration; ``seconds``: wall time."""

    eps: float
    dt: float
    t: np.ndarray
    U_A: np.ndarray
    U_B: np.ndarray
    delta: np.ndarray
    histories: tuple[tuple[float, ...], ...]
    seconds: float

    @property
    def iterations(self) -> np.ndarray:
        """Residual evaluations of each step (the last one met the tolerance)."""
        return np.array([len(h) for h in self.histories])

    @property
    def U_mid(self) -> np.ndarray:
        return 0.5 * (self.U_A + self.U_B)


@dataclass(frozen=True)
class PeriodicSolution:
    """The periodic state under ``f = sin(nu t)`` at fixed L. ``value``: ``Ubar = <(U_A + U_B)/2>`` over the
    last period (U_ch); ``means``: that mean over each period from rest; ``estimate``: what is left of
    the transient, ``|means[-1] - means[-2]| rho/(1 - rho)``, ``rho = exp(-T/tau_2)``; ``last``: the
    last period's time series (``March``, its ``t`` from the start); ``iterations``: residual evaluations
    of every step; ``final_residuals``: each step's last residual; ``dofs``: unknowns per step;
    ``seconds``: wall time (factorisations included, meshing not)."""

    eps: float
    L: float
    nu: float
    steps_per_period: int
    dt: float
    value: float
    means: tuple[float, ...]
    estimate: float
    last: March
    iterations: np.ndarray
    final_residuals: np.ndarray
    dofs: int
    seconds: float

    @property
    def periods(self) -> int:
        return len(self.means)

    @property
    def seconds_per_step(self) -> float:
        return self.seconds / self.iterations.size


class UnsteadyPair:
    """The pair at separation ``L``, discretised once: ``DynamicPair``'s meshes, unknowns and linearised
    pencil (the quasi-Newton's operator) and ``pair.py``'s harmonic extension of B's surface displacement
    into the fluid (factorised once). ``resolution``: element size on the spheres (R0); ``r_out``: outer
    radius (R0, default ``100 L`` as ``PairModel``: the same meshes as the quasi-static reference);
    ``growth``: ratio of successive element layers."""

    def __init__(self, L, *, resolution: float = 0.1, r_out: float | None = None, growth: float = 1.1):
        _check_pair_geometry(L, resolution, r_out, growth)
        self.linear = DynamicPair(L, resolution=resolution, r_out=r_out, growth=growth)
        self.L, self.meshes, self.solid = self.linear.L, self.linear.meshes, self.linear.solid
        fluid = self.meshes.fluid
        self._n_f = fluid.doflocs.shape[1]
        self._N_f = 2 * self._n_f + fluid.nvertices
        self._surface, self._to_solid = self.linear._surface_f, self.linear._to_solid
        self._extension = self._factorise_extension()
        rest = self.solid.rest()
        # The solid's exact tangent at rest (not DynamicPair's linear-elastic block, which lacks the
        # neo-Hookean grad-div term off the discrete divergence-free space: twice the iterations).
        tangent = self.solid._residual_and_tangent(rest.u, rest.q, 0.0, np.zeros(self.solid.n_u))[1]
        self._solid_tangent = tangent[:-1, :-1]
        self._rest_a2 = surface_shape(self.meshes.solid, np.zeros(self.solid.n_u)).coefficients[2]
        self._factors: dict = {}

    @property
    def dofs(self) -> int:
        return self.linear.n

    def _factorise_extension(self):
        """``PairModel``'s extension: LU factors of the Laplacian on the base fluid mesh per component, r
        held on every boundary (zero on the axis), z on the spheres and the outer circle (the axis slides)."""
        fluid = self.meshes.fluid
        laplacian = _laplace.assemble(Basis(fluid, ElementTriP2())).tocsr()
        names = list(fluid.boundaries)
        factors = []
        for held in (names, [name for name in names if name != "axis"]):
            fixed = np.unique(np.concatenate([_mesh.boundary_nodes(fluid, name) for name in held]))
            free = np.setdiff1d(np.arange(self._n_f), fixed)
            factors.append((free, splu(laplacian[free][:, free].tocsc()), laplacian[free][:, self._surface]))
        return factors

    def moved_fluid_mesh(self, u: np.ndarray):
        """The base fluid mesh with B's surface nodes moved by the solid displacement ``u`` (P2 dofs,
        ``2 i + c``) and every other node by its harmonic extension."""
        fluid = self.meshes.fluid
        on_surface = np.stack([u[2 * self._to_solid], u[2 * self._to_solid + 1]])
        displacement = np.zeros_like(fluid.doflocs)
        displacement[:, self._surface] = on_surface
        for component, (free, lu, coupling) in enumerate(self._extension):
            displacement[component, free] = lu.solve(-(coupling @ on_surface[component]))
        return replace(fluid, doflocs=fluid.doflocs + displacement)

    def _stacked(self, y: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """The stacked vector (fluid velocity and pressure, solid displacement and pressure) of the unknowns
        ``y`` and the scheme's rate ``rate`` of them (B's surface velocity is ``U_B + rate of w``)."""
        return self.linear._T0 @ y + self.linear._T1 @ rate

    def residual(self, eps: float, y: np.ndarray, rate: np.ndarray, f: float) -> np.ndarray:
        """The exact residual of one step (shape ``(dofs,)``): Stokes on the fluid mesh moved with B's
        surface (times eps), the neo-Hookean solid (``q = 1 + p``), B's fluid rows added to its solid rows,
        A's force row, the gauge, less the loads of ``f_A = f``, ``f_B = -f``."""
        linear = self.linear
        z = self._stacked(y, rate)
        fluid, solid = z[: self._N_f], z[self._N_f :]
        u, q = solid[: self.solid.n_u], 1.0 + solid[self.solid.n_u :]
        fluid_rows = stokes_rows(self.moved_fluid_mesh(u), fluid) if u.any() else linear._blocks[0] @ fluid
        fields = {"u": self.solid.displacement.interpolate(u), "q": self.solid.pressure.interpolate(q)}
        rows = np.concatenate(
            [
                eps * fluid_rows,
                _stress_power.assemble(self.solid.displacement, **fields),
                -_volume_change.assemble(self.solid.pressure, **fields),
            ]
        )
        loads = eps * f * (linear._loads[:, 0] - linear._loads[:, 1])
        return np.append(linear._R @ rows, linear._gauge @ y) - loads

    def pencil(self, eps: float) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """``(M0, M1)``: the residual's Jacobian at rest is ``M0 + (alpha/dt) M1`` (``DynamicPair.pencil``
        with the neo-Hookean tangent at rest as the solid's block)."""
        linear = self.linear
        A = sp.block_diag([eps * linear._blocks[0], self._solid_tangent], format="csr")
        M0 = sp.vstack([linear._R @ A @ linear._T0, linear._gauge]).tocsc()
        M1 = sp.vstack([linear._R @ A @ linear._T1, sp.csr_matrix((1, self.dofs))]).tocsc()
        return M0, M1

    def _factor(self, eps: float, dt: float, alpha: float):
        """The LU factors of ``M0 + (alpha/dt) M1`` for ``eps``; the last (eps, dt)'s only are kept."""
        if self._factors.get("key") != (eps, dt):
            M0, M1 = self.pencil(eps)
            self._factors = {"key": (eps, dt), "pencil": (M0, M1)}
        if alpha not in self._factors:
            M0, M1 = self._factors["pencil"]
            self._factors[alpha] = splu((M0 + (alpha / dt) * M1).tocsc(), permc_spec="COLAMD")
        return self._factors[alpha]

    def stepper(self, eps, dt, *, tol: float = 1e-9, max_iterations: int = 30) -> _Stepper:
        """A time stepper from rest for ``eps`` and step ``dt`` (R0/U_ch)."""
        eps, dt = check_positive("eps", eps), check_positive("dt", dt)
        tol, max_iterations = check_iteration(tol, max_iterations)
        return _Stepper(self, eps, dt, tol, max_iterations)

    def march(
        self, eps, force: Callable[[float], float], dt, steps: int, *, tol: float = 1e-9, max_iterations=30
    ) -> March:
        """``steps`` steps of ``dt`` from rest under ``f_A = force(t)``, ``f_B = -force(t)``."""
        if not callable(force):
            raise ValueError(f"force must be a function of t, got {force!r}")
        steps = check_count("steps", steps, 1)
        stepper = self.stepper(eps, dt, tol=tol, max_iterations=max_iterations)
        return stepper.advance(force, steps)

    def periodic(
        self,
        eps,
        nu,
        steps_per_period: int = 64,
        *,
        tol: float = 1e-9,
        max_iterations: int = 30,
        cycle_tol: float = 1e-4,
        max_periods: int = 60,
    ) -> PeriodicSolution:
        """The periodic state under ``f = sin(nu t)`` (module docstring): whole periods of
        ``steps_per_period`` BDF2 steps from rest until the cycle mean repeats to ``cycle_tol`` (relative);
        ``ConvergenceError`` (its residual the estimate) when it has not after ``max_periods``."""
        eps, nu, steps_per_period, tol, max_iterations, cycle_tol, max_periods = _check_run(
            eps, nu, steps_per_period, tol, max_iterations, cycle_tol, max_periods
        )
        start = time.perf_counter()
        period = 2.0 * math.pi / nu
        dt = period / steps_per_period
        rho = math.exp(-period / (TAU_2_PER_EPS * eps))
        stepper = self.stepper(eps, dt, tol=tol, max_iterations=max_iterations)
        force = lambda t: math.sin(nu * t)  # noqa: E731
        means, runs = [], []
        while True:
            run = stepper.advance(force, steps_per_period)
            runs.append(run)
            means.append(float(run.U_mid.mean()))  # the periodic trapezoidal rule
            if len(means) >= 2:
                estimate = abs(means[-1] - means[-2]) * rho / (1.0 - rho)
                if estimate <= cycle_tol * abs(means[-1]) + _MEAN_FLOOR:
                    break
                if len(means) == max_periods:
                    raise ConvergenceError(
                        f"the cycle mean did not repeat to {cycle_tol:g} in {max_periods} periods "
                        f"(Ubar = {means[-1]:.6e})",
                        estimate,
                    )
        histories = [h for r in runs for h in r.histories]
        return PeriodicSolution(
            eps=eps,
            L=self.L,
            nu=nu,
            steps_per_period=steps_per_period,
            dt=dt,
            value=means[-1],
            means=tuple(means),
            estimate=estimate,
            last=run,
            iterations=np.array([len(h) for h in histories]),
            final_residuals=np.array([h[-1] for h in histories]),
            dofs=self.dofs,
            seconds=time.perf_counter() - start,
        )


class _Stepper:
    """The state of one march (the unknowns at the last two levels) and its step."""

    def __init__(self, model: UnsteadyPair, eps: float, dt: float, tol: float, max_iterations: int):
        self.model, self.eps, self.dt, self.tol, self.max_iterations = model, eps, dt, tol, max_iterations
        # The unknowns at the last three levels (rest before the start).
        self.levels = [np.zeros(model.dofs)] * 3
        self.steps = 0

    @property
    def y(self) -> np.ndarray:
        return self.levels[0]

    def step(self, f: float) -> tuple[float, ...]:
        """One step to ``t + dt`` under ``f`` there; the residual history. The predictor extrapolates
        the last three levels quadratically (its error O(dt^3): ~1e-2 of the step at 32 steps a period)."""
        model, eps, dt = self.model, self.eps, self.dt
        name = "euler" if self.steps == 0 else "bdf2"  # BDF2 needs two past levels
        alpha, beta, gamma = _COEFFICIENTS[name]
        lu = model._factor(eps, dt, alpha)
        y_n, y_old, y_older = self.levels
        history_rate = (beta * y_n + gamma * y_old) / dt
        y = 3.0 * (y_n - y_old) + y_older if self.steps >= 3 else y_n
        scale = _FORCE_PER_RADIAN * eps
        accelerate = Anderson(ANDERSON_MEMORY)
        history = []
        while True:
            F = model.residual(eps, y, alpha / dt * y + history_rate, f)
            history.append(float(np.abs(F).max() / scale))
            if not math.isfinite(history[-1]):
                raise ConvergenceError(f"step {self.steps + 1} gave a non-finite residual", history[-1])
            if history[-1] <= self.tol:
                break
            if len(history) == self.max_iterations:
                raise ConvergenceError(
                    f"step {self.steps + 1} did not converge in {self.max_iterations} iterations", history[-1]
                )
            y = accelerate(y, y - lu.solve(F))
        self.levels = [y, y_n, y_old]
        self.steps += 1
        return tuple(history)

    def advance(self, force: Callable[[float], float], steps: int) -> March:
        """``steps`` steps under ``f = force(t)``; the outputs after each."""
        start = time.perf_counter()
        model = self.model
        t = self.dt * (self.steps + np.arange(1, steps + 1))
        U_A, U_B, delta, histories = np.empty(steps), np.empty(steps), np.empty(steps), []
        for k in range(steps):
            histories.append(self.step(float(force(t[k]))))
            U_A[k], U_B[k] = self.y[-2], self.y[-1]
            u = self.model._stacked(self.y, np.zeros_like(self.y))[model._N_f :][: model.solid.n_u]
            delta[k] = surface_shape(model.meshes.solid, u).coefficients[2] - model._rest_a2
        return March(
            eps=self.eps,
            dt=self.dt,
            t=t,
            U_A=U_A,
            U_B=U_B,
            delta=delta,
            histories=tuple(histories),
            seconds=time.perf_counter() - start,
        )


def cycle_mean(
    eps,
    L,
    nu,
    *,
    steps_per_period: int = 64,
    resolution: float = 0.1,
    r_out: float | None = None,
    growth: float = 1.1,
    tol: float = 1e-9,
    max_iterations: int = 30,
    cycle_tol: float = 1e-4,
    max_periods: int = 60,
) -> PeriodicSolution:
    """The periodic state of the pair at fixed L under ``f = sin(nu t)`` on a fresh ``UnsteadyPair`` (see
    ``UnsteadyPair.periodic``); every input is checked before meshing."""
    run = _check_run(eps, nu, steps_per_period, tol, max_iterations, cycle_tol, max_periods)
    _check_pair_geometry(L, resolution, r_out, growth)
    model = UnsteadyPair(L, resolution=resolution, r_out=r_out, growth=growth)
    eps, nu, steps_per_period, tol, max_iterations, cycle_tol, max_periods = run
    return model.periodic(
        eps,
        nu,
        steps_per_period,
        tol=tol,
        max_iterations=max_iterations,
        cycle_tol=cycle_tol,
        max_periods=max_periods,
    )


# --- The table: Ubar of the periodic state against nu eps, with its error bars ---------------------------

FREQUENCIES = (0.03, 0.1, 0.3, 1.0, 3.0, 10.0)  # nu eps
SEPARATIONS = (10.0, 6.0, 4.0)  # far first: the smallest loads converge fastest
LOADS = (0.1, 0.2)  # eps; 0.2 where every step converges
FINE, COARSE = 0.1, 0.2
STEPS_PER_PERIOD = 64
CYCLE_TOL = 1e-4
DEFAULT_PATH = Path(__file__).with_name("unsteady.json")


def _point(fine: UnsteadyPair, coarse: UnsteadyPair, eps: float, x: float, steps: int) -> dict:
    """One table entry at ``nu eps = x``: the fine mesh at ``steps`` steps a period, the same at half as
    many (the step's error bar, and Richardson's extrapolation in dt^2) and the coarse mesh."""
    nu = x / eps
    runs = {
        "fine": fine.periodic(eps, nu, steps, cycle_tol=CYCLE_TOL),
        "doubled_step": fine.periodic(eps, nu, steps // 2, cycle_tol=CYCLE_TOL),
        "coarse": coarse.periodic(eps, nu, steps, cycle_tol=CYCLE_TOL),
    }
    value = runs["fine"].value
    return dict(
        nu=nu,
        value=value,
        extrapolated=value + (value - runs["doubled_step"].value) / 3.0,
        step_error=abs(value - runs["doubled_step"].value),
        mesh_error=abs(value - runs["coarse"].value),
        model_gain=1.0 / (1.0 + (TAU_2_PER_EPS * x) ** 2),
        runs={
            name: dict(
                value=run.value,
                means=list(run.means),
                estimate=run.estimate,
                steps_per_period=run.steps_per_period,
                periods=run.periods,
                iterations_per_step=float(run.iterations.mean()),
                worst_residual=float(run.final_residuals.max()),
                seconds=run.seconds,
                dofs=run.dofs,
            )
            for name, run in runs.items()
        },
    )


def build(
    separations=SEPARATIONS,
    loads=LOADS,
    frequencies=FREQUENCIES,
    fine=FINE,
    coarse=COARSE,
    steps=STEPS_PER_PERIOD,
    progress=print,
    path: Path | None = None,
    resume: bool = False,
) -> dict:
    """Every point of the table (``_point``) and, per (L, eps), the quasi-static fixed-L cycle mean on the
    fine mesh (``cycle.mean_velocity``, the nu -> 0 limit); written to ``path`` after each point. With
    ``resume`` the points already in ``path`` (same settings) are kept. A point whose steps do not
    converge is recorded as ``{"failed": reason}`` and the larger frequencies of that eps skipped."""
    settings = dict(
        separations=[float(L) for L in separations],
        loads=[float(e) for e in loads],
        frequencies=[float(x) for x in frequencies],
        fine=float(fine),
        coarse=float(coarse),
        steps_per_period=int(steps),
        cycle_tol=CYCLE_TOL,
    )
    start = time.perf_counter()
    entries, quasi_static = {}, {}
    if resume and path is not None and path.exists():
        done = json.loads(path.read_text())
        if done["settings"] != settings:
            raise ValueError(f"{path} was computed with other settings; rerun without --resume")
        entries, quasi_static = done["entries"], done["quasi_static"]
        start -= done["seconds"]

    def table():
        return dict(
            description="elastoswim unsteady reference: the nonlinear pair stepped in time at fixed L "
            "(elastoswim/reference/unsteady.py); Ubar against nu eps",
            settings=settings,
            quasi_static=quasi_static,
            entries=entries,
            seconds=time.perf_counter() - start,
            machine=f"{platform.machine()}, Python {platform.python_version()}",
        )

    for L in separations:
        models = None
        for eps in loads:
            key = f"L={float(L)!r},eps={float(eps)!r}"
            todo = [x for x in frequencies if f"{key},x={float(x)!r}" not in entries]
            if not todo:
                continue
            models = models or (UnsteadyPair(L, resolution=fine), UnsteadyPair(L, resolution=coarse))
            if key not in quasi_static:
                begin = time.perf_counter()
                try:
                    mean = quasi_static_mean(eps, L, points=4, resolution=fine)
                    quasi_static[key] = dict(value=mean.value, estimate=mean.estimate, seconds=mean.seconds)
                except ConvergenceError as error:
                    quasi_static[key] = {"failed": str(error)}
                progress(f"{key} quasi-static: {time.perf_counter() - begin:.0f} s")
            for x in todo:
                begin = time.perf_counter()
                name = f"{key},x={float(x)!r}"
                point = dict(L=float(L), eps=float(eps), x=float(x))
                try:
                    point |= _point(*models, eps, x, steps)
                    errors = f"dt {point['step_error']:.1e}, mesh {point['mesh_error']:.1e}"
                    summary = f"Ubar = {point['value']:.6e} ({errors})"
                except ConvergenceError as error:
                    point["failed"] = summary = str(error)
                point["seconds"] = time.perf_counter() - begin
                entries[name] = point
                progress(f"{name}: {summary}, {point['seconds']:.0f} s")
                if path is not None:
                    path.write_text(json.dumps(table(), indent=1))
                if "failed" in point:
                    break
    return table()


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="Compute the unsteady full-order table of Ubar(nu eps).")
    parser.add_argument("--out", type=Path, default=DEFAULT_PATH)
    parser.add_argument("--quick", action="store_true", help="one L, two frequencies, coarse (a smoke test)")
    parser.add_argument("--resume", action="store_true", help="keep the points already in --out")
    args = parser.parse_args(argv)
    options = dict(path=args.out, resume=args.resume)
    if args.quick:
        options |= dict(
            separations=(10.0,), loads=(0.1,), frequencies=(0.1, 1.0), fine=0.3, coarse=0.4, steps=16
        )
    table = build(**options)
    print(f"wrote {args.out} in {table['seconds']:.0f} s")


if __name__ == "__main__":
    main()
