"""The ``elastoswim`` command line: ``ubar`` (the mean velocity and its gradient), ``sweep`` (Ubar over
a grid), ``optimise`` (forcing design) and ``reproduce`` (every experiment and the report).

Exit status 0 on success, 2 on bad arguments (with a one-line reason). ``--json`` prints machine-readable
output. The command starts its process in float64 (``JAX_ENABLE_X64=1``); it never changes jax.config.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import json
import os
import sys
import time
import traceback
import warnings
from pathlib import Path

# The methods of elastoswim.METHODS (not imported here: the parser must work before jax starts).
METHOD_CHOICES = ("closed", "quadrature", "stroke", "ode")
# elastoswim.params.SWIMMER_VARIANTS, likewise.
VARIANT_CHOICES = ("paper", "consistent", "calibrated")


def _model_arguments(parser, *, method=True) -> None:
    parser.add_argument(
        "--variant",
        choices=VARIANT_CHOICES,
        default="consistent",
        help="consistent: the corrected model (default); paper: as published, to reproduce the paper; "
        "calibrated: consistent with the powers of 1/L it does not derive fitted to the full solution",
    )
    parser.add_argument("--actuation", choices=("force", "length"), default="force")
    parser.add_argument(
        "--dynamics",
        choices=("quasi-static", "relaxing"),
        default="quasi-static",
        help="B's solid: its shape that of its instantaneous load (default), or relaxing towards it "
        "(needs variant consistent or calibrated)",
    )
    if method:
        parser.add_argument(
            "--method",
            choices=(*METHOD_CHOICES, "auto"),
            default="ode",
            help="how Ubar is computed; auto: the cheapest meeting --tol (default ode)",
        )
        parser.add_argument(
            "--tol", type=float, default=1e-3, help="relative tolerance of --method auto (default 1e-3)"
        )
    parser.add_argument("--json", action="store_true", help="machine-readable output")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="elastoswim", description="Elastic two-sphere swimmer in Stokes flow."
    )
    commands = parser.add_subparsers(dest="command", required=True)
    ubar = commands.add_parser(
        "ubar", help="mean swimming velocity (and gradients)", description="Print Ubar."
    )
    # The defaults run at nu eps = 0.05, where the quasi-static solid is within ~0.6 % (docs/physics.md 2.7).
    ubar.add_argument("--eps", type=float, default=0.05, help="viscous/elastic stress ratio (default 0.05)")
    ubar.add_argument(
        "--L", type=float, default=10.0, help="rest separation of the centres, in radii (default 10)"
    )
    ubar.add_argument("--nu", type=float, default=1.0, help="forcing frequency (default 1: nu eps = 0.05)")
    ubar.add_argument("--grad", action="store_true", help="also print dUbar/deps and dUbar/dL")
    _model_arguments(ubar)
    sweep = commands.add_parser(
        "sweep",
        help="Ubar over a grid of eps, L, nu",
        description="Ubar of the sinusoid over the outer product of --eps, --L and --nu "
        "(jit + vmap, sharded over the local devices, with a progress bar).",
    )
    # nu eps <= 0.06 by default: the quasi-static solid within ~1 %.
    sweep.add_argument("--eps", type=float, nargs="+", default=[0.01, 0.02, 0.03], help="values of eps")
    sweep.add_argument("--L", type=float, nargs="+", default=[10.0, 20.0, 40.0], help="values of L")
    sweep.add_argument("--nu", type=float, nargs="+", default=[1.0, 2.0], help="values of nu")
    sweep.add_argument(
        "--chunk-size",
        type=int,
        default=None,
        help="points per compiled call (default: a tenth of the grid, so the bar moves)",
    )
    sweep.add_argument("--quick", action="store_true", help="a 2 x 2 grid (for a smoke test)")
    _model_arguments(sweep)
    optimise = commands.add_parser(
        "optimise",
        help="design the forcing profile",
        description="Maximise Ubar (or the efficiency) over the Fourier coefficients of f(t) "
        "with |f| <= --f-max, starting from the sinusoid.",
    )
    optimise.add_argument("--eps", type=float, default=0.05)
    optimise.add_argument("--L", type=float, default=10.0)
    optimise.add_argument("--nu", type=float, default=1.0, help="base frequency (default 1: nu eps = 0.05)")
    optimise.add_argument("--harmonics", type=int, default=8, help="Fourier harmonics K (default 8)")
    optimise.add_argument("--objective", choices=("velocity", "efficiency"), default="velocity")
    optimise.add_argument("--odd-only", action="store_true", help="odd harmonics only (f(t + tau/2) = -f(t))")
    optimise.add_argument("--f-max", type=float, default=1.0, help="bound on max |f| (default 1)")
    optimise.add_argument("--steps", type=int, default=1000, help="optimiser steps (default 1000)")
    optimise.add_argument("--quick", action="store_true", help="100 steps")
    _model_arguments(optimise, method=False)
    reproduce = commands.add_parser(
        "reproduce",
        help="run every experiment and write the report",
        description="Run every experiment and write OUT/report.md.",
    )
    reproduce.add_argument(
        "--quick",
        action="store_true",
        help="coarse experiments: a smoke test of every figure (a few minutes on 2 cores)",
    )
    reproduce.add_argument("--out", type=Path, default=Path("out"), help="output folder (default out)")
    for command in (ubar, sweep, optimise, reproduce):
        command.add_argument("--quiet", action="store_true", help="print no warnings")
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """A warning as one line on stderr, ``warning: ...``: the reason, without the library's path or code."""
    print(f"warning: {message}", file=sys.stderr if file is None else file)


def _fail(command: str, error: Exception) -> int:
    """Exit status 2 with the library's reason (its errors carry it as their message)."""
    print(f"elastoswim {command}: error: {error}", file=sys.stderr)
    return 2


def _print(result: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(result))
    else:
        print(
            " ".join(f"{k} = {v:.10g}" if isinstance(v, float) else f"{k} = {v}" for k, v in result.items())
        )


def _method(args, params, config):
    """``(method, config, estimate)``: the chosen one for ``--method auto``, else as given."""
    import elastoswim as es

    if args.method != "auto":
        return args.method, config, None
    choice = es.choose_method(params, args.tol, config)
    return choice.method, choice.config, choice.estimate


def _ubar(args) -> int:
    import elastoswim as es

    try:
        params = es.SwimmerParams(args.eps, args.L, es.Sinusoid(args.nu))
        config = es.SwimmerConfig(variant=args.variant, actuation=args.actuation, dynamics=args.dynamics)
        method, config, estimate = _method(args, params, config)
        if args.grad:
            value, grad = es.mean_velocity_grad(params, method, config, wrt=("eps", "L"))
            result = {"ubar": float(value), "dubar_deps": float(grad["eps"]), "dubar_dL": float(grad["L"])}
        else:
            result = {"ubar": float(es.mean_velocity(params, method, config))}
    except (ValueError, TypeError) as error:  # a library check on the values: report it as a bad argument
        return _fail("ubar", error)
    result.update(
        eps=args.eps, L=args.L, nu=args.nu, method=method, variant=args.variant, dynamics=args.dynamics
    )
    if estimate is not None:
        result.update(order=config.order, estimated_error=estimate)
    _print(result, args.json)
    return 0


def _sweep(args) -> int:
    import numpy as np

    import elastoswim as es

    axes = {"eps": args.eps, "L": args.L, "forcing.nu": args.nu}
    if args.quick:
        axes = {name: values[:2] for name, values in axes.items()}
    try:
        params = es.SwimmerParams(max(axes["eps"]), min(axes["L"]), es.Sinusoid(min(axes["forcing.nu"])))
        config = es.SwimmerConfig(variant=args.variant, actuation=args.actuation, dynamics=args.dynamics)
        size = len(axes["eps"]) * len(axes["L"]) * len(axes["forcing.nu"])
        chunk = args.chunk_size if args.chunk_size is not None else max(-(-size // 10), 1)
        options = dict(chunk_size=chunk, progress=not args.json)
        estimate = None
        if args.method == "auto":  # one choice meeting --tol at every corner of the grid
            ubar, choice = es.sweep_mean_velocity(params, axes, args.tol, config, **options)
            method, config, estimate = choice.method, choice.config, choice.estimate
        else:
            method = args.method
            ubar = es.sweep(lambda p: es.mean_velocity(p, method, config), params, axes, **options)
    except (ValueError, TypeError) as error:
        return _fail("sweep", error)
    result = {
        "method": method,
        "variant": args.variant,
        "eps": axes["eps"],
        "L": axes["L"],
        "nu": axes["forcing.nu"],
        "ubar": np.asarray(ubar).tolist(),
    }
    if estimate is not None:
        result.update(order=config.order, estimated_error=estimate)
    if args.json:
        print(json.dumps(result))
        return 0
    print(
        f"Ubar ({method}, variant {args.variant}); rows: (eps, nu), columns: L = "
        + " ".join(f"{L:g}" for L in axes["L"])
    )
    for i, eps in enumerate(axes["eps"]):
        for k, nu in enumerate(axes["forcing.nu"]):
            values = " ".join(f"{float(ubar[i, j, k]):.6e}" for j in range(len(axes["L"])))
            print(f"eps = {eps:g}, nu = {nu:g}: {values}")
    return 0


def _optimise(args) -> int:
    import numpy as np

    import elastoswim as es

    steps = 100 if args.quick else args.steps
    try:
        if args.harmonics < 1:
            raise ValueError("--harmonics must be >= 1")
        params = es.SwimmerParams(args.eps, args.L, es.Fourier.from_sinusoid(args.nu, args.harmonics))
        config = es.SwimmerConfig(variant=args.variant, actuation=args.actuation, dynamics=args.dynamics)
        result = es.optimise_forcing(
            params,
            args.objective,
            config=config,
            constraints=es.Constraints(f_max=args.f_max),
            steps=steps,
            odd_harmonics_only=args.odd_only,
            progress=not args.json,
        )
        with warnings.catch_warnings():  # the comparison with the sinusoid is ours, not the user's call
            warnings.simplefilter("ignore", es.DriftWarning)
            best = float(es.mean_velocity(result.params, "closed", result.config))
            sinusoid = float(
                es.mean_velocity(
                    es.SwimmerParams(args.eps, args.L, es.Sinusoid(args.nu, args.f_max)),
                    "closed",
                    result.config,
                )
            )
    except (ValueError, TypeError) as error:
        return _fail("optimise", error)
    output = {
        "objective": args.objective,
        "variant": args.variant,
        "actuation": result.config.actuation,
        "steps": steps,
        "converged": bool(result.converged),
        "ubar": best,
        "ubar_sinusoid": sinusoid,
        "ratio_to_sinusoid": best / sinusoid if sinusoid else None,
        "final_objective": float(result.history["objective"][-1]),
        "cos": np.asarray(result.params.forcing.cos).tolist(),
        "sin": np.asarray(result.params.forcing.sin).tolist(),
    }
    if args.json:
        print(json.dumps(output))
    else:
        ratio = output["ratio_to_sinusoid"]
        versus = (
            f" ({ratio:.4g} x the sinusoid)" if ratio is not None else " (the sinusoid does not swim here)"
        )
        print(
            f"Ubar = {best:.6e}{versus} under {output['actuation']} actuation, converged: {output['converged']}"
        )
        print("cos:", " ".join(f"{c:+.4f}" for c in output["cos"]))
        print("sin:", " ".join(f"{c:+.4f}" for c in output["sin"]))
    return 0


def _reproduce(args) -> int:
    from ._progress import Progress
    from .figures import FIGURES
    from .report import write_report

    if importlib.util.find_spec("matplotlib") is None:
        print(
            "elastoswim reproduce: error: the figures need matplotlib: pip install 'elastoswim[plot]'",
            file=sys.stderr,
        )
        return 2
    import matplotlib

    matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
    import matplotlib.pyplot as plt

    out = args.out
    if out.exists() and not out.is_dir():
        print(f"elastoswim reproduce: error: --out {out} exists and is not a folder", file=sys.stderr)
        return 2
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        print(f"elastoswim reproduce: error: cannot create --out {out}: {error.strerror}", file=sys.stderr)
        return 2
    timings = {}
    os.environ.setdefault("MPLBACKEND", "Agg")  # before matplotlib loads: no display needed
    with Progress(len(FIGURES), label="reproduce", unit="figures") as bar:
        for i, name in enumerate(FIGURES, 1):
            print(f"[{i}/{len(FIGURES)}] {name} ...", flush=True)
            begin = time.perf_counter()
            # In this process, one figure after another: the start-up and the compiled programs they share
            # are paid once (11 processes spent ~40 s starting alone). The figures' own warnings are theirs.
            try:
                with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
                    warnings.simplefilter("ignore")
                    importlib.import_module(f"elastoswim.figures.{name}").main(
                        ["--out", str(out), *(["--quick"] if args.quick else [])]
                    )
            except Exception:
                bar.close()
                print(
                    f"elastoswim reproduce: figure {name!r} failed:\n{traceback.format_exc()[-2000:]}",
                    file=sys.stderr,
                )
                return 1
            finally:
                plt.close("all")
            timings[name] = time.perf_counter() - begin
            if not (out / f"{name}.png").exists():
                bar.close()
                print(f"elastoswim reproduce: figure {name!r} wrote no {name}.png", file=sys.stderr)
                return 1
            bar.update(i)
    sources = {name: Path(importlib.util.find_spec(f"elastoswim.figures.{name}").origin) for name in FIGURES}
    report = write_report(out, timings, args.quick, sources)
    print(f"wrote {report}")
    return 0


def main(argv=None) -> int:
    """The console entry point (``elastoswim`` and ``python -m elastoswim``)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    args = _parser().parse_args(argv)
    from ._validate import restart_in_float64

    restart_in_float64([sys.executable, "-m", "elastoswim", *argv])
    warnings.showwarning = _show_warning
    if args.quiet:
        warnings.simplefilter("ignore")
    return {"ubar": _ubar, "sweep": _sweep, "optimise": _optimise, "reproduce": _reproduce}[args.command](
        args
    )


if __name__ == "__main__":
    sys.exit(main())
