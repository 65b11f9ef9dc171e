"""The ODE cycle means' own derivative rule (dynamics.cycle_means): jax.grad, jax.jvp and jax.jacrev of
mean_velocity as they stand equal reverse mode through the solver and finite differences, in both of the
rule's branches, under jit and vmap; second derivatives work with the adjoint that supports them, or
raise saying which."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es
from elastoswim import dynamics

C = es.SwimmerConfig


def sinusoid(eps=0.1, L=10.0, nu=10.0):
    return es.SwimmerParams(eps, L, es.Sinusoid(nu))


def fourier():
    return es.SwimmerParams(
        0.1, 10.0, es.Fourier(10.0, jnp.array([0.1, 0.0, 0.05]), jnp.array([0.9, 0.2, 0.0]))
    )


def through_the_solver(p, config):
    """Ubar by reverse mode through diffrax (RecursiveCheckpointAdjoint), without the rule."""
    return jax.grad(lambda q: dynamics._solved_means(q, config)[0])(p)


def assert_trees_close(a, b, rtol=1e-8):
    """Leaf by leaf to ``rtol``, with an absolute floor of ``rtol`` times the largest entry of the whole
    tree (a leaf 1e-4 of the largest, e.g. a drift's derivative, is otherwise held to round-off)."""
    scale = max(float(jnp.max(jnp.abs(y))) for y in jax.tree.leaves(b))
    for x, y in zip(jax.tree.leaves(a), jax.tree.leaves(b), strict=True):
        np.testing.assert_allclose(x, y, rtol=rtol, atol=rtol * scale)


@pytest.mark.parametrize(
    "variant, actuation, forcing",
    [
        pytest.param("paper", "force", "fourier", marks=pytest.mark.slow),
        ("consistent", "force", "sinusoid"),
        ("consistent", "force", "fourier"),
        ("paper", "length", "sinusoid"),
        pytest.param("consistent", "length", "sinusoid", marks=pytest.mark.slow),
    ],
)
def test_jax_grad_equals_reverse_mode_through_the_solver(variant, actuation, forcing):
    """Every leaf of a sinusoid (four entries) or of a Fourier forcing (nine) through the rule (the
    sensitivity equations, up to SENSITIVITY_ENTRIES), against diffrax's own reverse mode, to 1e-8; the
    rule's reverse branch is checked against its forward one below."""
    config = C(variant=variant, actuation=actuation)
    for p in {"sinusoid": [sinusoid()], "fourier": [fourier()]}[forcing]:
        grad = jax.grad(lambda q: es.mean_velocity(q, "ode", config))(p)
        assert_trees_close(grad, through_the_solver(p, config))


def test_both_branches_give_the_same_derivative(monkeypatch):
    """The sensitivity equations and reverse mode through the solve, forced one way and the other."""
    config = C(variant="paper")
    p = fourier()
    out = {}
    for entries in (0, 100):
        monkeypatch.setattr(dynamics, "SENSITIVITY_ENTRIES", entries)
        out[entries] = jax.jacrev(lambda q: dynamics.cycle_means(q, config))(p)
    assert_trees_close(out[0], out[100])


def test_gradient_matches_central_differences():
    """dUbar/d(eps, L, nu) by jax.grad against central differences of the ODE at a tight tolerance."""
    config = C(rtol=1e-12, atol=1e-15)
    grad = jax.grad(lambda q: es.mean_velocity(q, "ode", config))(sinusoid())
    base = {"eps": 0.1, "L": 10.0, "nu": 10.0}
    for name, exact, step in (("eps", grad.eps, 1e-4), ("L", grad.L, 1e-3), ("nu", grad.forcing.nu, 1e-3)):
        plus, minus = (
            float(es.mean_velocity(sinusoid(**{**base, name: base[name] + sign * step}), "ode", config))
            for sign in (1, -1)
        )
        np.testing.assert_allclose(exact, (plus - minus) / (2 * step), rtol=1e-6, err_msg=name)


def test_jvp_and_jacfwd_need_no_forward_adjoint():
    """Forward mode through mean_velocity with the default (reverse-only) adjoint: the rule's own jvp."""
    p = sinusoid()
    _, tangent = jax.jvp(lambda e: es.mean_velocity(es.SwimmerParams(e, p.L, p.forcing)), (p.eps,), (1.0,))
    _, grad = es.mean_velocity_grad(p, "ode", wrt=("eps",))
    np.testing.assert_allclose(tangent, grad["eps"], rtol=1e-12)
    rates = jax.jacfwd(lambda q: es.mean_rates(q, "ode", C(actuation="force")).separation)(p)
    assert np.isfinite(rates.L) and rates.L != 0


def test_grad_under_jit_and_vmap_equals_one_by_one():
    config = C(variant="consistent")
    grad = jax.grad(
        lambda e, L: es.mean_velocity(es.SwimmerParams(e, L, es.Sinusoid(10.0)), "ode", config), (0, 1)
    )
    eps, L = jnp.array([0.05, 0.1, 0.2]), jnp.array([8.0, 10.0, 20.0])
    batched = jax.jit(jax.vmap(grad))(eps, L)
    for i in range(3):
        one = grad(eps[i], L[i])
        # dUbar/dL (~1e-5) is a difference of O(1) velocities: batched and one by one differ in its
        # round-off (6e-16 seen on the dependency floors), not in its digits
        np.testing.assert_allclose([batched[0][i], batched[1][i]], one, rtol=1e-12, atol=1e-14)


def test_hessian_with_the_direct_adjoint_and_a_clear_error_otherwise():
    def ubar(x, adjoint):
        return es.mean_velocity(es.SwimmerParams(x[0], x[1], es.Sinusoid(10.0)), "ode", C(adjoint=adjoint))

    x = jnp.array([0.1, 10.0])
    hessian = jax.hessian(lambda x: ubar(x, "direct"))(x)
    step = jnp.array([1e-4, 0.0])
    gradient = jax.grad(lambda x: ubar(x, "recursive"))
    row = (gradient(x + step) - gradient(x - step)) / (2 * step[0])
    np.testing.assert_allclose(hessian[0], row, rtol=1e-6)
    np.testing.assert_allclose(hessian, hessian.T, rtol=1e-10)
    with pytest.raises(TypeError, match="forward mode needs adjoint='forward' or 'direct'"):
        jax.hessian(lambda x: ubar(x, "recursive"))(x)


@pytest.mark.slow  # 20 s: make test-all
def test_second_derivatives_agree_across_the_adjoints_that_support_them():
    def ubar(x, adjoint):
        return es.mean_velocity(es.SwimmerParams(x[0], x[1], es.Sinusoid(10.0)), "ode", C(adjoint=adjoint))

    x = jnp.array([0.1, 10.0])
    hessian = jax.hessian(lambda x: ubar(x, "direct"))(x)
    np.testing.assert_allclose(jax.hessian(lambda x: ubar(x, "forward"))(x), hessian, rtol=1e-10)
    np.testing.assert_allclose(jax.jacrev(jax.jacrev(lambda x: ubar(x, "recursive")))(x), hessian, rtol=1e-10)


def test_a_nested_forcings_leaves_are_differentiated():
    """A forcing inside another (``Negated``): the rule finds the inner leaves (a rule that looked one
    level deep failed on them alone and returned zero for them beside eps), in both branches, and equals
    the forcing written out."""
    inner = es.Fourier(10.0, jnp.array([0.1, 0.0, 0.05]), jnp.array([0.9, 0.2, 0.0]))
    written_out = es.Fourier(10.0, -inner.cos, -inner.sin)
    config = C(step="constant", steps_per_cycle=16)  # the rule is the same; constant steps compile faster
    for negated, plain in (
        (es.Negated(es.Sinusoid(10.0, -1.0)), es.Sinusoid(10.0)),
        (es.Negated(inner), written_out),
    ):
        grad = jax.grad(lambda f: es.mean_velocity(es.SwimmerParams(0.1, 10.0, f), "ode", config))(negated)
        expected = jax.grad(lambda f: es.mean_velocity(es.SwimmerParams(0.1, 10.0, f), "ode", config))(plain)
        assert float(jnp.max(jnp.abs(grad.inner.nu))) > 0
        np.testing.assert_allclose(grad.inner.nu, expected.nu, rtol=1e-10)
        # with eps differentiated too (the rule had then found eps alone: a silent zero for the rest)
        whole = jax.grad(lambda p: es.mean_velocity(p, "ode", config))(es.SwimmerParams(0.1, 10.0, negated))
        np.testing.assert_allclose(whole.forcing.inner.nu, grad.inner.nu, rtol=1e-10)
        for name in ("amplitude",) if isinstance(plain, es.Sinusoid) else ("cos", "sin"):
            np.testing.assert_allclose(
                getattr(grad.inner, name), -getattr(expected, name), rtol=1e-10, atol=1e-14
            )
