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
from scipy.sparse.linalg import splu
from skfem import Basis, BilinearForm, ElementTriP1, ElementTriP2, ElementVector, MeshTri2
from skfem.helpers import ddot, sym_grad

# Quadrature degree: exact for the polynomial part of the forms on straight elements, with margin for
# the curved (quadratic) maps and the 1/r hoop term next to the axis.
INTORDER = 6


@BilinearForm
def _viscous(v, w, x):
    r = x.x[0]
    return 2.0 * (ddot(sym_grad(v), sym_grad(w)) * r + v[0] * w[0] / r)


@BilinearForm
def _divergence(v, q, x):
    return (v.grad[0][0] + v.grad[1][1]) * x.x[0] * q + v[0] * q


@dataclass(frozen=True)
class Flow:
    """Unit-velocity flows of the bodies on one fluid mesh, ``n`` bodies in the order of ``bodies``.

    ``resistance[i, j]``: axial hydrodynamic force on body i is ``-resistance[i, j] U_j`` (full 3-D force,
    fluid units; ``6 pi`` for one sphere in unbounded fluid). ``loads[j]``: force of the fluid on B per
    radian at B's surface nodes ``surface_nodes`` (scalar P2 dof indices), shape ``(n, 2, m)`` (r, z
    components) per unit velocity of body j. ``dofs``: velocity and pressure unknowns."""

    bodies: tuple[str, ...]
    resistance: np.ndarray
    loads: np.ndarray
    surface_nodes: np.ndarray
    dofs: int

    def velocities(self, forces) -> np.ndarray:
        """Body velocities (shape ``(n,)``) under applied axial forces ``forces`` (full, fluid units)."""
        return np.linalg.solve(self.resistance, np.asarray(forces, dtype=np.float64))


def _scalar_dofs(basis: Basis, boundary: str) -> np.ndarray:
    """Scalar P2 dof indices (vertex and edge nodes) on a named boundary; the vector dof of component c
    of scalar dof i is ``2 i + c`` (skfem's ElementVector interleaves components)."""
    return np.unique(basis.get_dofs(boundary).all())


def solve_flow(mesh: MeshTri2, bodies: tuple[str, ...]) -> Flow:
    """Assemble Stokes on ``mesh`` (boundaries ``"axis"``, ``"outer"`` and each of ``bodies``), factorise
    once and solve for unit axial velocity of each body in turn (the others at rest)."""
    velocity = Basis(mesh, ElementVector(ElementTriP2()), intorder=INTORDER)
    pressure = velocity.with_element(ElementTriP1())
    scalar = velocity.with_element(ElementTriP2())
    A = _viscous.assemble(velocity)
    B = _divergence.assemble(velocity, pressure)
    K = sp.bmat([[A, -B.T], [-B, None]], format="csr")
    n_u = velocity.N

    body_nodes = {name: _scalar_dofs(scalar, name) for name in bodies}
    fixed_r = np.unique(np.concatenate([_scalar_dofs(scalar, "axis"), _scalar_dofs(scalar, "outer"),
                                        *body_nodes.values()]))
    fixed_z = np.unique(np.concatenate([_scalar_dofs(scalar, "outer"), *body_nodes.values()]))
    # Pressure is fixed up to a constant by the all-Dirichlet velocity: pin it at one outer vertex.
    pinned = n_u + velocity.get_dofs("outer").nodal["u^1"][:1] // 2
    fixed = np.concatenate([2 * fixed_r, 2 * fixed_z + 1, pinned])
    free = np.setdiff1d(np.arange(K.shape[0]), fixed)

    prescribed = np.zeros((K.shape[0], len(bodies)))
    for j, name in enumerate(bodies):
        prescribed[2 * body_nodes[name] + 1, j] = 1.0
    solution = prescribed.copy()
    solution[free] = splu(K[free][:, free].tocsc()).solve(-(K[free] @ prescribed))
    reaction = K @ solution  # momentum residual: nonzero only at the Dirichlet rows

    resistance = np.array([[2.0 * np.pi * reaction[2 * body_nodes[i] + 1, j].sum() for j in range(len(bodies))]
                           for i in bodies])
    surface = body_nodes["B"]
    # The fluid pushes on B with -R (R is sigma n with n out of the fluid, i.e. into B).
    loads = -np.stack([reaction[2 * surface].T, reaction[2 * surface + 1].T], axis=1)
    return Flow(bodies=tuple(bodies), resistance=resistance, loads=loads, surface_nodes=surface,
                dofs=int(K.shape[0]))
