"""B's deformed surface: volume, centroid and Legendre coefficients of its radius about the centroid.

The discrete surface is the image of B's reference boundary edges under ``X + u``: quadratic curves
through the moved P2 nodes, exactly the boundary the fluid mesh follows. In the meridian plane Green's
theorem turns the volume and its axial moment into boundary integrals (the axis contributes nothing,
r = 0 there): ``int r dr dz = oint r^2/2 dz`` and ``int r z dr dz = oint r^2 z/2 dz``. About the centroid
``z_c`` the surface is ``rho(theta)``, and ``a_n = (2n + 1)/2 int_{-1}^{1} rho P_n(mu) dmu``,
``mu = cos(theta)``, integrated along the edges with Gauss-Legendre points.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import legendre
from skfem import MeshTri2

# Gauss points per quadratic edge: the integrands are smooth, 8 points leave ~h^16 quadrature error.
_EDGE_POINTS = 8


@dataclass(frozen=True)
class Shape:
    """``coefficients``: Legendre coefficients ``a_0 .. a_degree`` of ``rho(theta)`` (R0) about the
    centroid; ``centroid``: its z (R0); ``volume``: the deformed volume (3-D, R0^3; 4 pi/3 undeformed)."""

    coefficients: np.ndarray
    centroid: float
    volume: float


def surface_shape(mesh: MeshTri2, u: np.ndarray, degree: int = 4) -> Shape:
    """The shape of ``mesh``'s ``"surface"`` boundary moved by the vector P2 displacement ``u``
    (component c of scalar node i at ``2 i + c``)."""
    facets = mesh.boundaries["surface"]
    first, second = mesh.facets[:, facets]
    # skfem sorts facet vertices by index; orient every edge south to north (Z increasing).
    flip = mesh.doflocs[1, first] > mesh.doflocs[1, second]
    first, second = np.where(flip, second, first), np.where(flip, first, second)
    nodes = np.stack([first, second, mesh.nvertices + facets])
    x = mesh.doflocs[:, nodes] + np.stack([u[2 * nodes], u[2 * nodes + 1]])  # (2, 3, edges)
    t, weights = legendre.leggauss(_EDGE_POINTS)
    t = 0.5 * (t + 1.0)
    weights = 0.5 * weights
    shape_fns = np.stack([(1 - t) * (1 - 2 * t), t * (2 * t - 1), 4 * t * (1 - t)])
    slopes = np.stack([4 * t - 3, 4 * t - 1, 4 - 8 * t])
    r, z = np.einsum("cne,nq->ceq", x, shape_fns)
    dr, dz = np.einsum("cne,nq->ceq", x, slopes)
    area = np.sum(weights * 0.5 * r**2 * dz)  # south to north along r >= 0: counterclockwise in (r, z)
    centroid = np.sum(weights * 0.5 * r**2 * z * dz) / area
    zeta = z - centroid
    rho = np.hypot(r, zeta)
    mu = zeta / rho
    dmu = (dz * rho - zeta * (r * dr + zeta * dz) / rho) / rho**2
    P = legendre.legvander(mu, degree)  # (edges, points, degree + 1)
    integrals = np.einsum("q,eq,eqn->n", weights, rho * dmu, P)
    coefficients = (np.arange(degree + 1) + 0.5) * integrals
    return Shape(coefficients=coefficients, centroid=float(centroid), volume=float(2 * np.pi * area))
