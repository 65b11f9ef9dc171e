"""Exact axial forms of the fields the swimmer needs: ``v_z`` and ``Lap v_z`` on the symmetry axis.

The swimmer's spheres sit on the axis, so its right-hand side needs each field and its Laplacian only
at points ``r e_z`` or ``-r e_z``. Both are exact Laurent polynomials in r, built here once from the
stored fields (``_poly.Poly.laplacian`` and ``Poly.on_axis``), so the hot path is a handful of powers
of L instead of nested autodiff of a 3-D field (~25x faster: docs/numerics.md). The tests check them against
``faxen.laplacian`` of the full fields.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from . import _poly
from .fields.fluid import order_polys


@dataclass(frozen=True)
class AxialField:
    """``v_z`` and ``Lap v_z`` on one side of the axis, each a Laurent polynomial in r (``Poly``), per
    ``f^(n+1)``."""

    value: _poly.Poly
    laplacian: _poly.Poly


def axial_of(vr: _poly.Poly, vth: _poly.Poly, side: int) -> AxialField:
    """Any axisymmetric field ``(v_r, v_theta/sin)`` on the axis at ``C = side``."""
    uz = _poly.axial_component(vr, vth)
    return AxialField(uz.on_axis(side), uz.laplacian().on_axis(side))


@cache
def axial_field(variant: str, n: int, side: int) -> AxialField:
    """Order-n fluid field of a sphere at the origin, on the axis at ``C = side`` (+1 ahead, -1 behind)."""
    vr, vth, _ = order_polys(variant, n)
    return axial_of(vr, vth, side)
