"""What every figure shares: its command line, float64, and where figures go.

Each figure module has ``main(argv)``; run it as a program (``python -m elastoswim.figures.<name>``, the
scripts in ``experiments/``, or ``elastoswim reproduce``). A program starts in float64 (``run_as_program``
re-starts it with ``JAX_ENABLE_X64=1``); ``main`` called from a library session requires x64 and changes
nothing. jax.config is never changed.
"""

from __future__ import annotations

import argparse
import os
import sys
from functools import cache
from pathlib import Path

import jax.numpy as jnp
import numpy as np

import elastoswim as es
from elastoswim._validate import require_float64, restart_in_float64


def run_as_program(main) -> None:
    """``main()`` in a process of its own, started in float64 (re-started with ``JAX_ENABLE_X64=1`` if it
    was not: the environment carries it to the processes it spawns) and with a non-interactive
    matplotlib backend."""
    restart_in_float64(
        [sys.executable, *sys.orig_argv[1:]], {"MPLBACKEND": os.environ.get("MPLBACKEND", "Agg")}
    )
    os.environ.setdefault("MPLBACKEND", "Agg")
    main()


def parse_args(description: str, argv=None) -> argparse.Namespace:
    """``--quick`` (coarse, for the test suite) and ``--out DIR`` (created if missing)."""
    require_float64(where="figures")
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--quick", action="store_true", help="coarse resolution, for the test suite")
    parser.add_argument(
        "--out", type=Path, default=Path("out"), help="folder for the PNG files (default: out)"
    )
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    return args


# Labels of a log L axis over the full-order table's separations (2.5 to 20) and a little beyond.
L_TICKS = (2.5, 5, 10, 20, 40)


def label_log_axis(axis, ticks=L_TICKS) -> None:
    """Label a log axis at ``ticks`` alone (call after ``set_xscale("log")``): over less than a decade
    matplotlib also labels the minor ticks, and their labels print over each other."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter  # here: workers never draw

    axis.set_major_locator(FixedLocator(ticks))
    axis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
    axis.set_minor_formatter(NullFormatter())


def save(fig, path: Path) -> None:
    fig.savefig(path, dpi=150, bbox_inches="tight")
    print(f"wrote {path}")


@cache
def _ubar(method: str, config):
    """One function per (method, config), so each sweep program compiles once per process."""
    return lambda p: es.mean_velocity(p, method, config)


def mean_velocity_batch(method: str, eps, L, nu, config=None):
    """Ubar of the sinusoid ``sin(nu t)`` over paired arrays eps, L, nu (nu may be a scalar): one sweep (the paper's model unless ``config``)."""
    config = es.SwimmerConfig(variant="paper") if config is None else config
    eps, L, nu = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (eps, L, nu)))
    batch = es.SwimmerParams(
        jnp.asarray(eps), jnp.asarray(L), es.Sinusoid(jnp.asarray(nu), jnp.ones(nu.shape))
    )
    return np.asarray(es.sweep(_ubar(method, config), batch))
