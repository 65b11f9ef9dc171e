"""One elastic sphere: translational velocity (drag law) and the expansion-range warning."""

import warnings

import numpy as np
import pytest

import elastoswim as es


def p2_coefficient(variant, f, eps):
    """The P2 part of ``surface_radius``, projected numerically (Gauss-Legendre in cos theta)."""
    c, w = np.polynomial.legendre.leggauss(16)
    r = np.asarray(es.surface_radius(np.arccos(c), f, eps, variant=variant))
    return 5 / 2 * np.sum(w * r * (3 * c**2 - 1) / 2)


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_velocity_follows_the_drag_of_the_shape(variant):
    """U = f (1 + delta/5) for r = 1 + delta P2 (the drag of a deformed sphere): the velocity's O(eps^2)
    coefficient, read off by Richardson extrapolation of ``sphere_velocity``, is a fifth of the P2 shape
    coefficient projected from ``surface_radius``, two independent routes through the library."""
    for f in (0.3, 1.0, -0.8):
        coefficient = [
            (float(es.sphere_velocity(f, e, variant=variant)) / f - 1) / (e * f) ** 2 for e in (0.02, 0.01)
        ]
        u2 = (4 * coefficient[1] - coefficient[0]) / 3
        delta = p2_coefficient(variant, f, 0.01) / (0.01 * f) ** 2
        np.testing.assert_allclose(u2, delta / 5, rtol=1e-9)
    assert es.sphere_velocity(0.7, 0.1, variant=variant, order=1) == 0.7  # no correction below O(eps^2)


def test_velocity_is_odd_in_the_force():
    assert es.sphere_velocity(-0.6, 0.2) == -es.sphere_velocity(0.6, 0.2)


def test_velocity_equals_the_fluid_field_on_the_surface():
    """The translation read off the fluid field's no-slip condition at the pole (where s' = 0)."""
    import jax.numpy as jnp

    f, eps = 0.9, 0.05
    front = jnp.array([0.0, 0.0, 1.0])
    # At theta = 0, dv^(0)/dr = 0, so v^(n)(pole) = U^(n) e_z.
    pole = sum(eps**n * es.fluid_velocity_term(front, f, n)[2] for n in range(4))
    assert pole == pytest.approx(float(es.sphere_velocity(f, eps)), rel=1e-14)


def test_warns_where_the_expansion_is_doubtful():
    with pytest.warns(es.ExpansionWarning, match="estimated"):
        es.sphere_velocity(1.0, 0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        es.sphere_velocity(1.0, 0.1)


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_aspect_ratio_follows_the_p2_shape(variant):
    """axial / equatorial = (1 + a2)/(1 - a2/2) exactly for r = 1 + a2 P2 + a3 P3 (P3 cancels in the axial
    length and vanishes at the equator): the library's aspect ratio against the projected P2 coefficient."""
    for eps in (0.01, 0.2):
        a2 = p2_coefficient(variant, 1.0, eps)
        ratio = float(es.aspect_ratio(1.0, eps, variant=variant))
        np.testing.assert_allclose(ratio, (1 + a2) / (1 - a2 / 2), rtol=1e-13)
        assert ratio < 1  # oblate: flattened along the force
