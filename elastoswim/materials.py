"""A sphere is a value: the material records the first-reflection tables are built from.

A ``Material`` is a frozen record of what one unit sphere's material contributes to the first reflection
of a pair (``elastoswim.pair_tables``; derivation/two_elastic.py derives every entry). Each entry is an
exact ``Fraction`` taken from ``elastoswim.constants``; the sphere's eps (its viscous/elastic stress ratio
``eta_f U_ch / (G R0)``) is a number of the scene (``SceneParams.eps``), not of the record, so one record
serves every eps. Notation of docs/physics.md: the sphere's force density ``(9/2) eps f`` per volume, ``f``
its isolated rigid velocity.

- ``mobility``: ``U = f (1 + sum_n mu_n (eps f)^n)``, as ``((n, mu_n), ...)``.
- ``shapes``: its isolated shape ``s^(n) = sum_l a_l P_l`` per ``(eps f)^n``, as ``((n, ((l, a_l), ...)),
  ...)``, orders 2 and 3: its fluid field of order n is ``sum_l a_l SHAPE_MODES[l]`` per ``eps^n f^(n+1)``,
  and the P2 part of ``s^(2)`` enters its own Faxen law.
- ``strain_shape``, ``cubic_shape``: its P2 shape in any ambient flow regular at its centre,
  ``delta_2 = eps [strain_shape dv_z/dz + cubic_shape d(Lap v_z)/dz]``.
- ``shape_faxen``: the Faxen law of ``r = 1 + delta P2`` per delta, on ``(Lap v_z, d_zz v_z, d_zz Lap v_z)``.
- ``stresslet``: ``(K_0, K_2)``, the far field ``r^2 v_r -> (K_0 + K_2 delta) E (3 C^2 - 1)`` of the body
  held force-free in a pure strain E.
- ``strain_response``: ``U += gamma_n (eps f)^n E`` in a pure strain, as ``((n, gamma_n), ...)`` (the
  O(eps) part is the mobility of ``delta_2``, not listed).
- ``sliding``: its O(eps) tangential surface displacement ``u_theta/sin`` on r = 1 per eps f: a squirmer
  with ``B1 = sliding eps df/dt`` when f changes.
- ``curvature_sliding``: the same displacement per eps ``Lap v_z`` of an ambient flow (used only by the
  derivation's ``completed`` terms).

``shape_faxen`` and ``stresslet`` are the fluid's, the same for every material; a rigid sphere is the zero
of every other entry (``Rigid``). A record whose material entries are all zero is not ``deformable``: it
takes no eps. The how-to docs/howto/new-material.md shows a new material end to end.

Scenes take the names of the first two materials too: ``"rigid"`` is ``Rigid()`` and ``"elastic"`` is
``NeoHookean()`` (``as_material``).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from fractions import Fraction

from .constants import (
    CONSISTENT,
    CUBIC_SHAPE2,
    CURVATURE_SLIDING,
    FAXEN_P2_AXIAL,
    FAXEN_P2_LAPLACIAN,
    FAXEN_P2_QUARTIC,
    SHAPE_MODES,
    STRAIN_RESPONSE3,
    STRAIN_SHAPE2,
    STRAINED_STRESSLET_P2,
    STRESSLET_SPHERE,
)

# The orders of a sphere's own fields that the tables carry (its shapes s^(2), s^(3)).
SHAPE_ORDERS = (2, 3)
# The entries that belong to the material (not to the fluid): a record with all of them zero is rigid.
MATERIAL_ENTRIES = (
    "mobility",
    "shapes",
    "strain_shape",
    "cubic_shape",
    "strain_response",
    "sliding",
    "curvature_sliding",
)


def _exact(value, where: str) -> Fraction:
    if isinstance(value, bool) or not isinstance(value, (int, Fraction)):
        raise TypeError(f"{where} must be exact (an int or a fractions.Fraction), got {value!r}")
    return Fraction(value)


def _series(value, where: str, lowest: int = 1) -> tuple[tuple[int, Fraction], ...]:
    out = []
    for entry in value:
        n, c = entry
        if isinstance(n, bool) or not isinstance(n, int) or n < lowest:
            raise ValueError(f"{where}: each power must be an integer >= {lowest}, got {n!r}")
        out.append((n, _exact(c, f"{where}[{n}]")))
    if len({n for n, _ in out}) != len(out):
        raise ValueError(f"{where}: each power at most once, got {[n for n, _ in out]}")
    return tuple(sorted(out))


@dataclass(frozen=True, repr=False)
class Material:
    """One sphere's material: the record the pair tables are built from (module docstring). Frozen and
    hashable, so a ``Scene`` holding it stays static; entries are exact (ints or ``Fraction``)."""

    name: str = "material"
    mobility: tuple[tuple[int, Fraction], ...] = ()
    shapes: tuple[tuple[int, tuple[tuple[int, Fraction], ...]], ...] = ()
    strain_shape: Fraction = Fraction(0)
    cubic_shape: Fraction = Fraction(0)
    shape_faxen: tuple[Fraction, Fraction, Fraction] = (FAXEN_P2_LAPLACIAN, FAXEN_P2_AXIAL, FAXEN_P2_QUARTIC)
    stresslet: tuple[Fraction, Fraction] = (STRESSLET_SPHERE, STRAINED_STRESSLET_P2)
    strain_response: tuple[tuple[int, Fraction], ...] = ()
    sliding: Fraction = Fraction(0)
    curvature_sliding: Fraction = Fraction(0)

    def __post_init__(self):
        def put(name, value):
            object.__setattr__(self, name, value)

        if not isinstance(self.name, str) or not self.name:
            raise TypeError(f"Material.name must be a non-empty string, got {self.name!r}")
        put("mobility", _series(self.mobility, "Material.mobility"))
        put("strain_response", _series(self.strain_response, "Material.strain_response"))
        shapes = []
        for n, modes in self.shapes:
            if n not in SHAPE_ORDERS:
                raise ValueError(
                    f"Material.shapes: orders {SHAPE_ORDERS} only (the tables' own fields), got {n!r}"
                )
            modes = _series(modes, f"Material.shapes[{n}]")
            if not {l for l, _ in modes} <= set(SHAPE_MODES):
                raise ValueError(
                    f"Material.shapes[{n}]: Legendre modes in {sorted(SHAPE_MODES)}, got {modes}"
                )
            shapes.append((n, modes))
        if len({n for n, _ in shapes}) != len(shapes):
            raise ValueError("Material.shapes: each order at most once")
        put("shapes", tuple(sorted(shapes)))
        for name in ("strain_shape", "cubic_shape", "sliding", "curvature_sliding"):
            put(name, _exact(getattr(self, name), f"Material.{name}"))
        for name, size in (("shape_faxen", 3), ("stresslet", 2)):
            value = tuple(getattr(self, name))
            if len(value) != size:
                raise ValueError(f"Material.{name} has {size} entries, got {value!r}")
            put(name, tuple(_exact(c, f"Material.{name}") for c in value))

    @property
    def deformable(self) -> bool:
        """Whether any material entry is nonzero: the sphere has an eps of its own (``SceneParams.eps``)."""
        return any(getattr(self, name) for name in MATERIAL_ENTRIES)

    def shape(self, n: int) -> dict[int, Fraction]:
        """Its isolated shape of order n, ``{l: a_l}`` (empty if none)."""
        return dict(dict(self.shapes).get(n, ()))

    def __repr__(self) -> str:
        """The class and the entries that differ from its defaults (``NeoHookean()``, ``Rigid()``)."""
        changed = [
            f"{f.name}={getattr(self, f.name)!r}"
            for f in fields(self)
            if getattr(self, f.name) != getattr(type(self)(), f.name)
        ]
        return f"{type(self).__name__}({', '.join(changed)})"


@dataclass(frozen=True, repr=False)
class Rigid(Material):
    """A rigid unit sphere: no material entries (its velocity is its force's, plus Faxen's law in the others'
    flows)."""

    name: str = "rigid"


# u_theta^(1)/sin on r = 1 of the O(eps) solid (constants.CONSISTENT.solid): the tangential surface
# displacement per eps f, uniform on the surface.
_SURFACE_SLIDING = CONSISTENT.solid[1][1].at_r(1).terms.get((0, 0), Fraction(0))


@dataclass(frozen=True, repr=False)
class NeoHookean(Material):
    """The consistent model's incompressible neo-Hookean sphere (docs/physics.md sections 1.2 and 2.2): its
    mobility ``U_2 = -37/380``, shapes ``-(37/76) P2`` and ``-(1213/50160) P3``, deformation law
    ``(5/2, 15/76)``, strain response ``gamma_3``, sliding surface ``u_theta/sin = 1/2`` per eps f."""

    name: str = "neo-Hookean"
    mobility: tuple[tuple[int, Fraction], ...] = ((2, CONSISTENT.velocity2),)
    shapes: tuple[tuple[int, tuple[tuple[int, Fraction], ...]], ...] = tuple(
        (n, tuple(sorted(CONSISTENT.shape[n].legendre().items()))) for n in SHAPE_ORDERS
    )
    strain_shape: Fraction = STRAIN_SHAPE2
    cubic_shape: Fraction = CUBIC_SHAPE2
    strain_response: tuple[tuple[int, Fraction], ...] = ((3, STRAIN_RESPONSE3),)
    sliding: Fraction = _SURFACE_SLIDING
    curvature_sliding: Fraction = CURVATURE_SLIDING


# The names a Scene also takes for its spheres (its original two kinds).
NAMED = {"rigid": Rigid(), "elastic": NeoHookean()}


def as_material(sphere) -> Material:
    """A ``Material`` as is; the names ``"rigid"`` (``Rigid()``) and ``"elastic"`` (``NeoHookean()``)."""
    if isinstance(sphere, Material):
        return sphere
    if isinstance(sphere, str) and sphere in NAMED:
        return NAMED[sphere]
    raise ValueError(
        f"a sphere is a Material (Rigid(), NeoHookean(), ...) or one of {sorted(NAMED)}, got {sphere!r}"
    )


__all__ = ["NAMED", "Material", "NeoHookean", "Rigid", "as_material"]
