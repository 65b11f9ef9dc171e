"""Exact axial drag of two equal spheres (elastoswim.rigid_pair) against independent references.

Where each reference comes from:
* Stimson & Jeffery's (1926) boundary-value problem itself: their stream function, per-mode boundary
  conditions on the sphere and force sum (as transcribed in lumicks/pylake
  ``force_calibration/detail/drag_models.py``, whose tests check its coefficients against the paper's
  linear system, eq. 26), solved here mode by mode for the even
  (equal velocities) and odd (approaching) solutions. The odd solve does not assume Brenner's result,
  so it decides between his free-surface and rigid-wall formulas.
* lumicks/pylake ``tests/test_drag.py`` (``test_2d_coupling_factors``): 0.8047217606696428 for two
  beads of radius 0.5 um, 3 um apart (L = 6) moving together along their line of centres.
* A Basilisk sandbox test ("Sphere moving infinitely slowly towards a plane surface in a Stokes flow"):
  Brenner's (1961) rigid-wall factor at gap/radius 0.4, 0.1, 0.01 = 3.73562, 11.4592, 101.896 (400
  terms). Used only to pin down the *wrong* formula of the negative control.
* Far field: Batchelor (1976) / Jeffrey & Onishi (1984) for equal spheres, x11a = 1 - 15/(4 L^4),
  x12a = 3/(2L) - 1/L^3 (+ O(L^-7)); so exact - first reflection = -15/(4 L^4) for both motions.
* Near contact: lubrication F = 6 pi mu (a/2)^2 (2U)/h, i.e. lambda = 1/(2h), plus Jeffrey & Onishi's
  log term 2 g2 ln(1/h) = (9/20) ln(1/h); equal velocities: lambda -> 0.645 (Faxen; Cooley & O'Neill 1969).
The published tables of Stimson & Jeffery (1926) and Brenner (1961) were not available to us in
text form, so no table values are asserted here.
"""

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim import rigid_pair as ts

DRAGS = [ts.equal_velocity_drag, ts.approach_drag]
# One long truncation for every near-contact check (one compilation): ~40/alpha terms suffice down to
# h = L - 2 = 1e-4 (alpha = 0.01).
LONG = 5000
PUBLIC = [
    *DRAGS,
    ts.approach_mobility,
    ts.equal_velocity_mobility,
    ts.first_reflection_approach,
    ts.first_reflection_equal_velocity,
    ts.first_reflection_error,
]


def _boundary_value_drag(alpha, odd):
    """lambda from Stimson & Jeffery's stream function ``U_n = A cosh(p xi) + B sinh(p xi) + C cosh(q xi)
    + D sinh(q xi)`` (p = n - 1/2, q = n + 3/2, focal length 1): on the sphere xi = alpha,
    ``U_n = g_n`` and ``U_n' = g_n'`` with ``g_n = -k_n [(2n+3) e^(-p xi) - (2n-1) e^(-q xi)]``; force
    ``lambda = -(sqrt 2 / 3) sinh(alpha) sum (2n+1)(A+B+C+D)``. Even solution: both spheres at +U;
    odd: the mirror sphere at -U."""
    n = np.arange(1.0, int(60 / alpha) + 11)
    k = n * (n + 1) / (np.sqrt(2) * (2 * n - 1) * (2 * n + 1) * (2 * n + 3))
    p, q = n - 0.5, n + 1.5
    g = -k * ((2 * n + 3) * np.exp(-p * alpha) - (2 * n - 1) * np.exp(-q * alpha))
    dg = k * ((2 * n + 3) * p * np.exp(-p * alpha) - (2 * n - 1) * q * np.exp(-q * alpha))
    # The two unknowns multiply cosh (even) or sinh (odd) in U_n, and the other one in U_n'.
    value, slope = (np.sinh, np.cosh) if odd else (np.cosh, np.sinh)
    m00, m01 = value(p * alpha), value(q * alpha)
    m10, m11 = p * slope(p * alpha), q * slope(q * alpha)
    det = m00 * m11 - m01 * m10
    first, second = (g * m11 - m01 * dg) / det, (m00 * dg - m10 * g) / det
    return -np.sqrt(2) / 3 * np.sinh(alpha) * np.sum((2 * n + 1) * (first + second))


def _brenner_wall(L):
    """Brenner's rigid no-slip wall factor for a sphere whose centre is L/2 from the wall (the wrong
    formula for two approaching spheres; the negative control)."""
    alpha = np.arccosh(L / 2)
    n = np.arange(1.0, min(400, int(300 / alpha)) + 1)
    m = 2 * n + 1
    bracket = (2 * np.sinh(m * alpha) + m * np.sinh(2 * alpha)) / (
        4 * np.sinh(m * alpha / 2) ** 2 - m**2 * np.sinh(alpha) ** 2
    ) - 1
    return 4 / 3 * np.sinh(alpha) * np.sum(n * (n + 1) / ((2 * n - 1) * (2 * n + 3)) * bracket)


@pytest.mark.parametrize("alpha", [0.3, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
def test_closed_forms_solve_the_stimson_jeffery_boundary_value_problem(alpha):
    L = 2 * np.cosh(alpha)
    np.testing.assert_allclose(ts.equal_velocity_drag(L), _boundary_value_drag(alpha, odd=False), rtol=1e-13)
    np.testing.assert_allclose(ts.approach_drag(L), _boundary_value_drag(alpha, odd=True), rtol=1e-13)


def test_equal_velocity_against_pylake_reference():
    """lumicks/pylake test_2d_coupling_factors: equal beads a = 0.5 um, centres 3 um apart."""
    np.testing.assert_allclose(ts.equal_velocity_drag(6.0), 0.8047217606696428, rtol=1e-9)


@pytest.mark.parametrize("L", [2.001, 2.01, 2.5, 6.0, 40.0])
def test_against_the_printed_series_in_extended_precision(L):
    """The published formulas term by term at 30 digits (mpmath), before our overflow-free rewriting."""
    mp = pytest.importorskip("mpmath")
    mp.mp.dps = 30
    alpha = mp.acosh(mp.mpf(L) / 2)
    terms = int(45 / float(alpha)) + 10  # the printed series, summed to convergence
    s = mp.sinh(alpha)
    equal = approach = mp.mpf(0)
    for n in range(1, terms + 1):
        m, c = 2 * n + 1, mp.mpf(n * (n + 1)) / ((2 * n - 1) * (2 * n + 3))
        equal += c * (
            1
            - (4 * mp.sinh(m * alpha / 2) ** 2 - m**2 * s**2)
            / (2 * mp.sinh(m * alpha) + m * mp.sinh(2 * alpha))
        )
        approach += c * (
            (4 * mp.cosh(m * alpha / 2) ** 2 + m**2 * s**2)
            / (2 * mp.sinh(m * alpha) - m * mp.sinh(2 * alpha))
            - 1
        )
    np.testing.assert_allclose(ts.equal_velocity_drag(L, LONG), float(4 * s / 3 * equal), rtol=2e-15)
    np.testing.assert_allclose(ts.approach_drag(L, LONG), float(4 * s / 3 * approach), rtol=2e-15)


def test_approach_is_the_free_surface_not_the_no_slip_wall():
    # The control formula is right: it reproduces the Basilisk table of Brenner's rigid-wall factor.
    for gap, kappa in [(0.4, 3.73562), (0.1, 11.4592), (0.01, 101.896)]:
        np.testing.assert_allclose(_brenner_wall(2 + 2 * gap), kappa, rtol=1e-5)
    # Far field: 1 - 1/lambda = c/L with c = 3/2 for two spheres (free surface), 9/4 for the wall.
    L = 400.0
    assert (1 - float(ts.approach_mobility(L))) * L == pytest.approx(1.5, abs=1e-2)
    assert (1 - 1 / _brenner_wall(L)) * L == pytest.approx(2.25, abs=1e-2)
    # Near contact the wall's lambda is 4x larger (2/h against 1/(2h), h = L - 2).
    h = 1e-2
    assert float(ts.approach_drag(2 + h)) * h == pytest.approx(0.53, abs=0.01)
    assert _brenner_wall(2 + h) * h == pytest.approx(2.0, abs=0.05)


@pytest.mark.parametrize(
    "exact, first",
    [
        (ts.approach_mobility, ts.first_reflection_approach),
        (ts.equal_velocity_mobility, ts.first_reflection_equal_velocity),
    ],
)
def test_far_field_difference_from_first_reflection_decays_as_L_to_minus_4(exact, first):
    L = np.geomspace(10.0, 80.0, 8)
    difference = np.asarray(exact(L)) - np.asarray(first(L))
    assert np.all(difference < 0)
    slope = np.polyfit(np.log(L), np.log(-difference), 1)[0]
    assert slope == pytest.approx(-4.0, abs=0.1)
    # Its coefficient tends to Jeffrey & Onishi's -15/4 (next correction O(1/L^2)).
    coefficient = difference * L**4
    assert coefficient[-1] == pytest.approx(-15 / 4, abs=5e-3)
    assert abs(coefficient[-1] + 15 / 4) < abs(coefficient[0] + 15 / 4)


def test_lubrication_limit_of_the_approach():
    h = np.geomspace(1e-3, 1e-2, 9)
    drag = np.asarray(ts.approach_drag(2 + h, terms=LONG))
    slope = np.polyfit(np.log(h), np.log(drag), 1)[0]
    assert slope == pytest.approx(-1.0, abs=0.05)
    # lambda = A/h + B ln(1/h) + C + h (D ln(1/h) + E): A = 1/2 (lubrication), B = 9/20 (2 g2).
    basis = np.stack([1 / h, np.log(1 / h), np.ones_like(h), h * np.log(1 / h), h], axis=1)
    A, B, *_ = np.linalg.lstsq(basis, drag, rcond=None)[0]
    assert A == pytest.approx(0.5, abs=1e-4)
    assert B == pytest.approx(9 / 20, abs=1e-3)
    assert np.all(np.asarray(ts.approach_mobility(2 + h, terms=LONG)) < 2.1 * h)


CLOSE = np.array([2.0001, 2.001, 3.0])


def test_equal_velocity_drag_is_finite_at_contact():
    near = np.asarray(ts.equal_velocity_drag(CLOSE, terms=LONG))
    assert near[0] == pytest.approx(0.645, abs=5e-4)  # Faxen's contact value
    assert 0 < near[1] - near[0] < 1e-4  # decreasing, and converged to a finite limit


@pytest.mark.parametrize("drag", DRAGS)
def test_long_series_are_converged_and_compile_correctly(drag):
    """Past ~40/alpha terms nothing changes. (XLA:CPU once summed a fused expm1(-x)/expm1(-2x)
    reduction of >= 4096 terms wrongly under jit; 5000 terms must agree with 3000.)"""
    np.testing.assert_allclose(drag(CLOSE, terms=LONG), drag(CLOSE, terms=3000), rtol=1e-14)


@pytest.mark.parametrize("L", [2.01, 2.05])
@pytest.mark.parametrize("drag", DRAGS)
def test_default_truncation_is_converged(drag, L):
    default, doubled = float(drag(L)), float(drag(L, terms=2 * ts.DEFAULT_TERMS))
    assert abs(doubled - default) < 1e-14 * abs(doubled)
    assert abs(doubled - default) < 1e-13
    # A series too short for this closeness is refused, not summed into a wrong number.
    with pytest.raises(es.ModelError, match="too close to contact for terms=10"):
        drag(L, terms=10)
    assert abs(float(drag(L, terms=200)) - doubled) < 1e-13 * abs(doubled)


def test_jit_vmap_and_grad_agree():
    L = jnp.array([2.05, 3.0, 10.0, 80.0, 1e6])
    # All seven functions in one program: one compilation instead of seven (the file stays fast).
    compiled = jax.jit(lambda L: [(fn(L), *jax.vmap(jax.value_and_grad(fn))(L)) for fn in PUBLIC])
    step = 1e-4 * (np.asarray(L) - 2)  # relative to the gap: the drag varies on that scale near contact
    for fn, (jitted, mapped, grad) in zip(PUBLIC, compiled(L), strict=True):
        eager = np.asarray(fn(L))
        # first_reflection_error is a small difference (~1e-7 at L = 80): its noise is absolute, ~1e-16.
        np.testing.assert_allclose(jitted, eager, rtol=1e-14, atol=1e-15, err_msg=fn.__name__)
        np.testing.assert_allclose(mapped, eager, rtol=1e-14, atol=1e-15, err_msg=fn.__name__)
        central = (np.asarray(fn(L + step)) - np.asarray(fn(L - step))) / (2 * step)
        np.testing.assert_allclose(grad, central, rtol=1e-6, atol=1e-11, err_msg=fn.__name__)


def test_shapes_and_dtype():
    for fn in (ts.approach_drag, ts.first_reflection_error):
        assert fn(jnp.full((2, 2), 3.0)).shape == (2, 2)
        assert jnp.shape(fn(3.0)) == ()
        assert fn(3).dtype == jnp.float64  # integers are promoted, not refused


@pytest.mark.parametrize("fn", PUBLIC)
@pytest.mark.parametrize("L", [2.0, 1.5, -3.0, np.nan, np.inf])
def test_bad_separations_raise(fn, L):
    with pytest.raises(es.ModelError, match="L must be finite and > 2"):
        fn(L)


def test_errors_are_raised_under_jit_and_for_one_bad_element():
    fn = eqx.filter_jit(ts.approach_mobility)  # the caller's jit: equinox's reports the reason
    assert float(fn(3.0)) > 0
    with pytest.raises(eqx.EquinoxRuntimeError, match="L must be finite and > 2"):
        fn(1.999)
    with pytest.raises(es.ModelError, match="L must be finite and > 2"):
        ts.equal_velocity_drag(jnp.array([3.0, 2.0]))


@pytest.mark.parametrize("fn", PUBLIC)
def test_float32_is_refused(fn):
    with pytest.raises(es.Float64Required, match="float32"):
        fn(jnp.float32(3.0))


@pytest.mark.parametrize("terms", [0, -5, 2.5, True, None])
def test_terms_must_be_a_positive_int(terms):
    with pytest.raises(ValueError, match="terms"):
        ts.approach_drag(3.0, terms=terms)


def test_first_reflection_forms_and_error():
    L = np.array([2.5, 3.0, 4.0, 5.0, 10.0, 20.0, 40.0])
    np.testing.assert_allclose(ts.first_reflection_approach(L), 1 - 3 / (2 * L) + 1 / L**3, rtol=1e-15)
    np.testing.assert_allclose(ts.first_reflection_equal_velocity(L), 1 + 3 / (2 * L) - 1 / L**3, rtol=1e-15)
    error = np.asarray(ts.first_reflection_error(L))
    # against the independent boundary-value solve of the approach problem (not the series it is built on)
    exact = np.array([_boundary_value_drag(np.arccosh(x / 2), odd=True) for x in L])
    np.testing.assert_allclose(error, (1 - 3 / (2 * L) + 1 / L**3) * exact - 1, rtol=1e-11, atol=1e-14)
    assert np.all(error > 0) and np.all(np.diff(error) < 0)  # first reflection too fast, less so apart
    assert error[-1] == pytest.approx(15 / (4 * L[-1] ** 4), rel=0.05)
    assert error[0] > 0.25  # at L = 2.5 the first reflection is ~29% too fast


def test_stored_reflection_limit_and_the_swimmers_warning():
    import elastoswim as es

    limit = ts.reflection_limit(ts.REFLECTION_WARN)
    assert limit == pytest.approx(ts.REFLECTION_LIMIT, abs=1e-4)
    assert float(ts.first_reflection_error(limit)) == pytest.approx(ts.REFLECTION_WARN, rel=1e-4)
    with pytest.warns(
        es.FirstReflectionWarning, match=r"first reflection's pair mobility is off .* by 2\.3 %"
    ):
        # a stroke of 4/nu = 4e-4: the closest approach is the rest separation
        es.mean_velocity(es.SwimmerParams(0.1, 4.0, es.Sinusoid(1e4)), "closed")
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", es.FirstReflectionWarning)
        es.mean_velocity(es.SwimmerParams(0.1, 5.0, es.Sinusoid(1e4)), "closed")  # 0.84 %: no warning


def test_the_warning_works_next_to_contact():
    """The warning needs the exact error there: it sums enough terms rather than refusing."""
    import elastoswim as es
    from elastoswim.rigid_pair import warn_first_reflection

    with pytest.warns(
        es.FirstReflectionWarning, match=r"L = 2\.0005 < 4\.8, where .* off the exact two-sphere value"
    ):
        warn_first_reflection(2.0005, "here")
