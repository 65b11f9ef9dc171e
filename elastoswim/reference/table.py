"""The stored full-order table: coupled solves over separations and loads, with their error bars.

``python -m elastoswim.reference.table [--quick] [--out PATH]`` (``make reference``) solves, for every L of
``SEPARATIONS``, the pair at ``f = +-1`` and ``eps = s`` for every ``s`` of ``LOADS`` (and the rigid pair,
s = 0) on one fine base mesh; the exact scaling ``U = f Uhat(eps f, L)`` turns these into ``Uhat_A(s, L)``
and ``Uhat_B(s, L)`` for ``s`` in ``[-s_max, s_max]``, i.e. every (eps, f) with ``eps |f| <= s_max``. The
same solves at a coarser mesh, and at the coarser mesh with twice the outer radius, give each entry's
discretisation and truncation error (at ``ERROR_LOADS``). The table is a JSON file beside this module
(``DEFAULT_PATH``), read by the package without scikit-fem (``elastoswim.reference_data``).
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

from ._checks import ConvergenceError
from .pair import PairModel, default_r_out

SEPARATIONS = (20.0, 14.0, 10.0, 8.0, 6.0, 5.0, 4.0, 3.0, 2.5)  # far first: they converge fastest
# Loads s = eps |f|: up to 0.28, where the fixed point still converges in ~25 iterations (it contracts
# like 2.3 s); the swimming table's eps = 0.3 is the fit's slight extrapolation, said so where used.
LOADS = (0.04, 0.08, 0.12, 0.16, 0.2, 0.24, 0.28)
ERROR_LOADS = (0.08, 0.2)
FINE, COARSE = 0.05, 0.1
DEFAULT_PATH = Path(__file__).with_name("table.json")


def _record(solution) -> dict:
    return dict(
        U_A=solution.U_A,
        U_B=solution.U_B,
        shape=[float(a) for a in solution.shape],
        iterations=solution.iterations,
        seconds=solution.seconds,
        fixed_point=solution.residuals.fixed_point[-1],
        newton=solution.residuals.newton,
        gauge=solution.residuals.gauge,
        volume_change=solution.volume_change,
    )


def _solves(model: PairModel, loads) -> dict:
    """``{"0": rigid, "s": {"+": ..., "-": ...}}``: solves at eps = s, f = +-1 (eps = 0: the rigid pair), in
    increasing s until one does not converge (near contact the fixed point contracts more slowly: at
    L = 2.5 it fails from s ~ 0.2); that load is recorded as ``{"failed": reason}`` and the larger skipped."""
    rigid = model.solve(0.0, 1.0)
    out = {"0": _record(rigid), "dofs": list(rigid.dofs)}
    for s in sorted(loads):
        try:
            out[repr(float(s))] = {"+": _record(model.solve(s, 1.0)), "-": _record(model.solve(s, -1.0))}
        except ConvergenceError as error:
            out[repr(float(s))] = {"failed": str(error)}
            break
    return out


def build(
    separations=SEPARATIONS,
    loads=LOADS,
    error_loads=ERROR_LOADS,
    fine=FINE,
    coarse=COARSE,
    progress=print,
    path: Path | None = None,
    resume: bool = False,
) -> dict:
    """Every solve of the table (module docstring), with the meshes' sizes and the wall time; written to
    ``path`` after each separation (a long run that stops keeps what it has done). With ``resume``, the
    separations already in ``path`` (solved with the same loads) are kept and not solved again."""
    start = time.perf_counter()
    entries = []
    if resume and path is not None and path.exists():
        done = json.loads(path.read_text())
        if done["loads"] != [float(s) for s in loads] or done["error_loads"] != [
            float(s) for s in error_loads
        ]:
            raise ValueError(f"{path} was solved with other loads; rerun without --resume")
        entries = [entry for entry in done["entries"] if entry["resolution"] == fine]
        start -= done["seconds"]
        separations = [L for L in separations if float(L) not in {entry["L"] for entry in entries}]

    def table():
        return dict(
            description="elastoswim full-order reference: coupled FEM solves (elastoswim/reference/table.py)",
            loads=[float(s) for s in loads],
            error_loads=[float(s) for s in error_loads],
            entries=entries,
            seconds=time.perf_counter() - start,
            machine=f"{platform.machine()}, Python {platform.python_version()}",
        )

    for L in separations:
        begin = time.perf_counter()
        model = PairModel(L, resolution=fine)
        entry = dict(L=float(L), resolution=fine, r_out=default_r_out(L), solves=_solves(model, loads))
        entry["dofs"] = entry["solves"].pop("dofs")
        errors = {}
        for name, options in (
            ("coarse", dict(resolution=coarse)),
            ("coarse_far", dict(resolution=coarse, r_out=2 * default_r_out(L))),
        ):
            solves = _solves(PairModel(L, **options), error_loads)
            errors[name] = dict(options, dofs=solves.pop("dofs"), solves=solves)
        entry["errors"] = errors
        entry["seconds"] = time.perf_counter() - begin
        entries.append(entry)
        progress(
            f"L = {L:g}: {entry['seconds']:.0f} s ({entry['dofs'][0]} fluid + {entry['dofs'][1]} solid dofs)"
        )
        if path is not None:
            path.write_text(json.dumps(table(), indent=1))
    return table()


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description="Regenerate the stored full-order table.")
    parser.add_argument("--out", type=Path, default=DEFAULT_PATH)
    parser.add_argument("--quick", action="store_true", help="two separations, coarse meshes (a smoke test)")
    parser.add_argument("--resume", action="store_true", help="keep the separations already in --out")
    args = parser.parse_args(argv)
    if args.quick:
        table = build(
            separations=(4.0, 10.0),
            loads=(0.05, 0.1),
            error_loads=(0.1,),
            fine=0.2,
            coarse=0.4,
            path=args.out,
            resume=args.resume,
        )
    else:
        table = build(path=args.out, resume=args.resume)
    print(f"wrote {args.out} in {table['seconds']:.0f} s")


if __name__ == "__main__":
    main()
