"""The swimmer at finite frequency: Ubar over its quasi-static value against nu eps, and B's derived relaxation.

Left: the relaxing model (``SwimmerConfig(dynamics="relaxing")``, method "quadrature" at fixed L) over the
quasi-static one (points, consistent, L = 10); dashed: the derived leading-order response
``G(nu eps) = 1/(1 + (3/2 nu eps)^2)`` (docs/physics.md section 2.7); dotted: the quasi-static model without
the sliding surface over the one with it (the sliding term leaves Ubar at fixed L unchanged). Right: each
model's ratio over G, minus 1, for L = 4, 6, 10 and variants consistent and calibrated. The
forcing is ``a sin(nu t)`` with ``a = min(1, nu/4)``, so the stroke stays within 1 while nu eps spans
0.01-10 at eps = 0.02.
"""

from __future__ import annotations

import jax.numpy as jnp
import matplotlib.pyplot as plt
import numpy as np

import elastoswim as es
from elastoswim.relaxation import shape_gain

from ._common import parse_args, run_as_program, save

EPS = 0.02
SEPARATIONS = {4.0: "C3", 6.0: "C1", 10.0: "C0"}
VARIANTS = {"consistent": "-", "calibrated": "-."}


def ratios(nu_eps, L, config, over):
    """Ubar of ``config`` over Ubar of ``over`` at each nu eps (one sweep each)."""
    nu = np.asarray(nu_eps) / EPS
    batch = es.SwimmerParams(
        jnp.full(nu.shape, EPS), jnp.full(nu.shape, L), es.Sinusoid(jnp.asarray(nu), jnp.minimum(1.0, nu / 4))
    )
    values = [
        np.asarray(es.sweep(lambda p, c=c: es.mean_velocity(p, "quadrature", c), batch))
        for c in (config, over)
    ]
    return values[0] / values[1]


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    nu_eps = np.geomspace(0.01, 10.0, 6 if args.quick else 25)
    gain = shape_gain(nu_eps)
    fig, (ax, deviation) = plt.subplots(1, 2, figsize=(12, 4.6))
    for variant, style in VARIANTS.items():
        relaxing = es.SwimmerConfig(variant=variant, dynamics="relaxing")
        quasi_static = relaxing.replace(dynamics="quasi-static")
        for L, colour in SEPARATIONS.items():
            ratio = ratios(nu_eps, L, relaxing, quasi_static)
            label = f"relaxing, {variant}, L = {L:g}"
            if (variant, L) == ("consistent", 10.0):  # the others lie on it to the eye: see the right panel
                ax.semilogx(nu_eps, ratio, "o", color=colour, ms=4, label=label)
            deviation.semilogx(nu_eps, ratio / gain - 1, style, color=colour, marker=".", label=label)
    consistent = es.SwimmerConfig(variant="consistent")
    ax.semilogx(
        nu_eps,
        ratios(nu_eps, 10.0, consistent.replace(sliding=False), consistent),
        ":",
        color="0.4",
        label="quasi-static without sliding over with it, L = 10",
    )
    fine = np.geomspace(0.01, 10.0, 200)
    ax.semilogx(
        fine, shape_gain(fine), "--", color="k", label=r"derived $G = 1/(1 + (\frac{3}{2}\nu\epsilon)^2)$"
    )
    ax.set_ylabel(r"$\bar U$ / quasi-static $\bar U$")
    ax.set_title(rf"B's shape relaxes: $\epsilon = {EPS}$, fixed $L$")
    deviation.set_ylabel(r"($\bar U$ / quasi-static $\bar U$) / $G$ $-$ 1")
    deviation.set_title("beyond the leading order: higher powers of 1/L and eps stay quasi-static")
    for axis in (ax, deviation):
        axis.set_xlabel(r"$\nu\epsilon$")
        axis.legend(fontsize=7)
    save(fig, args.out / "frequency.png")


if __name__ == "__main__":
    run_as_program(main)
