"""Exact relations between the coefficients (Fraction arithmetic: equalities, not tolerances)."""

from fractions import Fraction as Fr

import pytest

from elastoswim import constants as c
from elastoswim._poly import C, Poly, R, legendre_poly


@pytest.mark.parametrize("coeffs", [c.PAPER, c.CONSISTENT], ids=lambda s: s.name)
def test_drag_law_and_aspect_ratio_follow_from_the_p2_shape(coeffs):
    a2 = coeffs.shape[2].legendre()
    assert set(a2) == {2}, "s^(2) is a pure P2 mode (volume conserved, no P0)"
    # U = f (1 + delta/5) for r = 1 + delta P2 (docs/physics.md section 1.2)
    assert coeffs.velocity2 == a2[2] * c.SHAPE_MODES[2].translation == a2[2] / 5
    # axial/equatorial = (1 + a2)/(1 - a2/2) = 1 + (3/2) a2 + O(a2^2)
    assert coeffs.aspect2 == -Fr(3, 2) * a2[2]


def test_only_p2_changes_the_drag():
    assert {n: m.translation for n, m in c.SHAPE_MODES.items()} == {1: 0, 2: Fr(1, 5), 3: 0}


def _far_field_radial(poly):
    """Coefficient polynomial (in C) of r^-2 in v_r."""
    return Poly({(0, n): v for (m, n), v in poly.terms.items() if m == -2})


def test_stresslet_of_the_paper_third_order_field():
    amplitudes = c.PAPER.shape[3].legendre()
    far = sum((a * _far_field_radial(c.SHAPE_MODES[k].velocity_r) for k, a in amplitudes.items()), Poly())
    assert far == -c.STRESSLET3_PAPER * (3 * C**2 - 1)
    # 7/5 of the stresslet comes from the P1 (gauge) part of s^(3) (docs/physics.md section 2.2)
    p1 = amplitudes[1] * _far_field_radial(c.SHAPE_MODES[1].velocity_r)
    assert p1 == Fr(7, 5) * far
    # The paper's swimmer coefficient is (1/2)(3/8)(8331/8512) (docs/physics.md section 2.2)
    assert c.PAPER.mean_velocity == Fr(1, 2) * Fr(3, 8) * 2 * c.STRESSLET3_PAPER


def test_legendre_polynomials_are_orthogonal():
    def integral(p):  # int_{-1}^{1} p(C) dC
        return sum(v * Fr(1 - (-1) ** (n + 1), n + 1) for (_, n), v in p.terms.items())

    for m in range(5):
        for n in range(5):
            expected = Fr(2, 2 * n + 1) if m == n else 0
            assert integral(legendre_poly(m) * legendre_poly(n)) == expected


def test_poly_division_only_by_powers_of_r():
    assert (R**3 / R) == R**2
    with pytest.raises(ValueError):
        _ = R / C
