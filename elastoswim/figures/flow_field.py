"""Flow around the translating elastic sphere (variant "paper", eps = 0.3, f = 1), lab frame.

Left: streamlines of the full velocity ``v = v0 + eps^2 v2 + eps^3 v3``, coloured by speed. Right: the
fore-aft asymmetry ``|v(x) + M v(M x)|`` (M mirrors z): a body moving along e_z with a fore-aft symmetric
shape has ``v(M x) = -M v(x)``, as the rigid flow v0 and the P2-shape flow v2 do, so only the odd
order v3 (the egg shape's P1/P3 part) survives.
"""

from __future__ import annotations

import jax.numpy as jnp
import matplotlib.pyplot as plt
import numpy as np

import elastoswim as es

from ._common import parse_args, run_as_program, save

EPS, FORCE, EXTENT = 0.3, 1.0, 3.0
MIRROR = jnp.array([1.0, 1.0, -1.0])


def velocity_on_grid(xs, zs, variant="paper"):
    """v and its fore-aft asymmetry on the (x, z) plane, zs symmetric about 0; NaN inside the body."""
    X, Z = jnp.meshgrid(xs, zs)
    points = jnp.stack([X, jnp.zeros_like(X), Z], axis=-1)
    r = jnp.linalg.norm(points, axis=-1)
    body = es.surface_radius(jnp.arctan2(X, Z), FORCE, EPS, variant=variant)
    outside = r >= jnp.maximum(body, 1.0)
    safe = jnp.where(outside[..., None], points, jnp.array([0.0, 0.0, 2.0 * EXTENT]))
    v = es.fluid_velocity(safe, FORCE, EPS, variant=variant)
    mirrored = MIRROR * es.fluid_velocity(MIRROR * safe, FORCE, EPS, variant=variant)
    outside = outside & outside[::-1]  # zs is symmetric: row -k is the mirror image of row k
    mask = np.where(np.asarray(outside), 1.0, np.nan)[..., None]
    return X, Z, np.asarray(v) * mask, np.asarray(v + mirrored) * mask


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    n = 81 if args.quick else 301
    grid = jnp.linspace(-EXTENT, EXTENT, n)
    X, Z, v, asymmetry = velocity_on_grid(grid, grid)
    theta = jnp.linspace(0.0, 2.0 * jnp.pi, 361)
    r_s = es.surface_radius(theta, FORCE, EPS)

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.6), sharey=True)
    speed = np.linalg.norm(v, axis=-1)
    axes[0].streamplot(
        np.asarray(X),
        np.asarray(Z),
        v[..., 0],
        v[..., 2],
        color=speed,
        cmap="viridis",
        density=1.2 if args.quick else 2.0,
        linewidth=0.8,
    )
    axes[0].set_title(rf"lab-frame flow, $\epsilon = {EPS}$, $f = {FORCE:g}$")
    level = np.linalg.norm(asymmetry, axis=-1)
    image = axes[1].pcolormesh(
        np.asarray(X),
        np.asarray(Z),
        np.log10(level + 1e-30),
        cmap="magma",
        vmin=np.nanmax(np.log10(level)) - 3,
        shading="auto",
    )
    fig.colorbar(image, ax=axes[1], label=r"$\log_{10} |v(x) + M v(Mx)|$")
    axes[1].set_title(r"fore-aft asymmetry (the $\epsilon^3 v^{(3)}$ flow)")
    for ax in axes:
        ax.fill(r_s * jnp.sin(theta), r_s * jnp.cos(theta), color="0.8", ec="k", lw=1)
        ax.set_aspect("equal")
        ax.set_xlabel("$x / R_0$")
    axes[0].set_ylabel("$z / R_0$ (force along $+z$)")
    save(fig, args.out / "flow_field.png")


if __name__ == "__main__":
    run_as_program(main)
