"""jit / vmap / grad agreement, finiteness on the symmetry axis, mirror parity, and input errors."""

import subprocess
import sys

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import elastoswim as es

F, EPS = 0.8, 0.15
MIRROR = jnp.diag(jnp.array([1.0, 1.0, -1.0]))

# (name, function of (point-or-angle, f, eps), a generic argument, points on the axis)
CASES = [
    (
        "fluid_velocity",
        lambda x, f, e: es.fluid_velocity(x, f, e),
        jnp.array([0.4, -0.7, 1.3]),
        [jnp.array([0.0, 0.0, 1.0]), jnp.array([0.0, 0.0, -2.5])],
    ),
    (
        "fluid_pressure",
        lambda x, f, e: es.fluid_pressure(x, f, e),
        jnp.array([0.4, -0.7, 1.3]),
        [jnp.array([0.0, 0.0, 1.0]), jnp.array([0.0, 0.0, -2.5])],
    ),
    (
        "solid_displacement",
        lambda x, f, e: es.solid_displacement(x, f, e),
        jnp.array([0.2, 0.3, -0.5]),
        [jnp.zeros(3), jnp.array([0.0, 0.0, 0.6]), jnp.array([0.0, 0.0, -1.0])],
    ),
    (
        "solid_pressure",
        lambda x, f, e: es.solid_pressure(x, f, e),
        jnp.array([0.2, 0.3, -0.5]),
        [jnp.zeros(3), jnp.array([0.0, 0.0, 0.6])],
    ),
    (
        "surface_radius",
        lambda t, f, e: es.surface_radius(t, f, e),
        jnp.asarray(1.1),
        [jnp.asarray(0.0), jnp.asarray(np.pi)],
    ),
]
IDS = [case[0] for case in CASES]


@pytest.mark.parametrize("name, fun, arg, axis", CASES, ids=IDS)
def test_jit_and_grad_agree_with_eager(name, fun, arg, axis):
    np.testing.assert_allclose(jax.jit(fun)(arg, F, EPS), fun(arg, F, EPS), rtol=1e-14)
    g_eager = jax.jacrev(fun, argnums=(0, 1, 2))(arg, F, EPS)
    g_jit = jax.jit(jax.jacfwd(fun, argnums=(0, 1, 2)))(arg, F, EPS)
    for a, b in zip(g_eager, g_jit, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("name, fun, arg, axis", CASES, ids=IDS)
def test_vmap_equals_a_loop(name, fun, arg, axis):
    forces = jnp.array([0.3, -0.5, 0.9])
    batched = jax.vmap(fun, in_axes=(None, 0, None))(arg, forces, EPS)
    looped = jnp.stack([fun(arg, f, EPS) for f in forces])
    np.testing.assert_allclose(batched, looped, rtol=1e-15)


@pytest.mark.parametrize("name, fun, arg, axis", CASES, ids=IDS)
def test_finite_values_and_gradients_on_the_axis(name, fun, arg, axis):
    for point in axis:
        assert np.all(np.isfinite(fun(point, F, EPS)))
        for g in jax.jacfwd(fun, argnums=(0, 1, 2))(point, F, EPS):
            assert np.all(np.isfinite(g)), (name, point)


def test_scalar_functions_under_transforms():
    for fun in (es.sphere_velocity, es.aspect_ratio):
        np.testing.assert_allclose(jax.jit(fun)(F, EPS), fun(F, EPS), rtol=1e-15)
        grads = jax.grad(fun, argnums=(0, 1))(F, EPS)
        assert all(np.isfinite(g) for g in grads)
    # d U / d eps = 2 U_2 f^3 eps exactly
    assert jax.grad(es.sphere_velocity, argnums=1)(F, EPS) == pytest.approx(
        2 * (-31 / 380) * F**3 * EPS, rel=1e-14
    )


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_mirror_parity_of_the_fluid_field(variant):
    """Reversing the force mirrors the flow: ``v(x; -f) = M v(M x; f)``, ``p(x; -f) = p(M x; f)``."""
    x = jnp.array([0.5, -0.3, 1.4])
    np.testing.assert_allclose(
        es.fluid_velocity(x, -F, EPS, variant=variant),
        MIRROR @ es.fluid_velocity(MIRROR @ x, F, EPS, variant=variant),
        rtol=1e-14,
    )
    np.testing.assert_allclose(
        es.fluid_pressure(x, -F, EPS, variant=variant),
        es.fluid_pressure(MIRROR @ x, F, EPS, variant=variant),
        rtol=1e-14,
    )


def test_mirror_parity_of_the_solid_and_the_shape():
    X = jnp.array([0.2, 0.4, -0.3])
    np.testing.assert_allclose(
        es.solid_displacement(X, -F, EPS), MIRROR @ es.solid_displacement(MIRROR @ X, F, EPS), rtol=1e-14
    )
    np.testing.assert_allclose(
        es.solid_pressure(X, -F, EPS), es.solid_pressure(MIRROR @ X, F, EPS), rtol=1e-14
    )
    theta = jnp.linspace(0, np.pi, 7)
    for variant in ("paper", "consistent"):
        np.testing.assert_allclose(
            es.surface_radius(theta, -F, EPS, variant=variant),
            es.surface_radius(np.pi - theta, F, EPS, variant=variant),
            rtol=1e-14,
        )


def test_bad_inputs_raise_clear_errors():
    x = jnp.array([0.0, 0.0, 2.0])
    with pytest.raises(es.ModelError, match="eps must be"):
        es.fluid_velocity(x, F, -0.1)
    with pytest.raises(eqx.EquinoxRuntimeError, match="eps must be"):  # inside the caller's jit
        eqx.filter_jit(es.sphere_velocity)(F, -0.1)
    with pytest.raises(es.ModelError, match="eps must be"):
        jax.vmap(lambda e: es.sphere_velocity(F, e))(jnp.array([0.1, -0.1]))
    with pytest.raises(es.ModelError, match="defined in the fluid"):
        es.fluid_velocity(jnp.array([0.0, 0.5, 0.5]), F, EPS)
    with pytest.raises(eqx.EquinoxRuntimeError, match="defined in the fluid"):
        eqx.filter_jit(lambda y: es.fluid_pressure(y, F, EPS))(jnp.array([0.1, 0.1, 0.1]))
    with pytest.raises(es.ModelError, match="f must be finite"):
        es.fluid_velocity(x, jnp.nan, EPS)
    with pytest.raises(ValueError, match="order"):
        es.fluid_velocity(x, F, EPS, order=4)
    with pytest.raises(ValueError, match="order"):
        es.sphere_velocity(F, EPS, order=-1)
    with pytest.raises(ValueError, match="unknown variant"):
        es.surface_radius(0.3, F, EPS, variant="published")
    with pytest.raises(ValueError, match="shape"):
        es.fluid_velocity(jnp.ones(2), F, EPS)


def test_float32_inputs_are_refused_with_the_x64_recipe():
    x32 = jnp.array([0.0, 0.0, 2.0], dtype=jnp.float32)
    with pytest.raises(es.Float64Required, match="jax_enable_x64"):
        es.fluid_velocity(x32, F, EPS)
    with pytest.raises(es.Float64Required, match="float32"):
        es.sphere_velocity(jnp.float32(1.0), EPS)


def test_without_x64_the_library_refuses_and_does_not_flip_the_config():
    code = (
        "import jax, elastoswim as es\n"
        "try:\n    es.sphere_velocity(1.0, 0.1)\nexcept es.Float64Required as e:\n    print('REFUSED', e)\n"
        "print('X64', jax.config.read('jax_enable_x64'))\n"
    )
    env = {"JAX_ENABLE_X64": "0", "JAX_PLATFORMS": "cpu", "PATH": ""}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True
    ).stdout
    assert "REFUSED" in out and "jax_enable_x64" in out
    assert "X64 False" in out
