"""Time-dependent full-order check of B's shape relaxation, linearised and monolithic: one elastic sphere
stepped in time, and the pair (rigid A, elastic B) in the frequency domain.

The problem is the O(eps) limit that ``docs/physics.md`` section 2.7 derives: an incompressible *linear*
elastic unit sphere (the small-strain limit of the neo-Hookean solid of ``solid.py``), inertialess, in
Stokes flow on the *fixed reference geometry*, the no-slip condition carrying the deformation rate: on
the reference surface the fluid velocity is ``du/dt``, ``u`` the solid's total displacement (its mean is
the centroid's, so ``du/dt`` holds ``U_B`` and the surface's own motion). Linearising removes the mesh
motion; what is left is exactly what the theory states, and its relaxation times are
``tau = kappa eps`` (``kappa_1 = 2/3`` for the l = 1 sliding mode, ``kappa_2 = 3/2`` for the homogeneous
P2 mode).

Units as in the package: lengths in R0, time in R0/U_ch, fluid stresses in eta_f U_ch/R0 (viscosity 1),
solid stresses in the shear modulus; traction continuity ``sigma_s n = eps sigma_f n``. Both media obey
the same equations (``-div sigma = b``, ``div = 0``, ``sigma = -p I + grad + grad^T``), so both use the
Stokes forms of ``fluid.py``: Taylor-Hood P2/P1, measure ``r dr dz``, hoop terms; the meshes are
``_mesh.build(None, ...)`` (B alone, the fluid and solid sharing B's surface nodes, the mesh that
``solve_single`` uses for the same settings).

Monolithic: one sparse system per step in (fluid velocity, fluid pressure, solid displacement, solid
pressure). The fluid's surface velocity is not an unknown: it is the scheme's rate of the solid's surface
displacement, ``(u^{n+1} - u^n)/dt`` (backward Euler) or ``(3 u^{n+1} - 4 u^n + u^{n-1})/(2 dt)``
(BDF2, its first step by backward Euler); the test functions are continuous across the surface, so the
solid's and eps times the fluid's nodal forces add on the shared nodes (traction continuity, weakly).
Written as ``(K0 + (alpha/dt) K1) y^{n+1} = b + history``, the matrix is factorised once per scheme and
step (a partitioned Dirichlet-Neumann iteration diverges once dt is below the relaxation time). The
same pencil gives the space-discrete relaxation times directly: ``(K0 + sigma K1) phi = 0`` has
``sigma = -1/tau`` (shift-invert Arnoldi, ``relaxation_times``), the reference for step convergence.

Loads, stepped on at t = 0 from rest: ``"force"``, the dead body force ``(9/2) eps f`` per reference
volume in +z (``6 pi f`` in fluid units; spread over the discrete volume as ``pair.py`` does), ``v = 0``
on the outer circle; ``"strain"``, the ambient flow ``v = E x``, ``E = E0 diag(-1/2, -1/2, 1)``, imposed
on the outer circle ``r_out`` (the sphere's disturbance there, O(r_out^-2), is then missing: its
effect on B is O(r_out^-3)). Outputs: the centroid velocity U (the scheme's rate of the volume mean of
u_z) and ``delta``, the P2 Legendre coefficient of the radial surface displacement (``r = 1 + delta
P2``; ``delta = D_zz`` for ``u = D x``). Needs scipy, scikit-fem, gmsh; imports no JAX.

Accuracy (measured): the pencil's tau_h converges like h^3 (resolution 0.2 / 0.1 / 0.05: tau_2
-1.0e-3 / +1.3e-4 / +2.1e-5, tau_1 +4.6e-4 / +4.9e-5 / +7.1e-6 relative); the fitted tau converges at the
scheme's order in dt (BDF2: about -0.35 (dt/tau)^2 relative); r_out >= 100 leaves tau_2 within 3e-5.
The discretisation also has a few pole-localised modes with kappa near 3/2 (1.42-1.62 at resolution
0.2): a strain step excites them slightly, which biases the fitted tau_2 by ~+2e-3 at resolution 0.2
and by less than 1e-4 at 0.1.

The pair in the frequency domain (``DynamicPair``, ``frequency_response``): rigid A at z = 0 and B at
z = L (``_mesh.build(L, ...)``), forces ``6 pi f_A e_z`` on A and the body force of ``f_B`` on B,
``f = Re(f_hat e^{i omega t})``. The same linearisation, with A's velocity ``U_A`` an unknown (its
Dirichlet value on A; its force balance the sum of A's axial fluid rows) and B's displacement split as
``c e_z + w``, ``w`` with its centroid at rest (a gauge row): B's surface velocity is
``U_B + i omega w`` (``U_B = i omega c``), so the system ``(M0 + i omega M1) y = b`` stays regular at
omega = 0, where it is the quasi-static linear response (the rigid pair's velocities, B's shape under
its loads). One real factorisation of the 2x2 block form per frequency, both unit forces at once.
Outputs per unit force: ``U_A``, ``U_B`` and B's P2 shape ``delta`` (P2 coefficient of u . n about B's
centre: the centroid's translation has none). In the linear problem eps only scales time: ``delta/eps``
and U depend on omega eps alone (checked to round-off). Measured against the model of docs/physics.md
2.7 (every O(eps) P2 term relaxing as ``1/(1 + (3/2) i omega eps)``), resolution 0.1, eps = 0.1:
``|H/H_model - 1|`` at most 3.1e-3 (L = 4), 2.6e-3 (L = 6), 9.3e-4 (L = 10) for omega eps in
[0.03, 10], unchanged from resolution 0.2 to 3e-4 (physics, not mesh: B's own reflected load relaxes
differently); ``delta(0)`` within 2.2e-4 of the model's quasi-static shape; ``U(0)`` within 2e-5 of
the exact approach mobility. About 3 s per frequency at resolution 0.1 (~30k unknowns).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, eigs, splu
from skfem import ElementTriP2, ElementVector, FacetBasis, LinearForm

from . import _mesh
from ._checks import ConvergenceError, check_positive, check_resolution, check_separation, finite
from .fluid import _assemble as _stokes_matrix
from .pair import BODY_FORCE, R_OUT_SINGLE, default_r_out
from .solid import Solid

LOADS = ("force", "strain")
SCHEMES = ("euler", "bdf2")
# The exact relaxation times over eps (docs/physics.md 2.7): the l = 1 sliding mode, the P2 mode.
KAPPA = {"force": 2.0 / 3.0, "strain": 1.5}
# BDF2 as alpha u^{n+1} + beta u^n + gamma u^{n-1} (over dt); backward Euler the same with gamma = 0.
_COEFFICIENTS = {"euler": (1.0, -1.0, 0.0), "bdf2": (1.5, -2.0, 0.5)}
# The smallest outer radius: the grading needs room, and r_out^-3 (strain) must stay small.
_R_OUT_MIN = 10.0


def _radial_p2_about(z_centre: float) -> LinearForm:
    """``(5/2) int (eta . n) P2(cos theta) dA`` per radian: the P2 coefficient of the radial
    displacement on the unit sphere centred at ``z_centre`` (``dA = R ds``, ``cos theta = Z / |X|``,
    ``Z`` from the centre)."""

    @LinearForm
    def radial_p2(eta, w):
        R, Z = w.x[0], w.x[1] - z_centre
        cosine = Z / np.sqrt(R**2 + Z**2)
        normal = eta[0] * w.n[0] + eta[1] * w.n[1]
        return 2.5 * normal * 0.5 * (3.0 * cosine**2 - 1.0) * R

    return radial_p2


_radial_p2 = _radial_p2_about(0.0)


def _shared_surface(fluid, solid: Solid) -> tuple[np.ndarray, np.ndarray]:
    """B's fluid surface nodes and the solid node at each (one gmsh model: matched by position)."""
    surface_f = _mesh.boundary_nodes(fluid, "B")
    solid_points = solid.displacement.mesh.doflocs[:, solid.surface_nodes]
    gap = np.linalg.norm(fluid.doflocs[:, surface_f, None] - solid_points[:, None, :], axis=0)
    to_solid = solid.surface_nodes[np.argmin(gap, axis=1)]
    if np.max(gap.min(axis=1)) > 1e-12 or np.unique(to_solid).size != surface_f.size:
        raise RuntimeError("the fluid and solid meshes do not share B's surface nodes")
    return surface_f, to_solid


def _layout(meshes):
    """``(solid, n_f, n_s, N_f, N, surface_f, to_solid)`` of the stacked vector (fluid velocity and pressure,
    then solid displacement and pressure): B's solid, the P2 node counts, the fluid block's size, the
    total, and B's shared surface nodes in both meshes."""
    fluid, solid_mesh = meshes.fluid, meshes.solid
    solid = Solid(solid_mesh)
    n_f, n_s = fluid.doflocs.shape[1], solid_mesh.doflocs.shape[1]
    N_f = 2 * n_f + fluid.nvertices
    N = N_f + 2 * n_s + solid_mesh.nvertices
    return (solid, n_f, n_s, N_f, N, *_shared_surface(fluid, solid))


def check_load(load) -> str:
    if load not in LOADS:
        raise ValueError(f"load must be one of {LOADS}, got {load!r}")
    return load


def check_scheme(scheme) -> str:
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {SCHEMES}, got {scheme!r}")
    return scheme


def check_steps(steps) -> int:
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise ValueError(f"steps must be an int >= 1, got {steps!r}")
    return steps


def _check_geometry(resolution, r_out, growth) -> tuple[float, float, float]:
    resolution = check_resolution(resolution)
    r_out = R_OUT_SINGLE if r_out is None else check_positive("r_out", r_out)
    if r_out < _R_OUT_MIN:
        raise ValueError(f"r_out must be >= {_R_OUT_MIN} (R0), got {r_out}")
    growth = finite("growth", growth)
    if not 1.0 < growth < 2.0:
        raise ValueError(f"growth must lie in (1, 2), got {growth}")
    return resolution, r_out, growth


@dataclass(frozen=True)
class StepResponse:
    """A step load switched on at t = 0 on B at rest. ``t``: the times ``dt, 2 dt, ..`` after each step;
    ``velocity``: the centroid velocity U there (U_ch); ``delta``: the P2 coefficient of the radial
    surface displacement (R0); ``amplitude``: f (force) or E0 (strain); ``dofs``: unknowns per step;
    ``seconds``: wall time of the stepping (factorisations included, meshing not)."""

    load: str
    scheme: str
    eps: float
    amplitude: float
    dt: float
    t: np.ndarray
    velocity: np.ndarray
    delta: np.ndarray
    dofs: int
    seconds: float

    @property
    def signal(self) -> np.ndarray:
        """The relaxing quantity of the load: U for ``"force"``, delta for ``"strain"``."""
        return self.velocity if self.load == "force" else self.delta

    def fit(self, start: float | None = None, stop: float | None = None) -> Relaxation:
        """The relaxation of ``signal`` over ``start <= t <= stop`` (default: 1 to 4 exact relaxation
        times for the force, 2 to 6 for the strain: past the scheme's start, before the slower discrete
        modes (the force case's l = 1 mode is the fastest of all) or round-off take over)."""
        tau = KAPPA[self.load] * self.eps
        default = (1.0, 4.0) if self.load == "force" else (2.0, 6.0)
        start = default[0] * tau if start is None else finite("start", start)
        stop = default[1] * tau if stop is None else finite("stop", stop)
        return fit_relaxation(self.t, self.signal, start, stop)


@dataclass(frozen=True)
class Relaxation:
    """``y(t) = limit + (y0 - limit) exp(-t/tau)`` fitted from successive increments: ``tau`` (mean over
    the window), ``spread`` (max - min of the per-step estimates over their mean: a single mode gives
    round-off), ``limit`` (the geometric tail added to the last point of the window)."""

    tau: float
    spread: float
    limit: float
    points: int


def fit_relaxation(t, y, start: float, stop: float) -> Relaxation:
    """Relaxation time of a uniformly sampled, exponentially settling ``y(t)`` from the ratios
    ``rho = dy_{n+1}/dy_n`` of successive increments in ``start <= t <= stop``: ``tau = -dt/ln rho``
    (exact for a single discrete mode, so its error is the scheme's). ``ValueError`` when the window
    holds fewer than 3 samples or the increments do not decay monotonically there."""
    t, y = np.asarray(t, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if t.ndim != 1 or t.shape != y.shape or t.size < 3:
        raise ValueError(f"t and y must be 1-D of the same length >= 3, got {t.shape} and {y.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(y))):
        raise ValueError("t and y must be finite")
    dt = np.diff(t)
    if np.any(dt <= 0) or np.ptp(dt) > 1e-9 * dt.mean():
        raise ValueError("t must be uniformly spaced and increasing")
    inside = np.flatnonzero((t >= start) & (t <= stop))
    if inside.size < 3:
        raise ValueError(f"the window [{start}, {stop}] holds {inside.size} samples; 3 are needed")
    increments = np.diff(y[inside[0] : inside[-1] + 1])
    ratios = increments[1:] / np.where(increments[:-1] == 0.0, np.inf, increments[:-1])
    if not np.all((ratios > 0.0) & (ratios < 1.0)):
        raise ValueError(
            "the increments do not decay monotonically in the window (no relaxation, or a window "
            "past round-off or before the scheme's start)"
        )
    taus = -dt[0] / np.log(ratios)
    rho = ratios[-1]
    return Relaxation(
        tau=float(taus.mean()),
        spread=float(np.ptp(taus) / taus.mean()),
        limit=float(y[inside[-1]] + increments[-1] * rho / (1.0 - rho)),
        points=int(inside.size),
    )


class DynamicSphere:
    """B alone, discretised once: meshes (``_mesh.build(None, ...)``), the Stokes blocks of the fluid and
    the solid, the pencil ``K0 + sigma K1`` of the monolithic system, the loads and the output
    functionals. ``resolution``: element size on the sphere (R0); ``r_out``: outer radius (R0, default
    1000 as for ``solve_single``); ``growth``: ratio of successive element layers."""

    def __init__(self, *, resolution: float = 0.1, r_out: float | None = None, growth: float = 1.1):
        resolution, r_out, growth = _check_geometry(resolution, r_out, growth)
        self.meshes = _mesh.build(None, resolution, r_out, growth)
        fluid, solid_mesh = self.meshes.fluid, self.meshes.solid
        self.solid, n_f, n_s, N_f, N, surface_f, to_solid = _layout(self.meshes)
        off = N_f  # solid dofs follow the fluid's in the stacked vector z

        axis_f, outer = _mesh.boundary_nodes(fluid, "axis"), _mesh.boundary_nodes(fluid, "outer")
        pinned = 2 * n_f + fluid.facets[0, fluid.boundaries["outer"][0]]  # p = 0 at one outer vertex
        held = np.concatenate(
            [2 * axis_f, 2 * outer, 2 * outer + 1, 2 * surface_f, 2 * surface_f + 1, [pinned]]
        )
        axis_s = off + 2 * _mesh.boundary_nodes(solid_mesh, "axis")
        free = np.setdiff1d(np.arange(N), np.concatenate([held, axis_s]))
        self.n, self._N, self._off = free.size, N, off
        column = np.full(N, -1)
        column[free] = np.arange(free.size)

        # Trial z = P0 y + (alpha/dt) Pg y + g and test Q = P0 + Pg: the fluid's surface velocity is the
        # rate of the solid's surface displacement; its test function equals the solid's (the forces add).
        P0 = sp.csr_matrix((np.ones(free.size), (free, np.arange(free.size))), shape=(N, self.n))
        fluid_dofs = np.concatenate([2 * surface_f, 2 * surface_f + 1])
        solid_cols = column[off + np.concatenate([2 * to_solid, 2 * to_solid + 1])]
        linked = solid_cols >= 0  # the poles' r components are held on the axis
        Pg = sp.csr_matrix(
            (np.ones(linked.sum()), (fluid_dofs[linked], solid_cols[linked])), shape=(N, self.n)
        )
        self._eps_blocks = (_stokes_matrix(fluid), _stokes_matrix(solid_mesh))
        Q = (P0 + Pg).T.tocsr()
        self._Q, self._P0, self._Pg = Q, P0, Pg

        # Unit loads (before eps and the amplitude): the body force on the solid's axial rows ...
        self._force_load = np.zeros(N)
        self._force_load[off : off + 2 * n_s] = (
            BODY_FORCE * (2.0 / 3.0) / self.solid.volume * self.solid.gauge
        )
        # ... and the ambient strain v = E x on the outer circle (E0 = 1), a Dirichlet value.
        self._strain_data = np.zeros(N)
        r, z = fluid.doflocs[:, outer]
        self._strain_data[2 * outer], self._strain_data[2 * outer + 1] = -0.5 * r, z

        # Outputs, as functionals of y: the centroid (mean u_z) and the P2 coefficient of u . n.
        facets = FacetBasis(
            solid_mesh, ElementVector(ElementTriP2()), facets=solid_mesh.boundaries["surface"], intorder=8
        )
        centroid = np.zeros(N)
        centroid[off : off + 2 * n_s] = self.solid.gauge / self.solid.volume
        p2 = np.zeros(N)
        p2[off : off + 2 * n_s] = _radial_p2.assemble(facets)
        self._centroid, self._p2 = centroid[free], p2[free]
        self._pencil: dict[float, tuple] = {}

    @property
    def dofs(self) -> int:
        return self.n

    def pencil(self, eps: float) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """``(K0, K1)`` for ``eps``: the step's matrix is ``K0 + (alpha/dt) K1``."""
        if eps not in self._pencil:
            fluid, solid = self._eps_blocks
            A = sp.block_diag([eps * fluid, solid], format="csr")
            self._pencil = {eps: ((self._Q @ A @ self._P0).tocsc(), (self._Q @ A @ self._Pg).tocsc(), A)}
        K0, K1, _ = self._pencil[eps]
        return K0, K1

    def _rhs(self, load: str, eps: float) -> np.ndarray:
        """The right-hand side of unit amplitude (f = 1 or E0 = 1) for ``eps``."""
        self.pencil(eps)
        A = self._pencil[eps][2]
        if load == "force":
            return self._Q @ (eps * self._force_load)
        return -(self._Q @ (A @ self._strain_data))

    def step_response(
        self, load: str, eps, amplitude, dt, steps: int, *, scheme: str = "bdf2"
    ) -> StepResponse:
        """March the step load ``load`` (``"force"``: f; ``"strain"``: E0 = ``amplitude``) from rest over
        ``steps`` steps of ``dt`` (R0/U_ch) with ``scheme`` (``"euler"`` or ``"bdf2"``)."""
        load, scheme = check_load(load), check_scheme(scheme)
        eps, amplitude = check_positive("eps", eps), finite("amplitude", amplitude)
        dt, steps = check_positive("dt", dt), check_steps(steps)
        start = time.perf_counter()
        K0, K1 = self.pencil(eps)
        rhs = amplitude * self._rhs(load, eps)
        history_matrix = K1 / dt
        factors = {}
        y_old, y = np.zeros(self.n), np.zeros(self.n)
        c_old, c = 0.0, 0.0
        U, delta = np.empty(steps), np.empty(steps)
        for n in range(steps):
            # BDF2 needs two past states: its first step is backward Euler.
            name = "euler" if n == 0 else scheme
            alpha, beta, gamma = _COEFFICIENTS[name]
            if name not in factors:
                factors[name] = splu((K0 + alpha * history_matrix).tocsc())
            y_new = factors[name].solve(rhs - history_matrix @ (beta * y + gamma * y_old))
            if not np.all(np.isfinite(y_new)):
                raise ConvergenceError(f"the {name} step {n + 1} gave a non-finite solution", np.inf)
            c_new = float(self._centroid @ y_new)
            U[n] = (alpha * c_new + beta * c + gamma * c_old) / dt
            delta[n] = float(self._p2 @ y_new)
            y_old, y, c_old, c = y, y_new, c, c_new
        return StepResponse(
            load=load,
            scheme=scheme,
            eps=eps,
            amplitude=amplitude,
            dt=dt,
            t=dt * np.arange(1, steps + 1),
            velocity=U,
            delta=delta,
            dofs=self.n,
            seconds=time.perf_counter() - start,
        )

    def steady_strain(self, eps, amplitude=1.0) -> float:
        """The quasi-static ``delta`` in the strain ``E0 = amplitude``: the surface at rest (no rate),
        the solid loaded by the flow past it (exact: ``(5/2) eps E0``)."""
        eps, amplitude = check_positive("eps", eps), finite("amplitude", amplitude)
        K0, _ = self.pencil(eps)
        # With the surface at rest a rigid translation costs nothing: hold the centroid (a multiplier,
        # the force that holds it, zero by symmetry up to the mesh's asymmetry) as solid.py does.
        gauge = sp.csc_matrix(self._centroid[:, None])
        system = sp.bmat([[K0, gauge], [gauge.T, None]], format="csc")
        rhs = np.append(amplitude * self._rhs("strain", eps), 0.0)
        y = splu(system).solve(rhs)[:-1]
        return float(self._p2 @ y)

    def relaxation_times(self, eps, near, count: int = 3) -> np.ndarray:
        """The ``count`` space-discrete relaxation times closest to ``near`` (R0/U_ch): ``(K0 + sigma K1)
        phi = 0``, ``tau = -1/sigma``, by shift-invert Arnoldi about ``sigma0 = -1/near``; sorted by the
        distance of sigma from sigma0. ``ConvergenceError`` when ARPACK does not converge."""
        eps, near = check_positive("eps", eps), check_positive("near", near)
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise ValueError(f"count must be an int >= 1, got {count!r}")
        K0, K1 = self.pencil(eps)
        sigma0 = -1.0 / near
        lu = splu((K0 + sigma0 * K1).tocsc())
        operator = LinearOperator((self.n, self.n), matvec=lambda x: lu.solve(K1 @ x), dtype=np.float64)
        try:
            theta = eigs(operator, k=count, which="LM", tol=1e-12, return_eigenvectors=False)
        except Exception as error:  # ARPACK's no-convergence error carries what it found
            raise ConvergenceError(f"shift-invert Arnoldi did not converge: {error}", np.inf) from None
        theta = theta[np.argsort(-np.abs(theta))]
        sigma = sigma0 - 1.0 / theta
        return np.real(-1.0 / sigma)


def step_response(
    load: str,
    eps,
    amplitude,
    dt,
    steps: int,
    *,
    scheme: str = "bdf2",
    resolution: float = 0.1,
    r_out: float | None = None,
    growth: float = 1.1,
) -> StepResponse:
    """One step response on a fresh ``DynamicSphere`` (see it and ``DynamicSphere.step_response``);
    every input is checked before meshing."""
    check_load(load), check_scheme(scheme), check_steps(steps)
    check_positive("eps", eps), finite("amplitude", amplitude), check_positive("dt", dt)
    _check_geometry(resolution, r_out, growth)
    model = DynamicSphere(resolution=resolution, r_out=r_out, growth=growth)
    return model.step_response(load, eps, amplitude, dt, steps, scheme=scheme)


# The quasi-static model of B's P2 shape (docs/physics.md 2.2, elastoswim/couplings.py), per eps f_A with
# f_B = -f_A and s = +1 (A behind B): A's strain (AMBIENT_SHAPE2) and B's own flow reflected by A
# (REFLECTED_SHAPE2, driven by f_B). Not imported: elastoswim.constants pulls in JAX.
_AMBIENT_SHAPE2 = {-2: -15.0 / 4.0, -4: 105.0 / 19.0}
_REFLECTED_SHAPE2 = {-5: 75.0 / 4.0}
# A's force row: 6 pi f_A (full 3-D, fluid units) per radian is 3 f_A, the solid's BODY_FORCE * (2/3).
_FORCE_PER_RADIAN = 3.0
# The relative residual a frequency solve must meet.
_SOLVE_RTOL = 1e-10


def model_shape(L, *, reflection: bool = True) -> float:
    """The model's quasi-static ``delta_2`` per ``eps f_A`` (``f_B = -f_A``, A behind B):
    ``-(15/4)/L^2 + (105/19)/L^4`` in A's strain, ``- (75/4)/L^5`` from B's reflected flow."""
    L = check_separation(L)
    if L is None:
        raise ValueError("model_shape needs a separation L > 2")
    value = sum(c * L**m for m, c in _AMBIENT_SHAPE2.items())
    if reflection:
        value -= sum(c * L**m for m, c in _REFLECTED_SHAPE2.items())  # f_B = -f_A
    return float(value)


def model_transfer(omega, eps):
    """The model's relaxation of every O(eps) P2 term, ``1/(1 + i omega tau_2)``, ``tau_2 = (3/2) eps``."""
    return 1.0 / (1.0 + 1j * np.asarray(omega, dtype=np.float64) * KAPPA["strain"] * eps)


def model_sliding(omega, eps):
    """The model's l = 1 response of B to its own force, ``U_B/f_B = (1 + i omega eps)/(1 + i omega
    tau_1)``, ``tau_1 = (2/3) eps`` (1 at omega = 0, 3/2 at high frequency)."""
    s = 1j * np.asarray(omega, dtype=np.float64) * eps
    return (1.0 + s) / (1.0 + KAPPA["force"] * s)


def check_omegas(omegas) -> np.ndarray:
    """Angular frequencies (R0/U_ch units): a non-empty 1-D array of finite numbers >= 0."""
    try:
        omegas = np.atleast_1d(np.asarray(omegas, dtype=np.float64))
    except (TypeError, ValueError):
        raise ValueError(f"omegas must be real numbers, got {omegas!r}") from None
    if omegas.ndim != 1 or omegas.size == 0:
        raise ValueError(f"omegas must be a non-empty 1-D sequence, got shape {omegas.shape}")
    if not np.all(np.isfinite(omegas)) or np.any(omegas < 0):
        raise ValueError(f"omegas must be finite and >= 0, got {omegas}")
    return omegas


def _check_pair_geometry(L, resolution, r_out, growth) -> tuple[float, float, float, float]:
    L = check_separation(L)
    if L is None:
        raise ValueError("the pair needs a separation L > 2 (B alone: DynamicSphere)")
    resolution = check_resolution(resolution)
    r_out = default_r_out(L) if r_out is None else check_positive("r_out", r_out)
    if r_out < 10.0 + 1.5 * L:
        raise ValueError(f"r_out must be >= 10 + 1.5 L = {10.0 + 1.5 * L} (R0), got {r_out}")
    growth = finite("growth", growth)
    if not 1.0 < growth < 2.0:
        raise ValueError(f"growth must lie in (1, 2), got {growth}")
    return L, resolution, r_out, growth


@dataclass(frozen=True)
class FrequencyResponse:
    """The pair's linear response to time-harmonic forces, ``f = Re(f_hat e^{i omega t})``.

    ``omega``: the angular frequencies (R0/U_ch); ``mobility[k, i, j]``: the complex amplitude of output
    i (``U_A``, ``U_B`` in U_ch, B's P2 shape ``delta`` in R0) per unit amplitude of force j (``f_A``
    alone, ``f_B`` alone) at ``omega[k]``; ``static``: the same at omega = 0 (the quasi-static linear
    response: the rigid pair's velocities, B's shape under the rigid pair's loads). ``dofs``: unknowns;
    ``seconds``: wall time of the solves (factorisations included, meshing and assembly not)."""

    L: float
    eps: float
    omega: np.ndarray
    mobility: np.ndarray
    static: np.ndarray
    dofs: int
    seconds: float

    def _swimmer(self, output: int, table: np.ndarray) -> np.ndarray:
        return table[..., output, 0] - table[..., output, 1]  # f_A = 1, f_B = -1

    @property
    def U_A(self) -> np.ndarray:
        """A's complex velocity per unit f_A under the swimmer's forces (f_B = -f_A)."""
        return self._swimmer(0, self.mobility)

    @property
    def U_B(self) -> np.ndarray:
        """B's complex (centroid) velocity per unit f_A, f_B = -f_A."""
        return self._swimmer(1, self.mobility)

    @property
    def delta(self) -> np.ndarray:
        """B's complex P2 shape amplitude per unit f_A, f_B = -f_A (R0; O(eps))."""
        return self._swimmer(2, self.mobility)

    @property
    def transfer(self) -> np.ndarray:
        """``H = delta(omega)/delta(0)``: the relaxation of B's P2 shape (the model: ``model_transfer``)."""
        return self.delta / self._swimmer(2, self.static)

    def part(self, force: str) -> np.ndarray:
        """The transfer of the shape driven by one force alone, ``"A"`` (A's flow) or ``"B"`` (B's own
        load, its flow reflected by A): ``delta_j(omega)/delta_j(0)``."""
        if force not in ("A", "B"):
            raise ValueError(f"force must be 'A' or 'B', got {force!r}")
        j = 0 if force == "A" else 1
        return self.mobility[:, 2, j] / self.static[2, j]


class DynamicPair:
    """The linearised pair, discretised once: rigid A at z = 0 (velocity ``U_A``, its force balance an
    equation), elastic B at z = L (surface velocity ``U_B + i omega w``, ``w`` its displacement about the
    centroid), meshes ``_mesh.build(L, ...)``. ``resolution``: element size on the spheres (R0); ``r_out``:
    outer radius (R0, default ``100 L`` as for ``PairModel``); ``growth``: ratio of successive layers."""

    def __init__(self, L, *, resolution: float = 0.1, r_out: float | None = None, growth: float = 1.1):
        L, resolution, r_out, growth = _check_pair_geometry(L, resolution, r_out, growth)
        self.L = L
        self.meshes = _mesh.build(L, resolution, r_out, growth)
        fluid, solid_mesh = self.meshes.fluid, self.meshes.solid
        self.solid, n_f, n_s, N_f, N, surface_f, to_solid = _layout(self.meshes)
        off = N_f
        surface_A = _mesh.boundary_nodes(fluid, "A")
        axis_f, outer = _mesh.boundary_nodes(fluid, "axis"), _mesh.boundary_nodes(fluid, "outer")
        pinned = 2 * n_f + fluid.facets[0, fluid.boundaries["outer"][0]]
        walls = [2 * outer, 2 * outer + 1, 2 * surface_A, 2 * surface_A + 1, 2 * surface_f, 2 * surface_f + 1]
        held = np.concatenate([2 * axis_f, *walls, [pinned]])
        axis_s = off + 2 * _mesh.boundary_nodes(solid_mesh, "axis")
        free = np.setdiff1d(np.arange(N), np.concatenate([held, axis_s]))
        n = free.size
        column = np.full(N, -1)
        column[free] = np.arange(n)
        P0 = sp.csr_matrix((np.ones(n), (free, np.arange(n))), shape=(N, n))
        fluid_dofs = np.concatenate([2 * surface_f, 2 * surface_f + 1])
        solid_cols = column[off + np.concatenate([2 * to_solid, 2 * to_solid + 1])]
        linked = solid_cols >= 0
        Pg = sp.csr_matrix((np.ones(linked.sum()), (fluid_dofs[linked], solid_cols[linked])), shape=(N, n))
        # The rigid velocities: U_A on A's axial fluid dofs, U_B on B's (the surface's translation).
        rigid = np.zeros((N, 2))
        rigid[2 * surface_A + 1, 0] = 1.0
        rigid[2 * surface_f + 1, 1] = 1.0
        rigid = sp.csr_matrix(rigid)
        # Trial z = T0 y + i omega T1 y; tests: the free rows with B's fluid rows added to the solid's
        # (traction continuity), and A's axial fluid rows summed (A's force balance).
        self._T0 = sp.hstack([P0, rigid]).tocsr()
        self._T1 = sp.hstack([Pg, sp.csr_matrix((N, 2))]).tocsr()
        self._R = sp.vstack([(P0 + Pg).T, rigid[:, 0].T]).tocsr()
        self._blocks = (_stokes_matrix(fluid), _stokes_matrix(solid_mesh))
        facets = FacetBasis(
            solid_mesh, ElementVector(ElementTriP2()), facets=solid_mesh.boundaries["surface"], intorder=8
        )
        centroid = np.zeros(N)
        centroid[off : off + 2 * n_s] = self.solid.gauge / self.solid.volume
        p2 = np.zeros(N)
        p2[off : off + 2 * n_s] = _radial_p2_about(self.meshes.z_B).assemble(facets)
        # The gauge row (w's centroid at rest: its translation is U_B's) closes the system.
        self._gauge = sp.csr_matrix(np.append(centroid[free], [0.0, 0.0])[None, :])
        self._p2 = np.append(p2[free], [0.0, 0.0])
        body = np.zeros(N)
        body[off : off + 2 * n_s] = BODY_FORCE * (2.0 / 3.0) / self.solid.volume * self.solid.gauge
        # Unit loads, per eps: column 0 f_A = 1 (A's force row), column 1 f_B = 1 (B's body force).
        self._loads = np.zeros((n + 2, 2))
        self._loads[n, 0] = _FORCE_PER_RADIAN
        self._loads[: n + 1, 1] = self._R @ body
        self._free, self._surface_f, self._to_solid = free, surface_f, to_solid
        self.n = n + 2

    @property
    def dofs(self) -> int:
        return self.n

    def pencil(self, eps: float) -> tuple[sp.csc_matrix, sp.csc_matrix]:
        """``(M0, M1)`` for ``eps``: the system at angular frequency omega is ``M0 + i omega M1``."""
        fluid, solid = self._blocks
        A = sp.block_diag([eps * fluid, solid], format="csr")
        M0 = sp.vstack([self._R @ A @ self._T0, self._gauge]).tocsc()
        M1 = sp.vstack([self._R @ A @ self._T1, sp.csr_matrix((1, self.n))]).tocsc()
        return M0, M1

    def solve(self, eps, omega) -> np.ndarray:
        """The complex solution vector per unit force (shape ``(dofs, 2)``: columns f_A = 1, f_B = 1) at
        ``omega`` (R0/U_ch, >= 0; 0 is the quasi-static linear response)."""
        eps = check_positive("eps", eps)
        if np.ndim(omega) != 0:
            raise ValueError("solve takes one omega; frequency_response takes several")
        omega = float(check_omegas(omega)[0])
        M0, M1 = self.pencil(eps)
        return self._solve(M0, M1, eps, omega)

    def _solve(self, M0, M1, eps: float, omega: float) -> np.ndarray:
        """One factorisation for both unit loads, refined once; ``ConvergenceError`` unless the relative
        residual is below ``_SOLVE_RTOL``. At omega > 0 the complex system is solved as its real 2x2 block
        form ``[[M0, -omega M1], [omega M1, M0]]`` (SuperLU's complex factorisation of the same matrix
        took 10-50x longer than the real one at equal fill, measured)."""
        rhs = eps * self._loads
        if omega == 0.0:
            M = M0
        else:
            M = sp.bmat([[M0, -omega * M1], [omega * M1, M0]], format="csc")
            rhs = np.concatenate([rhs, np.zeros_like(rhs)])
        lu = splu(M, permc_spec="COLAMD")
        y = lu.solve(rhs)
        y += lu.solve(rhs - M @ y)
        residual = float(np.max(np.linalg.norm(rhs - M @ y, axis=0) / np.linalg.norm(rhs, axis=0)))
        if not residual <= _SOLVE_RTOL:
            raise ConvergenceError(f"the solve at omega = {omega} is inaccurate", residual)
        return y if omega == 0.0 else y[: self.n] + 1j * y[self.n :]

    def _outputs(self, y: np.ndarray) -> np.ndarray:
        """``(U_A, U_B, delta)`` per unit force: shape ``(3, 2)``."""
        return np.stack([y[-2], y[-1], self._p2 @ y])

    def frequency_response(self, eps, omegas) -> FrequencyResponse:
        """The response at each of ``omegas`` (R0/U_ch, >= 0) and at omega = 0, for ``eps``: one complex
        sparse LU per frequency."""
        eps, omegas = check_positive("eps", eps), check_omegas(omegas)
        start = time.perf_counter()
        M0, M1 = self.pencil(eps)
        static = self._outputs(self._solve(M0, M1, eps, 0.0))
        table = np.stack([self._outputs(self._solve(M0, M1, eps, float(w))) for w in omegas])
        return FrequencyResponse(
            L=self.L,
            eps=eps,
            omega=omegas,
            mobility=table.astype(np.complex128),
            static=static.astype(np.complex128),
            dofs=self.n,
            seconds=time.perf_counter() - start,
        )

    def displacement(self, y: np.ndarray) -> np.ndarray:
        """B's displacement about its centroid (solid P2 dofs, component c of node i at ``2 i + c``) from
        one column of ``solve``'s solution."""
        n_f = self.meshes.fluid.doflocs.shape[1]
        off = 2 * n_f + self.meshes.fluid.nvertices
        z = np.zeros(self._T0.shape[0], dtype=y.dtype)
        z[self._free] = y[:-2]
        return z[off : off + self.solid.n_u]


def frequency_response(
    L, eps, omegas, *, resolution: float = 0.1, r_out: float | None = None, growth: float = 1.1
) -> FrequencyResponse:
    """The pair's linear frequency response on a fresh ``DynamicPair`` (see it and
    ``DynamicPair.frequency_response``); every input is checked before meshing."""
    check_positive("eps", eps), check_omegas(omegas)
    _check_pair_geometry(L, resolution, r_out, growth)
    model = DynamicPair(L, resolution=resolution, r_out=r_out, growth=growth)
    return model.frequency_response(eps, omegas)
