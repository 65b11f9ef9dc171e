"""Differential operators by autodiff, for checking fields against their governing equations."""

import jax
import jax.numpy as jnp
import numpy as np

from elastoswim.faxen import laplacian


def gradient_tensor(u, x):
    """``G[i, j] = d u_i / d x_j`` at x (shape (3,))."""
    return jax.jacfwd(u)(x)


def divergence(u, x):
    return jnp.trace(gradient_tensor(u, x))


def tensor_divergence(t, x):
    """``(div T)_i = d T_ij / d x_j`` for a tensor field ``t: (3,) -> (3, 3)``."""
    return jnp.einsum("ijj->i", jax.jacfwd(t)(x))


def gradient(p, x):
    return jax.grad(p)(x)


vector_laplacian = laplacian


def taylor(fun, n):
    """The coefficient of eps^n of ``fun(eps)`` at eps = 0 (exact for polynomials), by autodiff."""
    g = fun
    for _ in range(n):
        g = jax.jacfwd(g)
    return lambda: g(0.0) / float(np.prod(np.arange(1, n + 1)))


def spherical_basis(x):
    """(e_r, e_theta) at a point off the axis."""
    r = jnp.linalg.norm(x)
    e_r = x / r
    cos = x[2] / r
    sin = jnp.sqrt(1 - cos**2)
    e_th = (cos * e_r - jnp.array([0.0, 0.0, 1.0])) / sin
    return e_r, e_th


def random_points(rng, count, r_min, r_max):
    """Random points with radii uniform in [r_min, r_max], directions uniform, off the axis."""
    direction = rng.normal(size=(count, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    return direction * rng.uniform(r_min, r_max, size=(count, 1))


def sphere_point(theta, phi=0.3):
    return jnp.array([jnp.sin(theta) * jnp.cos(phi), jnp.sin(theta) * jnp.sin(phi), jnp.cos(theta)])


def fitted_slope(xs, ys):
    """Slope of log|y| against log x (least squares)."""
    return np.polyfit(np.log(np.asarray(xs)), np.log(np.abs(np.asarray(ys))), 1)[0]


def on_points(fun, points):
    """``fun`` at each point of ``points`` (shape (N, 3)), compiled once."""
    return jax.jit(jax.vmap(fun))(points)


def cofactor(F):
    """``cof F = det(F) F^-T`` of a 3x3 matrix, as cross products of its columns (polynomial in F)."""
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    return jnp.stack([jnp.cross(b, c), jnp.cross(c, a), jnp.cross(a, b)], axis=1)
