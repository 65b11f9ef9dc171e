"""The deformed elastic sphere at eps = 0.45, f = 1 (the paper's figure 1): paper and consistent shapes.

Variant "paper" is the published ``s^(2) = -(31/304) f^2 (1 + 3 cos 2theta)``, ``s^(3) = -(2777/1824) f^3 C^3``;
variant "consistent" is ``s^(2) = -(37/76) f^2 P2``, ``s^(3) = -(1213/50160) f^3 P3`` (centroid gauge, docs/physics.md section 1.3).
"""

from __future__ import annotations

import jax.numpy as jnp
import matplotlib.pyplot as plt

import elastoswim as es

from ._common import parse_args, run_as_program, save

EPS, FORCE = 0.45, 1.0
STYLES = {"paper": dict(color="C3", ls="-"), "consistent": dict(color="C0", ls="--")}


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    theta = jnp.linspace(0.0, 2.0 * jnp.pi, 181 if args.quick else 721)
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(jnp.sin(theta), jnp.cos(theta), color="0.6", lw=1, ls=":", label="reference sphere")
    for variant, style in STYLES.items():
        r = es.surface_radius(theta, FORCE, EPS, variant=variant)
        aspect = float(es.aspect_ratio(FORCE, EPS, variant=variant))
        ax.plot(
            r * jnp.sin(theta), r * jnp.cos(theta), lw=2, label=f"{variant} (aspect {aspect:.3f})", **style
        )
    ax.annotate("", xy=(0, 1.45), xytext=(0, 1.12), arrowprops=dict(arrowstyle="->", lw=1.5))
    ax.text(0.05, 1.3, "force, $e_z$")
    ax.set_aspect("equal")
    ax.set_xlim(-1.3, 1.3)
    ax.set_ylim(-1.3, 1.55)
    ax.set_xlabel("$x / R_0$")
    ax.set_ylabel("$z / R_0$")
    ax.set_title(rf"deformed sphere, $\epsilon = {EPS}$, $f = {FORCE:g}$, to $O(\epsilon^3)$")
    ax.legend(loc="upper left", fontsize=7, frameon=False)
    save(fig, args.out / "deformed_shape.png")


if __name__ == "__main__":
    run_as_program(main)
