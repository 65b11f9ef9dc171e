"""Graded quadratic triangle meshes of the meridian half plane (gmsh), shared by the fluid and the solid.

Coordinates are ``x = (r, z)`` in units of R0, ``r >= 0``. Sphere A (rigid) is the unit half disk at
``z = 0``, sphere B's reference configuration the unit half disk at ``z = L`` (or at ``z = 0`` when
there is no A). The fluid fills the half disk of radius ``r_out`` centred at the midpoint (at B's centre
alone), less both spheres. The mesh size is ``resolution`` on the sphere surfaces and grows linearly with
the distance ``d`` from them, ``resolution + (growth - 1) d``: element layers grow geometrically by
``growth``. One gmsh model holds both surfaces, so the fluid and the solid share B's surface nodes.
Triangles are of second order (6 nodes), the edge nodes on the circles: isoparametric P2 geometry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import gmsh
import numpy as np
from skfem import MeshTri2

# Boundary facets are told apart by their midpoints: on the axis r is zero (to round-off in R0 units).
_AXIS_TOL = 1e-9
# A facet whose midpoint lies within this distance of a sphere centre belongs to that sphere (the chord
# midpoint lies at 1 - h^2/8 >= 0.95 for h <= 0.6; the outer circle is at r_out >= 10).
_SPHERE_REACH = 2.0


@dataclass(frozen=True)
class Meshes:
    """The fluid and solid meshes of one geometry (both ``MeshTri2``, coordinates ``(r, z)``).

    ``z_A`` is A's centre (``None`` without A), ``z_B`` B's reference centre; ``fluid`` has the boundaries
    ``"axis"``, ``"A"`` (when present), ``"B"``, ``"outer"``; ``solid`` has ``"axis"`` and ``"surface"``."""

    fluid: MeshTri2
    solid: MeshTri2
    z_A: float | None
    z_B: float
    r_out: float
    resolution: float


def _sphere_arcs(geo, z_centre: float, size: float):
    """South pole, equator, north pole of a unit half circle and its two arcs (tags)."""
    centre = geo.addPoint(0.0, z_centre, 0.0, size)
    south = geo.addPoint(0.0, z_centre - 1.0, 0.0, size)
    equator = geo.addPoint(1.0, z_centre, 0.0, size)
    north = geo.addPoint(0.0, z_centre + 1.0, 0.0, size)
    arcs = [geo.addCircleArc(south, centre, equator), geo.addCircleArc(equator, centre, north)]
    return south, north, centre, arcs


def _to_skfem(surface: int) -> MeshTri2:
    """The 6-node triangles of one gmsh surface as a ``MeshTri2`` (gmsh's edge-node order is skfem's)."""
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    position = np.empty(int(node_tags.max()) + 1, dtype=np.int64)
    position[node_tags] = np.arange(node_tags.size)
    xy = coords.reshape(-1, 3)[:, :2]
    _, element_nodes = gmsh.model.mesh.getElementsByType(9, surface)  # 9: the 6-node triangle
    triangles = position[element_nodes.reshape(-1, 6)]
    used, local = np.unique(triangles, return_inverse=True)
    mesh = MeshTri2(np.ascontiguousarray(xy[used].T), np.ascontiguousarray(local.reshape(-1, 6).T))
    # A point on the axis can land at r = -1e-17: snap it, so that r >= 0 holds exactly.
    mesh.doflocs[0, np.abs(mesh.doflocs[0]) < _AXIS_TOL] = 0.0
    return mesh


def _boundaries(mesh: MeshTri2, centres: dict[str, float]) -> MeshTri2:
    """``mesh`` with its boundary facets named: ``"axis"``, each sphere of ``centres``, ``"outer"``."""
    facets = mesh.boundary_facets()
    mid = mesh.p[:, mesh.facets[:, facets]].mean(axis=1)
    on_axis = np.abs(mid[0]) < _AXIS_TOL
    names = {"axis": facets[on_axis]}
    distance = np.array([np.hypot(mid[0], mid[1] - z) for z in centres.values()])
    nearest = np.argmin(distance, axis=0)
    near = ~on_axis & (distance.min(axis=0) < _SPHERE_REACH)
    for k, name in enumerate(centres):
        names[name] = facets[near & (nearest == k)]
    rest = facets[~on_axis & ~near]
    if rest.size:
        names["outer"] = rest
    return mesh.with_boundaries(names)


def boundary_nodes(mesh: MeshTri2, name: str) -> np.ndarray:
    """Sorted node indices (vertices and edge nodes: the scalar P2 dofs) on the boundary ``name``."""
    facets = mesh.boundaries[name]
    return np.unique(np.concatenate([mesh.facets[:, facets].ravel(), mesh.nvertices + facets]))


def build(L: float | None, resolution: float, r_out: float, growth: float = 1.1) -> Meshes:
    """Meshes of the pair (A at z = 0, B at z = L) or, for ``L=None``, of B alone at z = 0.

    ``resolution``: element size on the sphere surfaces (R0); ``r_out``: radius of the outer half circle
    (R0), centred at the midpoint ``L/2`` (at B alone); ``growth``: size ratio of successive layers."""
    z_B = 0.0 if L is None else float(L)
    z_mid = 0.0 if L is None else 0.5 * z_B
    if gmsh.isInitialized():
        raise RuntimeError(
            "gmsh is initialised elsewhere in this process; reference meshing needs its own session"
        )
    gmsh.initialize(interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("meridian")
        geo = gmsh.model.geo
        size = resolution
        south_B, north_B, centre_B, arcs_B = _sphere_arcs(geo, z_B, size)
        sphere_arcs = list(arcs_B)
        bottom = geo.addPoint(0.0, z_mid - r_out, 0.0, size)
        top = geo.addPoint(0.0, z_mid + r_out, 0.0, size)
        outer_centre = geo.addPoint(0.0, z_mid, 0.0, size)
        outer_equator = geo.addPoint(r_out, z_mid, 0.0, size)
        outer = [
            geo.addCircleArc(top, outer_centre, outer_equator),
            geo.addCircleArc(outer_equator, outer_centre, bottom),
        ]
        if L is None:
            # Counterclockwise in (r, z): up the axis to B, around B, up the axis, back along the outer arc.
            fluid_loop = [geo.addLine(bottom, south_B), *arcs_B, geo.addLine(north_B, top), *outer]
        else:
            south_A, north_A, _, arcs_A = _sphere_arcs(geo, 0.0, size)
            sphere_arcs += arcs_A
            fluid_loop = [
                geo.addLine(bottom, south_A),
                *arcs_A,
                geo.addLine(north_A, south_B),
                *arcs_B,
                geo.addLine(north_B, top),
                *outer,
            ]
        # The fluid loop runs along each sphere south to north; B's disk closes down its axis.
        fluid = geo.addPlaneSurface([geo.addCurveLoop(fluid_loop)])
        solid_loop = [*arcs_B, geo.addLine(north_B, centre_B), geo.addLine(centre_B, south_B)]
        solid = geo.addPlaneSurface([geo.addCurveLoop(solid_loop)])
        geo.synchronize()

        field = gmsh.model.mesh.field
        distance = field.add("Distance")
        field.setNumbers(distance, "CurvesList", sphere_arcs)
        # Enough samples per quarter circle that the distance is exact to a fraction of an element.
        field.setNumber(distance, "Sampling", max(100, math.ceil(8.0 / resolution)))
        grading = field.add("MathEval")
        field.setString(grading, "F", f"{resolution!r} + {growth - 1.0!r} * F{distance}")
        field.setAsBackgroundMesh(grading)
        for option in ("MeshSizeExtendFromBoundary", "MeshSizeFromPoints", "MeshSizeFromCurvature"):
            gmsh.option.setNumber(f"Mesh.{option}", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)  # Frontal-Delaunay: well-shaped triangles
        gmsh.option.setNumber("Mesh.ElementOrder", 2)
        gmsh.option.setNumber("Mesh.SecondOrderLinear", 0)  # edge nodes on the circles
        gmsh.model.mesh.generate(2)
        fluid_mesh, solid_mesh = _to_skfem(fluid), _to_skfem(solid)
    finally:
        gmsh.finalize()
    spheres = {"B": z_B} if L is None else {"A": 0.0, "B": z_B}
    return Meshes(
        fluid=_boundaries(fluid_mesh, spheres),
        solid=_boundaries(solid_mesh, {"surface": z_B}),
        z_A=None if L is None else 0.0,
        z_B=z_B,
        r_out=float(r_out),
        resolution=float(resolution),
    )
