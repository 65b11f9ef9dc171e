"""One elastic sphere: translational velocity (drag law) and the expansion-range warning."""

import warnings

import numpy as np
import pytest

import elastoswim as es


@pytest.mark.filterwarnings("ignore::elastoswim.ExpansionWarning")  # order=1 at eps = 0.1
@pytest.mark.parametrize("variant, u2", [("paper", -31 / 380), ("consistent", -37 / 380)])
def test_velocity_law(variant, u2):
    for f in (0.3, 1.0, -0.8):
        for eps in (0.0, 0.05, 0.1):
            expected = f * (1 + u2 * f**2 * eps**2)
            assert es.sphere_velocity(f, eps, variant=variant) == pytest.approx(expected, rel=1e-15, abs=1e-16)
            assert es.sphere_velocity(f, eps, variant=variant, order=1) == f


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
    assert np.isfinite(es.aspect_ratio(1.0, 0.1))
