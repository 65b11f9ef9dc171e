"""The mirror image z -> -z: A ahead of B (orientation -1) with forcing -f swims exactly the other way.

Mirroring maps every velocity to minus itself and f to -f, so a monomial ``c eps^n f^k L^m`` of the
mirrored model must have ``c' = (-1)^(k+1) c`` (a term in df/dt, ``k = 1``: ``c' = c``). Checked exactly for
every variant, order and coupling switch, then end to end for every method and actuation.
"""

import itertools

import numpy as np
import pytest

import elastoswim as es
from elastoswim.couplings import rate_monomials, sliding_shift_monomials, velocity_monomials
from elastoswim.cycle import closed_form_monomials

SWITCHES = ("faxen", "far_field", "deformation", "strain", "reflection", "sliding")


def configs():
    for variant, order in itertools.product(es.VARIANTS, range(4)):
        for values in itertools.product((True, False), repeat=len(SWITCHES)):
            yield es.SwimmerConfig(variant=variant, order=order, **dict(zip(SWITCHES, values, strict=True)))


def test_every_monomial_of_the_mirrored_model_flips_as_it_must():
    checked = 0
    for config in configs():
        mirrored = config.replace(orientation=-1)
        for table, image in zip(velocity_monomials(config), velocity_monomials(mirrored), strict=True):
            assert image == {key: (-1) ** (key[1] + 1) * c for key, c in table.items()}, config
        for table, image in zip(rate_monomials(config), rate_monomials(mirrored), strict=True):
            assert image == table, config  # df/dt flips with f, and so does the velocity
        # the separation is mirror-invariant; its sliding shift is linear in f: flips with f
        assert sliding_shift_monomials(mirrored) == {
            k: -c for k, c in sliding_shift_monomials(config).items()
        }
        velocity, drift = closed_form_monomials(config)
        image_velocity, image_drift = closed_form_monomials(mirrored)
        assert image_velocity == {key: (-1) ** (key[1] + 1) * c for key, c in velocity.items()}, config
        assert image_drift == {key: (-1) ** key[1] * c for key, c in drift.items()}, (
            config
        )  # L even: c (-1)^k
        checked += 1
    assert checked == 2 * 4 * 2 ** len(SWITCHES)


def test_the_consistent_coupling_is_not_trivially_symmetric():
    """The identity above can fail: B's P2 shape in A's strain must carry the orientation (it did not)."""
    table_a, _ = velocity_monomials(es.SwimmerConfig(variant="consistent"))
    assert any(key[1] % 2 == 0 and c for key, c in table_a.items())  # even-k terms exist and must flip sign


@pytest.mark.filterwarnings("ignore::elastoswim.DriftWarning")
@pytest.mark.parametrize("actuation", ["force", "length"])
@pytest.mark.parametrize(
    "variant, switches",
    [
        ("paper", {}),
        # the couplings are ignored by "paper"
        pytest.param("paper", {"faxen": False, "far_field": True}, marks=pytest.mark.slow),
        ("consistent", {}),
        ("consistent", {"deformation": False}),
        ("consistent", {"strain": False, "sliding": False}),
    ],
)
def test_mirror_image_swims_the_other_way_by_every_method(variant, actuation, switches):
    config = es.SwimmerConfig(variant=variant, actuation=actuation, **switches)
    p = es.SwimmerParams(0.05, 12.0, es.Sinusoid(10.0))
    image = es.SwimmerParams(0.05, 12.0, es.Sinusoid(10.0, -1.0))
    for method in es.METHODS:
        if method == "ode" and switches:  # the ODE once per variant and actuation (each config compiles)
            continue
        rates = es.mean_rates(p, method, config)
        mirrored = es.mean_rates(image, method, config.replace(orientation=-1))
        assert float(rates.velocity) != 0.0 or "deformation" in switches  # no O(eps/L^2) term left there
        np.testing.assert_allclose(
            float(mirrored.velocity), -float(rates.velocity), rtol=1e-9, atol=1e-20, err_msg=method
        )
        np.testing.assert_allclose(
            float(mirrored.separation), float(rates.separation), rtol=1e-9, atol=1e-18, err_msg=method
        )
