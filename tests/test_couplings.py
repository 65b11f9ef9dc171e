"""The swimmer's velocity tables as the programs evaluate them: the merged parts (midpoint velocity,
stroke rate) against the two spheres' velocities, and the midpoint's exact cancellation."""

from fractions import Fraction

import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim.couplings import VELOCITY_PARTS, part_monomials, sphere_velocities, velocity_parts

CONFIGS = [
    es.SwimmerConfig(variant=variant, orientation=s) for variant in es.SWIMMER_VARIANTS for s in (1, -1)
]


@pytest.mark.parametrize("config", CONFIGS, ids=lambda c: f"{c.variant}-{c.orientation}")
def test_parts_are_the_spheres_combinations(config):
    """Each part equals its combination of (U_A, U_B), the sliding rate included, on a grid of f and L."""
    f = jnp.linspace(-2.0, 2.0, 9)[None, :]
    separation = jnp.array([2.5, 4.0, 10.0, 40.0])[:, None]
    rate = 3.0 * f[:, ::-1]
    u_a, u_b = sphere_velocities(f, separation, 0.15, config, rate)
    parts = velocity_parts(f, separation, 0.15, config, tuple(VELOCITY_PARTS), rate)
    s = config.orientation
    for i, (a, b) in enumerate(VELOCITY_PARTS.values()):
        scale = s if i == tuple(VELOCITY_PARTS).index("stroke") else 1
        expected = scale * (float(a) * u_a + float(b) * u_b)
        np.testing.assert_allclose(parts[..., i], expected, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("config", CONFIGS, ids=lambda c: f"{c.variant}-{c.orientation}")
def test_the_midpoint_velocity_cancels_before_rounding(config):
    """The midpoint velocity, a small remainder of O(1) sphere velocities, to a relative 1e-14 of its
    exact rational value: its table cancels the O(f) parts in the coefficients. Summed sphere by sphere
    (``sphere_velocities``) it carries their round-off, 6e-11 to 8e-10 of |U_mid| ~ 1e-8 to 1e-6 here."""
    f, separation, eps = 0.75, 16.0, 2.0**-10  # exactly representable
    forces, _ = part_monomials(config, "midpoint")
    exact = sum(
        Fraction(c) * Fraction(eps) ** n * Fraction(f) ** k * Fraction(separation) ** m
        for (n, k, m), c in forces.items()
    )
    value = float(velocity_parts(f, separation, eps, config, ("midpoint",))[0])
    assert 1e-9 < abs(float(exact)) < 1e-5
    assert abs(value / float(exact) - 1) < 1e-14
