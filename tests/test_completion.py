"""The completed consistent model: its velocity tables add up to the derived swimming coefficients, and
those converge to the full solution's c1(L), c3(L) at the rates the truncation predicts (docs/physics.md
section 2.5).

``U_even(f) = f M_odd(eps f)`` at fixed L, ``M_odd(s) = c1(L) s + c3(L) s^3 + ...``;
``c1 = (3/8)/L^2 - (21/38)/L^4 + (15/8)/L^5 + (675/224)/L^6 + O(1/L^7)``, ``c3 = a_3/L^2 + O(1/L^4)``.
"""

import numpy as np
import pytest

from elastoswim import SwimmerConfig
from elastoswim.constants import SWIM_A3, SWIM_C1
from elastoswim.couplings import laurent_sum, swimming_coefficients
from elastoswim.full_order import load_table

CONSISTENT = SwimmerConfig(variant="consistent")
PARTS = sorted(load_table().odd_parts(), key=lambda part: part.L)
FAR = [part for part in PARTS if part.L >= 6]


def test_the_velocity_tables_add_up_to_the_derived_coefficients():
    """``swimming_coefficients`` reads the odd part off the velocity tables, both orientations alike."""
    mirrored = CONSISTENT.replace(orientation=-1)
    assert swimming_coefficients(mirrored, 1) == swimming_coefficients(CONSISTENT, 1)
    c1 = swimming_coefficients(CONSISTENT, 1)
    assert {m: c for m, c in c1.items() if m >= -6} == {m: c for m, c in SWIM_C1.items() if c}
    assert swimming_coefficients(CONSISTENT, 3)[-2] == SWIM_A3
    assert not {m for m in swimming_coefficients(CONSISTENT, 3) if m > -2}  # nothing slower than 1/L^2
    # each switch removes its terms: without the reflection the L^-5, L^-6 terms go; without the strain a_3
    bare = swimming_coefficients(CONSISTENT.replace(reflection=False), 1)
    assert bare.get(-5, 0) == 0 and bare.get(-6, 0) == 0 and bare[-4] == SWIM_C1[-4]
    assert swimming_coefficients(CONSISTENT.replace(strain=False), 3)[-2] != SWIM_A3


def test_each_order_of_c1_brings_the_model_closer_to_the_full_solution():
    """At every L >= 6 the truncations of c1 after 1/L^2, 1/L^4, 1/L^5, 1/L^6 are closer and closer to the
    full solution (measured at L = 6: 1.3e-4, 2.9e-4 (the 1/L^4 term alone overshoots), 5.3e-5, 1.2e-5;
    at L = 20: 2.8e-6, 6.5e-7, 5.9e-8, 1.2e-8); what is left falls at the rate of the first neglected
    power, 1/L^7 (fitted over L = 6..14, where it stands above the mesh error)."""
    residuals = []
    for part in FAR:
        c1 = part.coefficients[0]
        sums = [
            laurent_sum({m: c for m, c in SWIM_C1.items() if m >= top}, part.L) for top in (-2, -4, -5, -6)
        ]
        residual = np.abs(c1 - np.array(sums))
        assert residual[3] < residual[2] < residual[1]
        assert residual[3] < residual[0]
        residuals.append(residual[3])
    assert residuals[-1] < 1e-4 * FAR[-1].coefficients[0]  # within the data's error at L = 20 (4e-4)
    fit = [(part.L, r) for part, r in zip(FAR, residuals, strict=True) if part.L <= 14]
    slope = np.polyfit(np.log([L for L, _ in fit]), np.log([r for _, r in fit]), 1)[0]
    assert -8.5 < slope < -6.0, slope


def test_c3_tends_to_a3_at_the_rate_of_its_first_neglected_term():
    """``L^2 c3 -> a_3 = 82533/161728 = 0.5103``: the deviation shrinks monotonically, stays below 0.03 for
    L >= 6, and falls between 1/L^1.2 and 1/L^2.5 (measured 1/L^1.6 over L = 6..20: the 1/L^2 term with a
    partner; the model's own 1/L^4 coefficient of c3 is partial, docs/physics.md section 3). A wrong a_3
    by 0.005 either way fails it (the deviation changes sign, or stalls)."""
    deviation = np.array([part.coefficients[1] * part.L**2 - float(SWIM_A3) for part in FAR])
    assert np.all(np.abs(deviation) < 0.03)
    assert np.all(np.diff(np.abs(deviation)) < 0)
    assert np.all(deviation < 0)
    slope = np.polyfit(np.log([part.L for part in FAR]), np.log(np.abs(deviation)), 1)[0]
    assert -2.5 < slope < -1.2, slope


@pytest.mark.parametrize("a3", [0.5, 0.505, 0.515, 0.52])
def test_the_c3_check_rejects_a_wrong_a3(a3):
    """The previous test's criteria, applied to a wrong limit, fail (so the test can fail)."""
    deviation = np.array([part.coefficients[1] * part.L**2 - a3 for part in FAR])
    monotone = np.all(np.diff(np.abs(deviation)) < 0) and np.all(deviation < 0)
    slope = np.polyfit(np.log([part.L for part in FAR]), np.log(np.abs(deviation)), 1)[0]
    assert not (monotone and -2.5 < slope < -1.2)
