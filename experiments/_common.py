"""What every experiment script shares: its command line, x64, and where figures go."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

# The experiments need float64 (see elastoswim._validate); a script, unlike the library, owns its
# process and may switch it on, before JAX creates any array.
os.environ.setdefault("JAX_ENABLE_X64", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

import elastoswim as es  # noqa: E402


def parse_args(description: str) -> argparse.Namespace:
    """``--quick`` (coarse, for the test suite) and ``--out DIR`` (created if missing)."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--quick", action="store_true", help="coarse resolution, for the test suite")
    parser.add_argument("--out", type=Path, default=Path("out"), help="folder for the PNG files (default: out)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    return args


def save(fig, path: Path) -> None:
    fig.savefig(path, dpi=150, bbox_inches="tight")
    print(f"wrote {path}")


def mean_velocity_batch(method: str, eps, L, nu: float, config=None):
    """Ubar of the sinusoid ``sin(nu t)`` over paired arrays eps, L: one vmapped, jit-compiled call."""
    config = es.SwimmerConfig() if config is None else config
    fn = jax.vmap(lambda e, l: es.mean_velocity(es.SwimmerParams(e, l, es.Sinusoid(nu)), method, config))
    return np.asarray(fn(jnp.asarray(eps), jnp.asarray(L)))
