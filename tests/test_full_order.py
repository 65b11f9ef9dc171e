"""The stored full-order table (elastoswim.full_order) and the verdict it gives (elastoswim.comparison).

The table holds finite-element solves of the whole quasi-static problem (elastoswim/reference/table.json);
a fresh coarse solve must reproduce an entry within the coarse mesh's error, the exact scaling and the
rigid pair must hold in it, and the variants are judged against it.
"""

import numpy as np
import pytest

import elastoswim as es
from elastoswim.comparison import compare, model_error
from elastoswim.full_order import load_table

TABLE = load_table()


def test_the_table_is_complete_where_it_claims_to_be():
    assert TABLE.A.shape == TABLE.B.shape == (TABLE.L.size, 2 * TABLE.loads.size + 1)
    reach = TABLE.reach()
    assert np.all(reach >= 0.2 - 1e-12) or np.all(reach[TABLE.L >= 5] >= 0.2 - 1e-12)
    for i, top in enumerate(reach):
        solved = TABLE.loads <= top
        assert np.all(np.isfinite(TABLE.midpoint_odd()[i, solved]))  # the loads up to the reach are all there


def test_rigid_pair_in_the_table_is_the_exact_approach_mobility():
    """s = 0: U_A = -U_B = f times the exact two-sphere approach mobility (resolution 0.05: ~5e-6)."""
    rigid = TABLE.loads.size  # the s_signed = 0 column
    exact = np.asarray(es.rigid_pair.approach_mobility(TABLE.L))
    np.testing.assert_allclose(TABLE.A[:, rigid], exact, rtol=2e-5)
    np.testing.assert_allclose(-TABLE.B[:, rigid], exact, rtol=2e-5)


def test_the_swimming_part_is_odd_in_s_and_linear_at_small_s():
    """U_even(f) = f Uhat_odd(eps f): at small s the odd part is c1 s (the fit's c1 reproduces the smallest
    load to O(s^2)); three odd powers fit the loads to a few 1e-6 (the fixed point's tolerance is 1e-8 of the
    displacement; the s^7 term is ~1e-6 of the s term at s = 0.2)."""
    for part, values in zip(TABLE.odd_parts(), TABLE.midpoint_odd(), strict=True):
        s0 = TABLE.loads[0]
        assert abs(values[0] / (part.coefficients[0] * s0) - 1) < 5 * (s0 / 0.2) ** 2 * 0.05
        assert part.residual < 1e-5 * abs(values[0])


def test_a_fresh_coarse_solve_reproduces_a_stored_entry():
    """The stored entry at L = 10, s = 0.08 (resolution 0.05) against a fresh solve at resolution 0.2: the even
    part agrees within the coarse mesh's error (measured 3e-3 relative at s = 0.1)."""
    pytest.importorskip("skfem")
    pytest.importorskip("gmsh")
    from elastoswim.reference import even_part

    (i,) = np.nonzero(TABLE.L == 10.0)[0]
    j = int(np.nonzero(np.isclose(TABLE.loads, 0.08))[0][0])
    fresh = even_part(0.08, 10.0, 1.0, resolution=0.2).value
    np.testing.assert_allclose(fresh, TABLE.midpoint_odd()[i, j], rtol=1e-2)


def test_the_full_solution_swims_like_the_consistent_variant_not_the_paper():
    """The verdict: the full solution's Ubar at fixed L is O(eps/L^2) towards the elastic sphere; variant
    "consistent" is within 5 % for eps <= 0.1 and within 1 % at eps = 0.02 for L >= 10; variant "paper"
    (O(eps^3/L^2)) is off by more than 90 % everywhere."""
    comparison = compare()
    finite = np.isfinite(comparison.full)
    assert np.all(comparison.full[finite] > 0)
    small = comparison.eps <= 0.1
    consistent = np.abs(comparison.relative("consistent"))
    assert np.nanmax(consistent[np.ix_(comparison.L >= 5, small)]) < 0.05
    assert np.nanmax(consistent[np.ix_(comparison.L >= 10, comparison.eps == 0.02)]) < 0.01
    assert np.nanmin(np.abs(comparison.relative("paper"))[finite]) > 0.9


def test_c1_approaches_three_eighths_as_L_grows():
    """c1 L^2 -> 3/8 (B deformed by A's strain, docs/physics.md section 2.2), the deviation falling with L."""
    parts = sorted(TABLE.odd_parts(), key=lambda p: p.L)
    far = [p for p in parts if p.L >= 10]
    deviation = np.array([p.coefficients[0] * p.L**2 - 3 / 8 for p in far])
    assert np.all(np.abs(deviation) < 0.01)
    assert np.all(np.diff(np.abs(deviation)) < 0)  # converging
    slope = np.polyfit(np.log([p.L for p in far]), np.log(np.abs(deviation)), 1)[0]
    assert slope < -1.2  # at least O(1/L) relative: 1/L^2 with a 1/L^3 partner over this range


def test_model_error_interpolates_the_table_and_stays_silent_outside():
    comparison = compare()
    i = int(np.argmax(comparison.L))
    exact = abs(comparison.relative("consistent")[i, 1]) + comparison.error[i, 1] / abs(comparison.full[i, 1])
    np.testing.assert_allclose(
        model_error("consistent", comparison.eps[1], comparison.L[i]), exact, rtol=1e-12
    )
    assert model_error("consistent", 0.05, 1e3) is None  # beyond the table's separations
    assert model_error("consistent", 10.0, 10.0) is None  # beyond its loads
    assert model_error("paper", 0.05, 12.0) > 0.9


def test_a_missing_table_says_how_to_make_it(tmp_path):
    with pytest.raises(FileNotFoundError, match="make reference"):
        load_table(tmp_path / "table.json")
