"""Incompressible neo-Hookean sphere B, total Lagrangian, axisymmetric: mixed u/q Taylor-Hood P2/P1.

Solid stresses in the shear modulus, lengths in R0. Material points ``X = (R, Z)`` of the reference
half disk; the displacement ``u = u_R e_R + u_Z e_Z`` gives

    F = [[1 + u_R,R, 0, u_R,Z], [0, lam, 0], [u_Z,R, 0, 1 + u_Z,Z]]   (order R, theta, Z),
    lam = 1 + u_R / R (hoop stretch).

Cauchy stress ``sigma = -p I + F F^T - I``; with ``q = 1 + p`` and ``det F = 1`` the first Piola stress is
``P = F - q cof F``, the stationary point in (u, q) of ``int (F:F - 3)/2 - q (det F - 1) dV``. Weak
form, per radian (``dV = R dR dZ``), for all test displacements ``eta`` and pressures ``dq``:

    int (F - q cof F) : Grad eta dV + mu int eta_Z dV = int b eta_Z dV + sum_i t_i . eta(X_i),
    int (det F - 1) dq dV = 0,   int u_Z dV = 0,

``b`` the dead axial body force per reference volume, ``t_i`` nodal surface forces (the fluid's, on the
current shape: Nanson's ``P N dA = eps sigma_f n da`` in its discrete form), ``mu`` the multiplier of
the centroid gauge (zero when the loads balance; its value is reported). ``u_R = 0`` on the axis.

Newton uses the exact tangent. ``cof F`` is linear in ``lam`` and in the meridian block ``F2`` apart:
its meridian block is ``lam cof(F2)``, its hoop entry ``det F2``, with ``cof([[a, b], [c, d]]) =
[[d, -c], [-b, a]]``; hence ``D(cof F)[H] = (H_hoop cof(F2) + lam cof(H2), cof(F2) : H2)``, and the
tangent is symmetric.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu
from skfem import Basis, BilinearForm, ElementTriP1, ElementTriP2, ElementVector, LinearForm, MeshTri2
from skfem.helpers import ddot

from ._checks import ConvergenceError
from ._mesh import boundary_nodes

# Quadrature degree: the stress power of a P2 displacement is of degree ~6 on straight elements.
INTORDER = 6
# Newton steps below this (inf-norm, in R0 and solid stress units) are round-off.
_ROUND_OFF_STEP = 1e-14


def _cof(M):
    """Cofactor of the meridian 2x2 block (first two axes): ``[[d, -c], [-b, a]]``."""
    return np.array([[M[1][1], -M[1][0]], [-M[0][1], M[0][0]]])


def _kinematics(w):
    """Meridian block F2, hoop stretch lam, cof(F2), det F2 and the pressure q at the quadrature points."""
    R = w.x[0]
    F2 = np.eye(2)[:, :, None, None] + w["u"].grad
    lam = 1.0 + w["u"][0] / R
    det2 = F2[0, 0] * F2[1, 1] - F2[0, 1] * F2[1, 0]
    return R, F2, lam, _cof(F2), det2, w["q"]


@LinearForm
def _stress_power(eta, w):
    R, F2, lam, cof2, det2, q = _kinematics(w)
    return (ddot(F2 - q * lam * cof2, eta.grad) + (lam - q * det2) * eta[0] / R) * R


@LinearForm
def _volume_change(dq, w):
    R, _, lam, _, det2, _ = _kinematics(w)
    return (lam * det2 - 1.0) * dq * R


@BilinearForm
def _stiffness(du, eta, w):
    R, _, lam, cof2, _, q = _kinematics(w)
    H2, hoop_u, G2, hoop_eta = du.grad, du[0] / R, eta.grad, eta[0] / R
    cof_change = hoop_u * ddot(cof2, G2) + lam * ddot(_cof(H2), G2) + ddot(cof2, H2) * hoop_eta
    return (ddot(H2, G2) + hoop_u * hoop_eta - q * cof_change) * R


@BilinearForm
def _pressure_coupling(du, dq, w):
    R, _, lam, cof2, det2, _ = _kinematics(w)
    return -(lam * ddot(cof2, du.grad) + det2 * du[0] / R) * dq * R


@LinearForm
def _axial_volume(eta, w):
    return eta[1] * w.x[0]


@dataclass(frozen=True)
class SolidState:
    """A solution: displacement ``u`` (vector P2 dofs, component c of node i at ``2 i + c``), ``q = 1 + p``
    (P1 dofs), the gauge multiplier, the final residual (inf-norm of all equations) and Newton steps."""

    u: np.ndarray
    q: np.ndarray
    multiplier: float
    residual: float
    iterations: int


class Solid:
    """The discretised sphere B on its reference mesh (boundaries ``"axis"``, ``"surface"``)."""

    def __init__(self, mesh: MeshTri2):
        self.displacement = Basis(mesh, ElementVector(ElementTriP2()), intorder=INTORDER)
        self.pressure = self.displacement.with_element(ElementTriP1())
        self.surface_nodes = boundary_nodes(mesh, "surface")
        self.n_u, self.n_q = self.displacement.N, self.pressure.N
        self.gauge = _axial_volume.assemble(self.displacement)  # int eta_Z dV for each dof
        self.volume = float(self.gauge.sum())  # the discrete reference volume per radian (exact: 2/3)
        axis_r = 2 * boundary_nodes(mesh, "axis")
        self.free = np.setdiff1d(np.arange(self.n_u + self.n_q + 1), axis_r)

    @property
    def dofs(self) -> int:
        return self.n_u + self.n_q

    def rest(self) -> SolidState:
        """The stress-free reference state (u = 0, p = 0, i.e. q = 1)."""
        return SolidState(np.zeros(self.n_u), np.ones(self.n_q), 0.0, 0.0, 0)

    def _residual_and_tangent(self, u, q, multiplier, load):
        """Residual of (momentum, incompressibility, gauge) at the state and load given, and its exact
        tangent (sparse, symmetric; unknowns u, q, multiplier)."""
        fields = {"u": self.displacement.interpolate(u), "q": self.pressure.interpolate(q)}
        residual = np.concatenate(
            [
                _stress_power.assemble(self.displacement, **fields) + multiplier * self.gauge - load,
                -_volume_change.assemble(self.pressure, **fields),
                [self.gauge @ u],
            ]
        )
        K = _stiffness.assemble(self.displacement, **fields)
        C = _pressure_coupling.assemble(self.displacement, self.pressure, **fields)
        g = sp.csr_matrix(self.gauge[:, None])
        tangent = sp.bmat([[K, C.T, g], [C, None, None], [g.T, None, None]], format="csc")
        return residual, tangent

    def solve(
        self,
        body_force: float,
        surface_loads: np.ndarray,
        start: SolidState | None = None,
        *,
        rtol: float = 1e-11,
        max_iterations: int = 25,
    ) -> SolidState:
        """Newton for the body force ``body_force`` (axial, per reference volume) and nodal forces
        ``surface_loads`` (shape ``(2, m)``: r and z per radian at ``surface_nodes``), from ``start``
        (default: the rest state). Converged when the residual is below ``rtol`` times the load, or the
        step is at round-off; otherwise ``ConvergenceError``."""
        load = body_force * self.gauge
        load[2 * self.surface_nodes] += surface_loads[0]
        load[2 * self.surface_nodes + 1] += surface_loads[1]
        state = start or self.rest()
        x = np.concatenate([state.u, state.q, [state.multiplier]])
        scale = np.abs(load).max()
        free = self.free
        steps, step_size = 0, np.inf
        while True:
            residual, tangent = self._residual_and_tangent(x[: self.n_u], x[self.n_u : -1], x[-1], load)
            norm = float(np.abs(residual[free]).max())
            # A step at round-off of the O(1) unknowns also ends Newton: the residual's floor (round-off
            # of O(1) internal forces) can lie above rtol times a tiny load.
            if norm <= rtol * scale or step_size < _ROUND_OFF_STEP:
                return SolidState(x[: self.n_u].copy(), x[self.n_u : -1].copy(), float(x[-1]), norm, steps)
            if steps == max_iterations:
                raise ConvergenceError(f"solid Newton did not converge in {max_iterations} steps", norm)
            step = splu(tangent[free][:, free]).solve(-residual[free])
            x[free] += step
            steps, step_size = steps + 1, float(np.abs(step).max())
