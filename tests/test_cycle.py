"""Cycle-mean velocity: closed form, quadrature and ODE agree where they must, at the fitted rates."""

from functools import partial

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim.constants import PAPER, STRESSLET3_PAPER

C = partial(
    es.SwimmerConfig, variant="paper"
)  # this module checks the paper's model unless it says otherwise


def params(eps=0.1, L=10.0, nu=10.0, forcing=None):
    return es.SwimmerParams(eps=eps, L=L, forcing=forcing if forcing is not None else es.Sinusoid(nu=nu))


def random_fourier(rng, nu=10.0, harmonics=4, scale=0.4):
    return es.Fourier(nu, rng.normal(size=harmonics) * scale, rng.normal(size=harmonics) * scale)


def slope(x, y):
    return np.polyfit(np.log(x), np.log(np.abs(y)), 1)[0]


def test_closed_form_is_the_papers_number():
    for eps, L in [(0.1, 10.0), (0.05, 25.0)]:
        expected = float(PAPER.mean_velocity) * eps**3 / L**2
        np.testing.assert_allclose(
            es.mean_velocity(params(eps, L), "closed", config=es.SwimmerConfig(variant="paper")),
            expected,
            rtol=1e-14,
        )


def test_closed_form_general_forcing(rng):
    """Ubar = (31/760) eps^2 <f^3> (1 + 5/L^3) + (8331/17024) eps^3 <f^4> / L^2 in variant "paper".

    31/760 = -U_2/2: B's own drift, its mobility falling as U_2 eps^2 f_B^2. 31/152 = (1/2)(31/38 - 31/76):
    A in B's v^(2) (axial far field -(31/38)/r^3) and B's Faxen correction (31/228) Lap of A's Stokeslet
    (-3/L^3). Moments of the Fourier series checked on a fine grid.
    """
    forcing = random_fourier(rng)
    t = np.linspace(0, float(forcing.period), 4001)[:-1]
    f = np.asarray(forcing(jnp.asarray(t)))
    eps, L = 0.1, 10.0
    expected = (31 / 760 + 31 / 152 / L**3) * eps**2 * np.mean(f**3) + float(STRESSLET3_PAPER) * np.mean(
        f**4
    ) * eps**3 / L**2
    assert abs(np.mean(f**3)) > 1e-3  # a forcing that exercises the <f^3> term
    np.testing.assert_allclose(
        es.mean_velocity(params(eps, L, forcing=forcing), "closed", config=es.SwimmerConfig(variant="paper")),
        expected,
        rtol=1e-12,
    )


@pytest.mark.parametrize("kind", ["sinusoid", "fourier"])
def test_closed_form_equals_far_field_quadrature(kind, rng):
    p = params(forcing=random_fourier(rng) if kind == "fourier" else None)
    closed = es.mean_velocity(p, "closed", config=es.SwimmerConfig(variant="paper"))
    quadrature = es.mean_velocity(p, "quadrature", C(far_field=True))
    # The same far-field model, by moments and by the trapezoidal rule (exact for trigonometric
    # polynomials). Terms odd in f of size 3/(2L) average to zero only to round-off, ~1e-17 absolute.
    np.testing.assert_allclose(quadrature, closed, rtol=1e-11)


def test_full_quadrature_approaches_closed_form_as_inverse_L_squared():
    Ls = np.array([10.0, 20.0, 40.0, 80.0])
    rel = [
        float(
            es.mean_velocity(params(L=L), "quadrature", config=es.SwimmerConfig(variant="paper"))
            / es.mean_velocity(params(L=L), "closed", config=es.SwimmerConfig(variant="paper"))
        )
        - 1
        for L in Ls
    ]
    # docs/physics.md section 2.2: the full fields carry relative corrections O(1/L^2).
    assert abs(slope(Ls, rel) + 2) < 0.05


def test_ode_approaches_quadrature_as_the_stroke_shrinks():
    nus = np.array([20.0, 40.0, 80.0, 160.0])
    rel = [
        float(
            es.mean_velocity(params(nu=nu), "ode", config=es.SwimmerConfig(variant="paper"))
            / es.mean_velocity(params(nu=nu), "quadrature", config=es.SwimmerConfig(variant="paper"))
        )
        - 1
        for nu in nus
    ]
    stroke = 2 / nus / 10.0
    # Finite stroke changes <f^4 / L(t)^2> at first order in (2/nu)/L.
    assert abs(slope(stroke, rel) - 1) < 0.05
    assert abs(rel[-1]) < 5e-3


def test_ode_converges_at_the_solvers_order():
    p = params()
    reference = es.mean_velocity(p, "ode", C(solver="dopri8", rtol=1e-13, atol=1e-16))
    steps = np.array([8, 16, 32])
    errors = [
        float(es.mean_velocity(p, "ode", C(step="constant", steps_per_cycle=int(n))) - reference)
        for n in steps
    ]
    # Tsit5 is fifth order; the periodic forcing lets a little more show (slope about -6).
    assert -7.0 < slope(steps, errors) < -4.5


def test_ode_converges_with_tolerance():
    p = params()
    reference = es.mean_velocity(p, "ode", C(solver="dopri8", rtol=1e-13, atol=1e-16))
    errors = [
        abs(float(es.mean_velocity(p, "ode", C(rtol=rt, atol=rt / 100)) / reference) - 1)
        for rt in (1e-6, 1e-8, 1e-10)
    ]
    assert errors[0] > errors[1] > errors[2] and errors[2] < 1e-6


@pytest.mark.parametrize("kind", ["sinusoid", "fourier"])
def test_rigid_pair_stroke_is_the_exact_first_reflection_solution(kind, rng):
    """eps = 0: two identical rigid spheres. Their midpoint does not move at all (U_A + U_B = 0 term by
    term in the first reflection, so the scallop theorem holds here as an identity of the model, not as
    a check of the dynamics). The dynamics are in L(t): dL/dt = -2 f(t) g(L), g = 1 - 3/(2L) + 1/L^3,
    solved exactly by G(L(t)) = G(L0) - 2 int_0^t f with G' = 1/g (SciPy quadrature and root finding)."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    p = params(eps=0.0, forcing=random_fourier(rng) if kind == "fourier" else None)
    trajectory = es.simulate(p, C(cycles=2, rtol=1e-12, atol=1e-14))
    np.testing.assert_array_equal(trajectory.cycle_displacement, 0.0)  # the identity
    g = lambda L: 1 - 3 / (2 * L) + 1 / L**3  # noqa: E731
    G = lambda L: quad(lambda x: 1 / g(x), 10.0, L, epsabs=1e-14, epsrel=1e-14)[0]  # noqa: E731
    ts, separation = np.asarray(trajectory.ts)[::16], np.asarray(trajectory.separation)[::16]
    stroke = np.asarray(jax.vmap(p.forcing.integral)(jnp.asarray(ts)))
    exact = [brentq(lambda L, F=F: G(L) + 2 * F, 2.01, 40.0, xtol=1e-14) for F in stroke]
    assert np.ptp(separation) > 0.05
    np.testing.assert_allclose(separation, exact, rtol=1e-9)


def test_time_reversible_shape_gives_no_swimming():
    """Truncated at O(eps^2) B's shape is fore-aft symmetric and the velocities odd in f; a forcing odd
    about half period (f(tau - t) = -f(t)) then retraces the same path: zero net displacement."""
    p = params(eps=0.2)
    trajectory = es.simulate(p, C(order=2, rtol=1e-12, atol=1e-14))
    assert abs(float(trajectory.cycle_displacement[0])) < 1e-12 * 0.4
    assert abs(float(es.mean_velocity(p, "ode", C(order=3)))) > 1e-6  # while order 3 swims


@pytest.mark.parametrize("method", es.METHODS)
def test_mirror_image_swims_the_other_way(method):
    """Mirroring z -> -z maps A behind B with forcing f to A ahead of B with forcing -f."""
    p = params()
    mirrored = params(forcing=es.Sinusoid(nu=10.0, amplitude=-1.0))
    u = es.mean_velocity(p, method, config=es.SwimmerConfig(variant="paper"))
    u_mirror = es.mean_velocity(mirrored, method, C(orientation=-1))
    assert float(u) > 0  # towards the elastic sphere B, at +z
    np.testing.assert_allclose(u_mirror, -u, rtol=1e-9)


@pytest.mark.parametrize("method", ["closed", "quadrature"])
def test_paper_mean_velocity_is_even_in_f(method, rng):
    """Even in f for forcings with <f^3> = 0: here odd harmonics only, f(t + tau/2) = -f(t)."""
    forcing = random_fourier(rng, harmonics=5)
    odd = jnp.array([1.0, 0.0, 1.0, 0.0, 1.0])
    forcing = es.Fourier(forcing.nu, forcing.cos * odd, forcing.sin * odd)
    flipped = es.Fourier(forcing.nu, -forcing.cos, -forcing.sin)
    # atol: Ubar ~ 3e-7 is what is left of the two spheres' O(0.1) velocities, so its round-off is
    # absolute, ~1e-17 (choose.ROUNDOFF per max|f|), not relative
    np.testing.assert_allclose(
        es.mean_velocity(params(forcing=flipped), method, config=es.SwimmerConfig(variant="paper")),
        es.mean_velocity(params(forcing=forcing), method, config=es.SwimmerConfig(variant="paper")),
        rtol=1e-12,
        atol=es.choose.ROUNDOFF * forcing.peak(),
    )


def test_odd_part_in_f_is_the_self_drift(rng):
    """For <f^3> != 0, Ubar(f) - Ubar(-f) = 2 (31/760) eps^2 <f^3> (1 + 5/L^3): B's drift under a lopsided force."""
    forcing = random_fourier(rng)
    flipped = es.Fourier(forcing.nu, -forcing.cos, -forcing.sin)
    f3 = float(es.cycle.forcing_moments(params(forcing=forcing), C())[3])
    expected = 2 * (31 / 760) * 0.01 * f3 * (1 + 5 / 10.0**3)
    for method, rtol in (("closed", 1e-10), ("quadrature", 1e-3)):  # full fields: + O(1/L^5) terms
        odd = es.mean_velocity(
            params(forcing=forcing), method, config=es.SwimmerConfig(variant="paper")
        ) - es.mean_velocity(params(forcing=flipped), method, config=es.SwimmerConfig(variant="paper"))
        np.testing.assert_allclose(odd, expected, rtol=rtol)


def test_paper_ode_mean_velocity_even_in_f_at_small_stroke():
    u = es.mean_velocity(params(nu=200.0), "ode", config=es.SwimmerConfig(variant="paper"))
    u_flipped = es.mean_velocity(
        params(forcing=es.Sinusoid(200.0, -1.0)), "ode", config=es.SwimmerConfig(variant="paper")
    )
    # f -> -f starts the stroke outwards instead of inwards: they differ at O(stroke / L) = 1e-3.
    np.testing.assert_allclose(u_flipped, u, rtol=4e-3)


def test_closed_form_sensitivities_exact():
    p = params()
    u, grad = es.mean_velocity_grad(p, "closed", mode="reverse", config=es.SwimmerConfig(variant="paper"))
    np.testing.assert_allclose(grad.eps, 3 * u / p.eps, rtol=1e-13)
    np.testing.assert_allclose(grad.L, -2 * u / p.L, rtol=1e-13)


def test_ode_gradients_match_finite_differences_and_modes_agree():
    p = params()
    _, forward = es.mean_velocity_grad(p, "ode", mode="forward", config=es.SwimmerConfig(variant="paper"))
    _, reverse = es.mean_velocity_grad(p, "ode", mode="reverse", config=es.SwimmerConfig(variant="paper"))
    for name in ("eps", "L"):
        np.testing.assert_allclose(getattr(forward, name), getattr(reverse, name), rtol=1e-9)
    for name, h in (("eps", 1e-4), ("L", 1e-3)):
        up = es.mean_velocity(params(**{name: getattr(p, name) + h}), "ode", C(rtol=1e-12, atol=1e-15))
        down = es.mean_velocity(params(**{name: getattr(p, name) - h}), "ode", C(rtol=1e-12, atol=1e-15))
        np.testing.assert_allclose(getattr(forward, name), (up - down) / (2 * h), rtol=1e-6)
    np.testing.assert_allclose(forward.forcing.nu, reverse.forcing.nu, rtol=1e-9)
    # nu also sets the period, over which the ODE runs in scaled time: check it by differences too
    h = 1e-3
    up = es.mean_velocity(params(nu=10.0 + h), "ode", C(rtol=1e-12, atol=1e-15))
    down = es.mean_velocity(params(nu=10.0 - h), "ode", C(rtol=1e-12, atol=1e-15))
    np.testing.assert_allclose(forward.forcing.nu, (up - down) / (2 * h), rtol=1e-5)


def test_gradient_with_respect_to_fourier_coefficients(rng):
    forcing = random_fourier(rng, nu=10.0, harmonics=3, scale=0.3)
    p = params(forcing=forcing)
    _, grad = es.mean_velocity_grad(p, "quadrature", mode="reverse", config=es.SwimmerConfig(variant="paper"))
    h = 1e-5
    for k in range(3):

        def at(delta):
            f = es.Fourier(forcing.nu, forcing.cos, forcing.sin.at[k].add(delta))
            return float(
                es.mean_velocity(params(forcing=f), "quadrature", config=es.SwimmerConfig(variant="paper"))
            )

        np.testing.assert_allclose(grad.forcing.sin[k], (at(h) - at(-h)) / (2 * h), rtol=1e-6)


@pytest.mark.parametrize("method", es.METHODS)
def test_vmap_equals_loop(method):
    eps = jnp.array([0.05, 0.1, 0.15])
    Ls = jnp.array([8.0, 10.0, 14.0])
    batched = jax.vmap(
        lambda e, L: es.mean_velocity(
            es.SwimmerParams(e, L, es.Sinusoid(10.0)), method, config=es.SwimmerConfig(variant="paper")
        )
    )(eps, Ls)
    loop = [
        es.mean_velocity(params(float(e), float(L)), method, config=es.SwimmerConfig(variant="paper"))
        for e, L in zip(eps, Ls, strict=True)
    ]
    np.testing.assert_allclose(batched, loop, rtol=1e-10)


def test_new_values_do_not_recompile():
    from elastoswim.cycle import _rates_jit

    es.mean_velocity(params(0.1, 10.0), "ode", config=es.SwimmerConfig(variant="paper"))
    before = _rates_jit._cached._cache_size()  # equinox's jit wraps one jax.jit: its cache counts compiles
    es.mean_velocity(params(0.12, 11.0, 12.0), "ode", config=es.SwimmerConfig(variant="paper"))
    es.mean_velocity(params(0.07, 9.0, 8.0), "ode", config=es.SwimmerConfig(variant="paper"))
    assert _rates_jit._cached._cache_size() == before
    es.mean_velocity(
        params(0.07, 9.0, 8.0), "quadrature", C(quadrature_points=37)
    )  # a new program: the count moves
    assert _rates_jit._cached._cache_size() == before + 1


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_stroke_quadrature_is_the_ode_under_length_actuation(variant):
    config = C(variant=variant, actuation="length", rtol=1e-12, atol=1e-15)
    p = params(eps=0.1, L=6.0, nu=3.0)  # a large stroke: 4/nu = 1.3 against L - 2 = 4
    ode = es.mean_velocity(p, "ode", config)
    np.testing.assert_allclose(es.mean_velocity(p, "stroke", config), ode, rtol=1e-10)
    assert abs(float(es.mean_velocity(p, "quadrature", config) / ode) - 1) > 0.1  # fixed L is far off


def test_stroke_quadrature_error_is_second_order_in_the_stroke():
    """Force actuation: fixed-L quadrature errs at first order in stroke/L (2/nu / L), the linearised
    stroke at second order: fitted slopes 1 and 2 against 1/nu."""
    nus = np.array([5.0, 10.0, 20.0, 40.0])
    reference = C(solver="dopri8", rtol=1e-13, atol=1e-16)
    errors = {m: [] for m in ("quadrature", "stroke")}
    for nu in nus:
        p = params(eps=0.02, L=10.0, nu=nu)
        ode = float(es.mean_velocity(p, "ode", reference))
        for m in errors:
            errors[m].append(
                abs(float(es.mean_velocity(p, m, config=es.SwimmerConfig(variant="paper"))) / ode - 1)
            )
    slopes = {m: np.polyfit(np.log(1 / nus), np.log(e), 1)[0] for m, e in errors.items()}
    assert abs(slopes["quadrature"] - 1) < 0.1 and abs(slopes["stroke"] - 2) < 0.25, slopes


def test_gradient_restricted_to_named_leaves():
    p = params()
    _, full = es.mean_velocity_grad(p, "ode", mode="forward", config=es.SwimmerConfig(variant="paper"))
    for mode in ("forward", "reverse"):
        value, grad = es.mean_velocity_grad(
            p, "ode", mode=mode, wrt=("eps", "L"), config=es.SwimmerConfig(variant="paper")
        )
        assert sorted(grad) == ["L", "eps"]
        # (forward mode solves a wider state: another program, whose rounding moves the steps at ~1e-11)
        np.testing.assert_allclose(
            value, es.mean_velocity(p, "ode", config=es.SwimmerConfig(variant="paper")), rtol=1e-9
        )
        np.testing.assert_allclose([grad["eps"], grad["L"]], [full.eps, full.L], rtol=1e-9)
    _, nu = es.mean_velocity_grad(p, "closed", wrt="forcing.nu", config=es.SwimmerConfig(variant="paper"))
    assert float(nu["forcing.nu"]) == 0.0  # the closed form depends on <f^k> only
    with pytest.raises(ValueError, match="'mass' is not an array leaf"):
        es.mean_velocity_grad(p, "ode", wrt=("mass",), config=es.SwimmerConfig(variant="paper"))


@pytest.mark.parametrize(
    "variant, actuation",
    [
        ("paper", "force"),
        ("consistent", "force"),
        ("consistent", "length"),
    ],
)
def test_sensitivity_equations_equal_forward_mode_through_the_solver(variant, actuation):
    """mean_velocity_grad's forward mode solves dS/dtau = J S + d rhs/dtheta beside the state; it must be
    the derivative diffrax.ForwardMode gives by differentiating the solver (the same steps)."""
    from elastoswim.dynamics import _solved_means  # the solve without the cycle means' own jvp rule

    config = C(variant=variant, actuation=actuation)
    # (length actuation nests a Newton solve in every jvp: the four leaves of a sinusoid keep it quick)
    forcing = (
        es.Fourier(10.0, jnp.array([0.1, 0.0]), jnp.array([0.9, 0.2]))
        if actuation == "force"
        else es.Sinusoid(10.0)
    )
    p = params(forcing=forcing)
    _value, grad = es.mean_velocity_grad(p, "ode", config)
    through = jax.jacfwd(lambda q: _solved_means(q, config.replace(adjoint="forward"))[0])(p)
    for a, b in zip(jax.tree.leaves(grad), jax.tree.leaves(through), strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-8, atol=1e-12 * float(jnp.max(jnp.abs(b))))


def test_the_registry_lists_every_method_and_only_those():
    """Every registered method runs; an unregistered name is refused with the registry's list; the methods
    without time steps are the choice's cheap candidates, in the registry's order."""
    from elastoswim.methods import QUADRATURES, REGISTRY, cost_rank

    p = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
    values = [float(es.mean_velocity(p, m.name, es.SwimmerConfig())) for m in REGISTRY]
    # the stroke is 0.4 on L = 10, and "closed" keeps only the far field: 5.6 % off (measured)
    np.testing.assert_allclose(values, values[-1], rtol=0.1)
    assert es.METHODS == tuple(m.name for m in REGISTRY) and QUADRATURES == ("closed", "quadrature", "stroke")
    assert [cost_rank(m) for m in es.METHODS] == list(range(len(REGISTRY)))
    with pytest.raises(ValueError, match=r"mean_velocity: method must be one of \('closed'"):
        es.mean_velocity(p, "magic", es.SwimmerConfig())
