"""Axisymmetric Stokes flow past rigidly translating bodies: Taylor-Hood P2/P1 on quadratic triangles.

Viscosity 1, velocities in U_ch, stresses in eta_f U_ch / R0. In the meridian half plane ``x = (r, z)``
with measure ``r dr dz`` (per radian; a factor 2 pi gives the full 3-D integral) the weak form of
``-div sigma = 0``, ``div v = 0``, ``sigma = -p I + 2 D(v)`` is

    a(v, w) = int [2 D(v):D(w) r + 2 v_r w_r / r] - p (div_rz w r + w_r) = boundary term,
    b(v, q) = int q (div_rz v r + v_r) = 0,

the ``v_r / r`` terms being the hoop components of ``D`` and ``div``. Taylor-Hood P2/P1 (stable, third
order in the velocity) on the isoparametric 6-node triangles of ``_mesh``. Dirichlet conditions: the
body velocity ``U e_z`` on each body, ``v = 0`` on the outer circle (the truncation of "at rest at
infinity"), ``v_r = 0`` on the axis; one pressure value is pinned on the outer circle.

Forces come from the *consistent nodal reactions*, the residual of the momentum rows at the Dirichlet
nodes, ``R_i = int sigma n . phi_i r ds`` (n out of the fluid): more accurate than the traction from
derivatives (superconvergent totals), and exactly the nodal loads that the solid's weak form needs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, gmres, splu
from skfem import Basis, BilinearForm, ElementTriP1, ElementTriP2, ElementVector, MeshTri2

from ._checks import ConvergenceError
from ._mesh import boundary_nodes

# Quadrature degree: exact for the polynomial part of the forms on straight elements, with margin for
# the curved (quadratic) maps and the 1/r hoop term next to the axis.
INTORDER = 6


@BilinearForm
def _viscous(v, w, x):
    r = x.x[0]
    dv, dw = v.grad, w.grad
    # 2 D(v):D(w) r, written out: sym_grad/ddot build temporaries and cost twice as much.
    meridian = 2.0 * (dv[0][0] * dw[0][0] + dv[1][1] * dw[1][1]) + (dv[0][1] + dv[1][0]) * (
        dw[0][1] + dw[1][0]
    )
    return meridian * r + 2.0 * v[0] * w[0] / r


@BilinearForm
def _divergence(v, q, x):
    return (v.grad[0][0] + v.grad[1][1]) * x.x[0] * q + v[0] * q


@dataclass(frozen=True)
class Flow:
    """Unit-velocity flows of the bodies on one fluid mesh, ``n`` bodies in the order of ``bodies``.

    ``resistance[i, j]``: axial hydrodynamic force on body i is ``-resistance[i, j] U_j`` (full 3-D force,
    fluid units; ``6 pi`` for one sphere in unbounded fluid). ``loads[j]``: force of the fluid on B per
    radian at B's surface nodes (``Stokes.body_nodes["B"]``), shape ``(n, 2, m)`` (r, z components) per
    unit velocity of body j. ``dofs``: velocity and pressure unknowns."""

    bodies: tuple[str, ...]
    resistance: np.ndarray
    loads: np.ndarray
    dofs: int

    def velocities(self, forces) -> np.ndarray:
        """Body velocities (shape ``(n,)``) under applied axial forces ``forces`` (full, fluid units)."""
        return np.linalg.solve(self.resistance, np.asarray(forces, dtype=np.float64))


def _assemble(mesh: MeshTri2) -> sp.csr_matrix:
    """The Stokes matrix, unknowns (vector P2 velocity, P1 pressure); symmetric, indefinite."""
    velocity = Basis(mesh, ElementVector(ElementTriP2()), intorder=INTORDER)
    pressure = velocity.with_element(ElementTriP1())
    B = _divergence.assemble(velocity, pressure)
    return sp.bmat([[_viscous.assemble(velocity), -B.T], [-B, None]], format="csr")


def _gmres(system, rhs: np.ndarray, lu, rtol: float, start: np.ndarray) -> tuple[np.ndarray, int]:
    """``system^-1 rhs`` by GMRES from ``start``, preconditioned with the LU factors ``lu`` of a nearby
    matrix, and the number of Krylov steps (they decide when to refactorise); ``ConvergenceError`` if it
    stalls above ``rtol`` (relative residual)."""
    steps = [0]

    def count(_):
        steps[0] += 1

    preconditioner = LinearOperator(system.shape, matvec=lu.solve, dtype=np.float64)
    x, info = gmres(
        system,
        rhs,
        x0=start,
        rtol=rtol,
        atol=0.0,
        restart=60,
        maxiter=5,
        M=preconditioner,
        callback=count,
        callback_type="pr_norm",
    )
    if info != 0:
        residual = np.linalg.norm(system @ x - rhs) / np.linalg.norm(rhs)
        raise ConvergenceError("GMRES of the moved-mesh Stokes system stalled", float(residual))
    return x, steps[0]


class Stokes:
    """Stokes on a base fluid mesh (boundaries ``"axis"``, ``"outer"`` and each of ``bodies``) and on any
    mesh of the same topology with moved nodes. A moved mesh's system is solved by GMRES preconditioned
    with the LU factors (SuperLU) of the last matrix factorised; when that takes more than
    ``refactor_after`` steps the new matrix is factorised for the next call. Along a fixed-point iteration
    the meshes converge, so most calls cost an assembly and a few triangular solves."""

    def __init__(
        self, mesh: MeshTri2, bodies: tuple[str, ...], *, rtol: float = 1e-13, refactor_after: int = 6
    ):
        self.bodies, self.rtol, self.refactor_after = tuple(bodies), rtol, refactor_after
        self.body_nodes = {name: boundary_nodes(mesh, name) for name in bodies}
        n_nodes = mesh.doflocs.shape[1]
        held_r = np.unique(
            np.concatenate(
                [boundary_nodes(mesh, "axis"), boundary_nodes(mesh, "outer"), *self.body_nodes.values()]
            )
        )
        held_z = np.unique(np.concatenate([boundary_nodes(mesh, "outer"), *self.body_nodes.values()]))
        # Pressure is fixed up to a constant by the all-Dirichlet velocity: pin it at one outer vertex.
        pinned = 2 * n_nodes + mesh.facets[0, mesh.boundaries["outer"][0]]
        self.n = 2 * n_nodes + mesh.nvertices
        self.free = np.setdiff1d(np.arange(self.n), np.concatenate([2 * held_r, 2 * held_z + 1, [pinned]]))
        self.prescribed = np.zeros((self.n, len(bodies)))
        for j, name in enumerate(bodies):
            self.prescribed[2 * self.body_nodes[name] + 1, j] = 1.0
        self.base = _assemble(mesh)
        self._base_lu = self._lu = splu(self.base[self.free][:, self.free].tocsc())
        self._last = self._base_lu.solve(-(self.base[self.free] @ self.prescribed))

    def flow(self, mesh: MeshTri2 | None = None) -> Flow:
        """Unit solves on ``mesh`` (the base mesh when ``None``): each body at unit axial velocity in turn,
        the others at rest."""
        K = self.base if mesh is None else _assemble(mesh)
        rhs = -(K[self.free] @ self.prescribed)
        solution = self.prescribed.copy()
        steps = 0
        if mesh is None:
            solution[self.free] = self._base_lu.solve(rhs)
        else:
            system = K[self.free][:, self.free]
            for j in range(len(self.bodies)):
                # The last solution (a nearby mesh: the previous fixed-point iterate) is the best start.
                solution[self.free, j], count = _gmres(
                    system, rhs[:, j], self._lu, self.rtol, self._last[:, j]
                )
                steps += count
            if steps > self.refactor_after * len(self.bodies):
                self._lu = splu(system.tocsc())
        self._last = solution[self.free]
        reaction = K @ solution  # momentum residual: nonzero only at the Dirichlet rows
        resistance = np.array(
            [
                [2.0 * np.pi * reaction[2 * self.body_nodes[i] + 1, j].sum() for j in range(len(self.bodies))]
                for i in self.bodies
            ]
        )
        surface = self.body_nodes["B"]
        # The fluid pushes on B with -R (R is sigma n with n out of the fluid, i.e. into B). Vector dof of
        # component c at node i: 2 i + c (skfem's ElementVector interleaves the components).
        loads = -np.stack([reaction[2 * surface].T, reaction[2 * surface + 1].T], axis=1)
        return Flow(bodies=self.bodies, resistance=resistance, loads=loads, dofs=self.n)
