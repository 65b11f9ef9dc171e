"""The tables built from material records (``elastoswim.pair_tables``) are the swimmer's own, exactly.

For every configuration a scene's pair tables have had (variant "consistent", every combination of the
coupling switches and of far_field, which pair tables ignore, orders 0 to 3, both dynamics, both sides,
every (receiver, source) of one rigid and one elastic sphere or two rigid ones), the builder's tables
equal ``couplings.pair_monomials`` and ``couplings.self_monomials`` term by term (Fractions equal); the
rigid sphere's eps never appears.
"""

from fractions import Fraction
from itertools import product

import pytest

from elastoswim import SwimmerConfig
from elastoswim import couplings as cp
from elastoswim import pair_tables as pt
from elastoswim.materials import NeoHookean, Rigid, as_material

SWITCHES = ("faxen", "deformation", "strain", "reflection", "sliding", "far_field")
CONFIGS = [
    SwimmerConfig(
        variant="consistent", order=order, dynamics=dynamics, **dict(zip(SWITCHES, flags, strict=True))
    )
    for order in range(4)
    for dynamics in ("quasi-static", "relaxing")
    for flags in product((True, False), repeat=len(SWITCHES))
]
PAIRS = [("rigid", "elastic"), ("elastic", "rigid"), ("rigid", "rigid")]


def one_eps(table, receiver: str, source: str):
    """``{(nR, nS, a, b, m): c}`` as the swimmer's ``{(n, a, b, m): c}``, n the elastic sphere's power; the
    rigid sphere's power must be zero."""
    out = {}
    for (n_r, n_s, a, b, m), c in table.items():
        assert not (receiver == "rigid" and n_r) and not (source == "rigid" and n_s), (n_r, n_s, a, b, m)
        out[(n_r + n_s, a, b, m)] = c
    return out


def self_one_eps(table):
    assert all(n_s == 0 and b == 0 and m == 0 for (_, n_s, _, b, m) in table)
    return {(n, a, 0, 0): c for (n, _, a, _, _), c in table.items()}


@pytest.mark.parametrize(
    "config",
    CONFIGS,
    ids=lambda c: f"o{c.order}-{c.dynamics[0]}-" + "".join(str(int(getattr(c, s))) for s in SWITCHES),
)
def test_the_records_tables_are_the_swimmers(config):
    for (receiver, source), side in product(PAIRS, (1, -1)):
        forces, rates = pt.pair_monomials(as_material(receiver), as_material(source), side, config)
        expected = cp.pair_monomials(config, receiver, source, side)
        assert (one_eps(forces, receiver, source), one_eps(rates, receiver, source)) == expected
        assert all(isinstance(c, Fraction) for c in (*forces.values(), *rates.values()))
    for kind in ("rigid", "elastic"):
        forces, rates = pt.self_monomials(as_material(kind), config)
        assert (self_one_eps(forces), self_one_eps(rates)) == cp.self_monomials(config, kind)


def test_the_names_are_the_records():
    """A scene's sphere names are the two records; the orientation of the swimmer is the pair's side."""
    assert as_material("rigid") == Rigid() and as_material("elastic") == NeoHookean()
    assert not Rigid().deformable and NeoHookean().deformable
    assert as_material(NeoHookean()) is not None
    with pytest.raises(ValueError, match="Material"):
        as_material("soft")
    with pytest.raises(ValueError, match="consistent"):
        pt.pair_monomials(Rigid(), NeoHookean(), 1, SwimmerConfig(variant="paper"))
