"""Variant "calibrated" (elastoswim.calibrated, fitted by elastoswim.calibration): the consistent model plus
fitted powers of 1/L.

What the fit is not told and must find anyway (the rigid pair's next coefficient, A's s-independence far
away), its error against the full solution in and out of the fit, the limit L -> inf (the asymptotic
model), and the library's contract (every method, transforms, range warnings, clear errors).
"""

import warnings

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim import calibrated, calibration, rigid_pair
from elastoswim.comparison import compare
from elastoswim.couplings import laurent_sum, merge, swimming_coefficients, velocity_monomials
from elastoswim.full_order import load_table

CALIBRATED = es.SwimmerConfig(variant="calibrated", sliding=False)
CONSISTENT = es.SwimmerConfig(variant="consistent", sliding=False)
TABLE = load_table()
L_MIN = float(calibrated.calibrated_range()[0][0])


def params(eps=0.1, L=10.0, nu=100.0):
    return es.SwimmerParams(eps, L, es.Sinusoid(nu))


def test_the_rigid_fit_finds_the_second_reflection_and_the_exact_pair():
    """Rotne-Prager is exact through 1/L^3; the fit to the Stimson-Jeffery mobility finds the next terms,
    ``-15/(4 L^4)`` and no 1/L^5 (Jeffrey & Onishi 1984; measured -3.7492 and -0.05 from L = 3), and
    matches the exact pair over its range."""
    fit_a, fit_b = calibration.corrections()
    assert abs(fit_a[(0, 1, -4)] + 15 / 4) < 2e-3
    assert abs(fit_a[(0, 1, -5)]) < 0.1
    assert all(fit_b[key] == -c for key, c in fit_a.items() if key[0] == 0)  # A and B opposite: no swimming
    L = np.geomspace(L_MIN, 200.0, 50)
    u_a, _u_b = es.couplings.sphere_velocities(1.0, jnp.asarray(L), 0.0, CALIBRATED)
    exact = np.asarray(rigid_pair.approach_mobility(L))
    assert np.max(np.abs(np.asarray(u_a) / exact - 1)) < 2e-5
    first_reflection, _ = es.couplings.sphere_velocities(1.0, jnp.asarray(L), 0.0, CONSISTENT)
    assert np.max(np.abs(np.asarray(first_reflection) / exact - 1)) > 100 * np.max(
        np.abs(np.asarray(u_a) / exact - 1)
    )


def test_the_fit_finds_that_A_alone_does_not_depend_on_s():
    """The s^4 terms are fitted with a constant for both spheres; A's must come out ~0 (it has no
    deformable body), B's the isolated sphere's s^4 mobility (~0.086)."""
    fit_a, fit_b = calibration.corrections()
    assert abs(fit_b[(4, 5, 0)]) > 0.05
    assert abs(fit_a[(4, 5, 0)]) < 0.02 * abs(fit_b[(4, 5, 0)])


def test_calibrated_matches_the_full_solution_where_it_was_fitted():
    """Ubar at every fitted table point (L >= 3) within the data's error bar (measured: <= 4.1e-5 relative,
    the bars 5e-5 .. 4e-4), where the consistent variant is off by up to 2.5e-2 (its missing powers of 1/L
    near contact, its missing eps^5 far apart)."""
    comparison = compare(TABLE, eps=(0.05, 0.1, 0.2))
    for i, L in enumerate(TABLE.L):
        for j, eps in enumerate(comparison.eps):
            full, bar = comparison.full[i, j], comparison.error[i, j]
            if not np.isfinite(full) or L < calibration.FIT_MIN_L:
                continue
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", es.ModelWarning)
                ubar = float(es.mean_velocity(params(eps, L), "quadrature", CALIBRATED))
            assert abs(ubar - full) <= bar, (L, eps)
    worst = np.nanmax(np.abs(comparison.relative("consistent")))
    assert worst > 3e-4


def test_cross_validation_beats_the_consistent_model_inside_the_range():
    """Each interior separation left out of the fit: the calibrated Ubar there is within 3e-4 (measured
    <= 9.6e-5, at L = 4), better than the consistent variant's worst at that L (1.1e-2 at L = 4); at the
    ends of the fitted range it extrapolates."""
    L, relative = calibration.cross_validation(eps=(0.05, 0.1, 0.2))
    model = velocity_monomials(CONSISTENT)
    full, _ = TABLE.mean_velocity(np.array([0.05, 0.1, 0.2]))
    consistent = (
        calibration.fixed_L_mean_velocity(model, np.array([0.05, 0.1, 0.2])[None, :], TABLE.L[:, None]) / full
        - 1
    )
    interior = calibration.interior(L)
    assert interior.sum() >= 3
    assert np.nanmax(np.abs(relative[interior])) < 3e-4
    assert np.all(
        np.nanmax(np.abs(relative[interior]), axis=1) < np.nanmax(np.abs(consistent[interior]), axis=1)
    )


def test_fixed_L_mean_velocity_is_the_quadrature_method():
    """The cross-validation's evaluator against the library's quadrature, both variants."""
    for config in (CONSISTENT, CALIBRATED):
        tables = velocity_monomials(config)
        expected = float(es.mean_velocity(params(0.1, 10.0), "quadrature", config))
        np.testing.assert_allclose(calibration.fixed_L_mean_velocity(tables, 0.1, 10.0), expected, rtol=1e-12)


def test_far_away_calibrated_is_the_consistent_model():
    """Each fitted power of s^0..s^3 decays faster than the model's slowest term of that power, so far
    away the calibrated c1, c3 are the asymptotic ones (fitted slopes of the relative differences: c1 as
    1/L^5, c3 as 1/L); s^4 and s^5 (which the model has not) are the fit's own."""

    def parts(a, b):  # the midpoint and the half difference
        return merge(a, b, 0.5), merge(b, {key: -c for key, c in a.items()}, 0.5)

    for fit, table in zip(
        parts(*calibration.corrections()), parts(*velocity_monomials(CONSISTENT)), strict=True
    ):
        for j in range(4):
            slowest = max((m for n, _, m in table if n == j), default=None)
            if slowest is not None:  # (the rigid pair's midpoint is zero in both)
                assert max(m for n, _, m in fit if n == j) < slowest, j
    Ls = np.array([20.0, 40.0, 80.0, 160.0])
    for n, rate in ((1, -4.5), (3, -0.9)):
        asymptotic, fitted = swimming_coefficients(CONSISTENT, n), swimming_coefficients(CALIBRATED, n)
        relative = [abs(laurent_sum(fitted, L) / laurent_sum(asymptotic, L) - 1) for L in Ls]
        assert np.polyfit(np.log(Ls), np.log(relative), 1)[0] < rate


@pytest.mark.filterwarnings("ignore::elastoswim.DriftWarning")
@pytest.mark.parametrize("actuation", ["force", "length"])
def test_every_method_agrees_and_the_mirror_swims_back(actuation):
    """closed = quadrature at fixed L (the closed form of a polynomial in f; under length actuation the
    series reversion to degree 6, error O(eps^6): 2.3e-6 at eps = 0.1, halving eps divides it by 64); stroke and ode within the stroke's effect; the mirror
    image exactly opposite."""
    config = CALIBRATED.replace(actuation=actuation)
    p = params(0.1, 10.0, 100.0)
    values = {method: float(es.mean_velocity(p, method, config)) for method in es.METHODS}
    np.testing.assert_allclose(
        values["closed"], values["quadrature"], rtol=1e-5 if actuation == "length" else 1e-12
    )
    for method in ("stroke", "ode"):
        np.testing.assert_allclose(values[method], values["quadrature"], rtol=2e-2)
    image = es.SwimmerParams(0.1, 10.0, es.Sinusoid(100.0, -1.0))
    for method in ("closed", "quadrature"):
        mirrored = float(es.mean_velocity(image, method, config.replace(orientation=-1)))
        np.testing.assert_allclose(mirrored, -values[method], rtol=1e-12)


def test_calibrated_under_jit_vmap_and_grad():
    def ubar(eps, L):
        return es.mean_velocity(es.SwimmerParams(eps, L, es.Sinusoid(100.0)), "quadrature", CALIBRATED)

    value = jax.jit(ubar)(0.1, 10.0)
    np.testing.assert_allclose(value, ubar(0.1, 10.0), rtol=1e-13)
    batch = jax.vmap(ubar, in_axes=(None, 0))(0.1, jnp.array([8.0, 10.0, 12.0]))
    np.testing.assert_allclose(batch[1], value, rtol=1e-13)
    d_eps, d_L = jax.grad(ubar, argnums=(0, 1))(0.1, 10.0)
    h = 1e-5
    np.testing.assert_allclose(d_eps, (ubar(0.1 + h, 10.0) - ubar(0.1 - h, 10.0)) / (2 * h), rtol=1e-6)
    np.testing.assert_allclose(d_L, (ubar(0.1, 10.0 + h) - ubar(0.1, 10.0 - h)) / (2 * h), rtol=1e-6)


def test_outside_the_calibrated_range_it_warns():
    with pytest.warns(es.ModelWarning, match="calibrated"):
        es.mean_velocity(params(0.05, 0.9 * L_MIN), "quadrature", CALIBRATED)
    reach = calibrated.reach_at(20.0)
    with pytest.warns(es.ModelWarning, match="calibrated"):
        es.mean_velocity(params(1.2 * reach, 20.0), "quadrature", CALIBRATED)
    with warnings.catch_warnings():  # inside the range: no range warning (nu = 100, a tiny stroke, is far
        warnings.simplefilter("error", es.ModelWarning)  # beyond the quasi-static solid: its own warning)
        warnings.simplefilter("ignore", es.FrequencyWarning)
        # judged at the stroke's closest approach, just below L = 20: the reach of the table below it
        inside = calibrated.reach_at(19.9)
        es.mean_velocity(params(inside, 20.0), "quadrature", CALIBRATED.replace(actuation="length"))
        es.mean_velocity(
            params(0.5 * calibrated.reach_at(L_MIN), L_MIN + 0.1),  # its stroke stays above L_MIN
            "quadrature",
            CALIBRATED.replace(actuation="length"),
        )
    assert calibrated.reach_at(0.99 * L_MIN) == 0.0


@pytest.mark.parametrize(
    "switch", [dict(order=2), dict(strain=False), dict(reflection=False), dict(far_field=True)]
)
def test_calibrated_refuses_the_switches_it_was_not_fitted_with(switch):
    with pytest.raises(ValueError, match="calibrated"):
        es.SwimmerConfig(variant="calibrated", **switch)


def test_the_stored_fit_is_the_fit_of_the_stored_table():
    """The model reads the fit as data (elastoswim/_calibrated_fit.py); refitting the stored table gives it
    again: the table's digest exactly, the same monomials, and the same velocities to 1e-12 over the fitted
    range (the rigid pair's powers up to 1/L^13 make the coefficients themselves ill-conditioned: another
    LAPACK moves them by ~1e-8 relative, the function they make by less than 1e-13)."""
    from elastoswim import _calibrated_fit as stored

    fresh = calibration.fit()
    assert stored.TABLE_SHA256 == fresh["digest"] == calibration.table_digest()
    s, L = np.meshgrid(np.linspace(0.0, 0.28, 8), np.geomspace(stored.SEPARATIONS[0], 200.0, 40))

    def velocity(table):  # f = 1, eps = s
        return sum(c * s**n * L**m for (n, _, m), c in table.items())

    for table, refit in zip((stored.CORRECTIONS_A, stored.CORRECTIONS_B), fresh["corrections"], strict=True):
        assert table.keys() == refit.keys()
        np.testing.assert_allclose(velocity(table), velocity(refit), rtol=0, atol=1e-12)
    assert stored.SEPARATIONS == fresh["separations"] and stored.REACH == fresh["reach"]
    np.testing.assert_allclose(stored.CROSS_VALIDATED_ERROR, fresh["cross_validated_error"], rtol=1e-6)
    assert calibrated.cross_validated_error() == stored.CROSS_VALIDATED_ERROR


def test_the_calibrated_tables_are_the_consistent_ones_plus_the_fit():
    fit = calibrated.calibrated_corrections(1)
    for table, model, correction in zip(
        velocity_monomials(CALIBRATED), velocity_monomials(CONSISTENT), fit, strict=True
    ):
        assert table == merge(model, correction)


def test_choose_method_recommends_calibrated_where_the_asymptotics_fail():
    """At L = 4 the consistent variant's measured error (1.1e-2) exceeds tol = 1e-3: the warning says the
    calibrated variant meets it; chosen for the calibrated variant, its model error is the cross-validated
    one, and inf outside the fitted range (the stroke reaching below it)."""
    config = es.SwimmerConfig(variant="consistent", actuation="length")
    near = es.SwimmerParams(0.1, 4.0, es.Sinusoid(100.0))
    with pytest.warns(es.ModelWarning, match="variant 'calibrated' is within"):
        es.choose_method(near, 1e-3, config)
    choice = es.choose_method(near, 1e-3, config.replace(variant="calibrated"))
    assert choice.config.variant == "calibrated" and choice.config.order == 3
    assert choice.model_errors["calibration"] == calibrated.cross_validated_error() < 1e-3
    outside = es.SwimmerParams(0.1, L_MIN + 0.1, es.Sinusoid(5.0))  # the stroke 4/nu reaches below L_MIN
    with pytest.warns(es.ModelWarning, match="calibration"):
        assert (
            es.choose_method(outside, 1e-3, config.replace(variant="calibrated")).model_errors["calibration"]
            == np.inf
        )
