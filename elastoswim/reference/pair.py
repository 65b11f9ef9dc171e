"""The coupled quasi-static problem: rigid sphere A and elastic sphere B in Stokes flow, and its solution.

Forces (package units): ``6 pi f_A e_z`` on A (fluid units), on B the dead body force
``(9/2) eps f_B e_z`` per reference volume (solid units; ``6 pi f_B`` in fluid units after dividing by
eps), ``f_A = f``, ``f_B = -f``. B's deformed centroid sits at ``z = L`` (gauge ``int u dV = 0``). For a
fixed geometry the fluid is linear in the body velocities ``(U_A, U_B)``: two unit solves give the
resistance matrix and the nodal forces on B, force balance gives ``U``; the solid then solves (Newton)
under ``eps`` times those forces and the body force. The fluid mesh follows B's surface through a
harmonic extension of its displacement (A and the outer circle fixed, the axis a sliding boundary), and
the map "surface displacement -> new surface displacement" is iterated to a fixed point with Anderson
acceleration (it contracts like ~2.3 eps |f| per iteration).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.sparse.linalg import splu
from skfem import Basis, BilinearForm, ElementTriP2
from skfem.helpers import dot, grad

from . import _mesh
from ._anderson import Anderson
from ._checks import (
    ConvergenceError,
    check_eps,
    check_iteration,
    check_positive,
    check_resolution,
    check_separation,
    finite,
)
from .fluid import Stokes
from .shape import surface_shape
from .solid import Solid

# Body force on B per reference volume, over eps f_B (solid units): constants.BODY_FORCE = 9/2, not
# imported because elastoswim.constants pulls in JAX (through _poly).
BODY_FORCE = 4.5
# Outer radius over L for the pair, and for B alone: the truncation error of the force-free pair's
# velocities falls like r_out^-3; B alone (a Stokeslet, 9/(4 r_out) slower) is compared on one mesh.
R_OUT_PER_L = 100.0
R_OUT_SINGLE = 1000.0
# Anderson memory: 20 or 60 converged no faster (measured); the map's spectrum is a broad disk of radius
# ~2.3 eps |f| (surface modes down to the grid scale), not a few slow modes.
ANDERSON_MEMORY = 5
# Fixed-point increments below this (inf-norm, R0) are round-off of the O(1) solid unknowns.
_ROUND_OFF = 1e-14


@BilinearForm
def _laplace(u, v, w):
    return dot(grad(u), grad(v))


@dataclass(frozen=True)
class Residuals:
    """``fixed_point``: the increment ``|G(d) - d|`` (inf-norm, R0; d: B's surface displacement) at each
    iteration, converged once below ``tol |G(d)| + 1e-14``; ``displacement``: the final ``|d|`` (R0);
    ``newton``: the last solid Newton residual (inf-norm of all its equations); ``gauge``: the centroid
    gauge's multiplier (the solid's net load: round-off when the forces balance)."""

    fixed_point: tuple[float, ...]
    displacement: float
    newton: float
    gauge: float

    def converged(self, tol: float) -> bool:
        """Whether the last increment meets the fixed point's criterion for ``tol``."""
        return self.fixed_point[-1] <= tol * self.displacement + _ROUND_OFF


@dataclass(frozen=True)
class PairSolution:
    """One coupled solve. Velocities in U_ch (``U_A``, ``U_mid = (U_A + U_B)/2`` are ``None`` without
    A); ``shape``: Legendre coefficients ``a_0 .. a_4`` (R0) of B's surface ``r(theta)`` about its deformed
    centroid; ``centroid``: that centroid minus L (R0; the gauge makes it zero to discretisation error);
    ``volume_change``: deformed over (discrete) reference volume, minus 1 (weak incompressibility);
    ``dofs``: (fluid, solid) unknowns; ``seconds``: wall time; ``iterations``: fixed-point iterations."""

    eps: float
    L: float | None
    f: float
    U_A: float | None
    U_B: float
    U_mid: float | None
    shape: np.ndarray
    centroid: float
    volume_change: float
    residuals: Residuals
    dofs: tuple[int, int]
    seconds: float
    iterations: int


def default_r_out(L: float | None) -> float:
    """The outer radius used when none is given (R0): ``100 L`` for the pair, 1000 for B alone."""
    return R_OUT_SINGLE if L is None else R_OUT_PER_L * L


class PairModel:
    """One discretised geometry: base meshes of the pair at separation ``L`` (``None``: B alone), B's
    solid, the harmonic extension of B's surface into the fluid (factorised once). Reused across (eps, f):
    every solve starts from the same base mesh, so errors of the discretisation odd in f cancel in the
    even part. ``resolution``: element size on the spheres (R0); ``r_out``: outer radius (R0); ``growth``:
    ratio of successive element layers."""

    def __init__(
        self, L: float | None, *, resolution: float = 0.1, r_out: float | None = None, growth: float = 1.1
    ):
        self.L = check_separation(L)
        resolution = check_resolution(resolution)
        r_out = default_r_out(self.L) if r_out is None else check_positive("r_out", r_out)
        growth = finite("growth", growth)
        if not 1.0 < growth < 2.0:
            raise ValueError(f"growth must lie in (1, 2), got {growth}")
        if r_out < (10.0 if self.L is None else 10.0 + 1.5 * self.L):
            raise ValueError(f"r_out = {r_out} is too close to the spheres (L = {self.L})")
        self.meshes = _mesh.build(self.L, resolution, r_out, growth)
        self.bodies = ("B",) if self.L is None else ("A", "B")
        self.solid = Solid(self.meshes.solid)
        fluid = self.meshes.fluid
        self.stokes = Stokes(fluid, self.bodies)
        self._surface = self.stokes.body_nodes["B"]
        # B's nodes are shared by both meshes (one gmsh model): match them by position.
        solid_points = self.meshes.solid.doflocs[:, self.solid.surface_nodes]
        gap = np.linalg.norm(fluid.doflocs[:, self._surface, None] - solid_points[:, None, :], axis=0)
        self._to_solid = np.argmin(gap, axis=1)  # fluid surface node k is solid surface node _to_solid[k]
        if np.max(gap.min(axis=1)) > 1e-12 or np.unique(self._to_solid).size != self._surface.size:
            raise RuntimeError("the fluid and solid meshes do not share B's surface nodes")
        self._extension = self._factorise_extension()

    def _factorise_extension(self):
        """LU factors of the Laplacian on the base fluid mesh for each displacement component: r is held
        on every boundary (zero on the axis), z on the spheres and the outer circle (the axis slides)."""
        fluid = self.meshes.fluid
        laplacian = _laplace.assemble(Basis(fluid, ElementTriP2())).tocsr()
        fixed_everywhere = np.unique(
            np.concatenate([_mesh.boundary_nodes(fluid, name) for name in fluid.boundaries])
        )
        fixed_off_axis = np.unique(
            np.concatenate([_mesh.boundary_nodes(fluid, name) for name in fluid.boundaries if name != "axis"])
        )
        factors = []
        for fixed in (fixed_everywhere, fixed_off_axis):
            free = np.setdiff1d(np.arange(fluid.nvertices + fluid.facets.shape[1]), fixed)
            factors.append((free, splu(laplacian[free][:, free].tocsc()), laplacian[free][:, self._surface]))
        return factors

    def moved_fluid_mesh(self, surface_displacement: np.ndarray):
        """The base fluid mesh with B's surface nodes moved by ``surface_displacement`` (shape ``(2, m)``,
        solid surface order) and every other node by its harmonic extension."""
        fluid = self.meshes.fluid
        on_surface = surface_displacement[:, self._to_solid]
        displacement = np.zeros_like(fluid.doflocs)
        displacement[:, self._surface] = on_surface
        for component, (free, lu, coupling) in enumerate(self._extension):
            displacement[component, free] = lu.solve(-(coupling @ on_surface[component]))
        return replace(fluid, doflocs=fluid.doflocs + displacement)

    def solve(self, eps, f, *, tol: float = 1e-8, max_iterations: int = 60) -> PairSolution:
        """The coupled solution for ``eps`` (viscous over elastic stress) and force amplitude ``f``
        (``f_A = f``, ``f_B = -f``). Converged when the fixed-point increment is below ``tol`` relative to
        B's surface displacement (or at round-off, 1e-14 R0); otherwise ``ConvergenceError``. The
        iteration contracts like ~2.3 eps |f| per step (Anderson: ~8 iterations at eps f = 0.1, ~20 at 0.2);
        beyond eps |f| ~ 0.3 it slows and may not converge."""
        eps, f = check_eps(eps), finite("f", f)
        tol, max_iterations = check_iteration(tol, max_iterations)
        start = time.perf_counter()
        f_B = -f
        forces = 6.0 * np.pi * (np.array([f_B]) if self.L is None else np.array([f, f_B]))
        # Uniform over the discrete reference volume, so that the solid's total equals 6 pi f_B exactly.
        body_force = BODY_FORCE * eps * f_B * (2.0 / 3.0) / self.solid.volume
        solid, nodes = self.solid, self.solid.surface_nodes
        state = solid.rest()
        surface = np.zeros((2, nodes.size))
        accelerate = Anderson(ANDERSON_MEMORY)
        history = []
        while True:
            flow = self.stokes.flow(self.moved_fluid_mesh(surface) if surface.any() else None)
            U = flow.velocities(forces)
            loads = np.empty((2, nodes.size))
            loads[:, self._to_solid] = eps * np.tensordot(U, flow.loads, axes=1)
            state = solid.solve(body_force, loads, state)
            new_surface = np.stack([state.u[2 * nodes], state.u[2 * nodes + 1]])
            history.append(float(np.abs(new_surface - surface).max()))
            size = float(np.abs(new_surface).max())
            if history[-1] <= tol * size + _ROUND_OFF:
                break
            if len(history) == max_iterations:
                raise ConvergenceError(
                    f"fixed point did not converge in {max_iterations} iterations (|d| = {size:.3e} R0)",
                    history[-1],
                )
            surface = accelerate(surface.ravel(), new_surface.ravel()).reshape(surface.shape)
        shape = surface_shape(self.meshes.solid, state.u)
        U_A, U_B = (None, float(U[0])) if self.L is None else (float(U[0]), float(U[1]))
        return PairSolution(
            eps=eps,
            L=self.L,
            f=f,
            U_A=U_A,
            U_B=U_B,
            U_mid=None if U_A is None else 0.5 * (U_A + U_B),
            shape=shape.coefficients,
            centroid=shape.centroid - self.meshes.z_B,
            volume_change=shape.volume / (2.0 * np.pi * solid.volume) - 1.0,
            residuals=Residuals(tuple(history), size, state.residual, state.multiplier),
            dofs=(int(flow.dofs), int(solid.dofs)),
            seconds=time.perf_counter() - start,
            iterations=len(history),
        )


def solve_pair(
    eps,
    L,
    f,
    *,
    resolution: float = 0.1,
    r_out: float | None = None,
    growth: float = 1.1,
    tol: float = 1e-8,
    max_iterations: int = 60,
) -> PairSolution:
    """Rigid A at z = 0 and elastic B with its centroid at z = L, forces ``f_A = f``, ``f_B = -f``: see
    ``PairModel`` for the discretisation and ``PairModel.solve`` for the iteration."""
    if L is None:
        raise ValueError("solve_pair needs a separation L > 2; use solve_single for B alone")
    eps, f = check_eps(eps), finite("f", f)  # before meshing
    check_iteration(tol, max_iterations)
    model = PairModel(L, resolution=resolution, r_out=r_out, growth=growth)
    return model.solve(eps, f, tol=tol, max_iterations=max_iterations)


def solve_single(
    eps,
    f_B,
    *,
    resolution: float = 0.1,
    r_out: float | None = None,
    growth: float = 1.1,
    tol: float = 1e-8,
    max_iterations: int = 60,
) -> PairSolution:
    """B alone under the force ``f_B`` (``U_A``, ``U_mid`` are ``None``; ``U_B`` its velocity). The outer
    circle slows a translating body by ``9/(4 r_out)`` relative: compare differences on one mesh."""
    eps, f_B = check_eps(eps), finite("f_B", f_B)  # before meshing
    check_iteration(tol, max_iterations)
    model = PairModel(None, resolution=resolution, r_out=r_out, growth=growth)
    return model.solve(eps, -f_B, tol=tol, max_iterations=max_iterations)
