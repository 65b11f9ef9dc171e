"""The sympy derivations regenerate the exact coefficients stored in elastoswim.constants.

The shape-mode fields and the coupling coefficients (strain translation G_n, the squirmer) are derived
in every run. The full elastic-sphere derivation (orders 1-3, both balances) and the swimming coefficients beyond the
first reflection take 20-40 minutes of sympy: they are marked slow (``make derive`` or ``make test-all``);
in every run the equations are checked instead by
autodiff (tests/test_solid.py: Piola balance, det F = 1, Nanson traction, no-slip, centroid gauge).
"""

import pytest
from derivations import load

pytest.importorskip("sympy")


def test_shape_mode_fields_are_regenerated():
    module = load("shape_modes")
    assert module.compare(module.derive()) == []


def test_coupling_coefficients_are_regenerated():
    assert load("interactions").compare(ambient=False) == []


@pytest.mark.slow  # minutes of sympy: make derive, or make test-all
def test_elastic_sphere_and_ambient_deformation_are_regenerated():
    assert load("elastic_sphere").compare() == []
    assert load("interactions").compare(ambient=True) == []


def test_mobility_of_a_p2_shape_from_the_spheroid_and_the_strained_stresslet():
    """The exact spheroid drag gives the O(delta^2) mobility of ``r = 1 + delta P2`` (stored, and derived
    by domain perturbation in the slow test), and a P2 shape's change of the stresslet in a strain."""
    from fractions import Fraction

    from elastoswim import constants

    module = load("strain_coupling")
    beta = module.spheroid_beta()
    assert Fraction(str(beta)) == constants.MOBILITY_P2_SQUARED
    assert tuple(Fraction(str(k)) for k in module.strained_shape_stresslet(2)) == (
        Fraction(-5, 4),
        constants.STRAINED_STRESSLET_P2,
    )


@pytest.mark.slow  # minutes of sympy: make derive, or make test-all
def test_swimming_coefficients_beyond_the_first_reflection_are_regenerated():
    assert load("strain_coupling").compare() == []


def test_relaxation_times_are_regenerated():
    """``derivation/dynamic_response.py`` derives the shape modes' relaxation (every field checked against
    its equations there) and the stored constants are its values."""
    from elastoswim import constants

    module = load("dynamic_response")
    assert module.main() == 0
    expected = dict(zip(("sliding", "p2"), list(module.EXPECTED.values())[:2], strict=True))
    assert expected == {"sliding": constants.RELAXATION_SLIDING, "p2": constants.RELAXATION_P2}
