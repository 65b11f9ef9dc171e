"""Accuracy against cost of every way to Ubar (closed, quadrature, stroke, each ODE solver): a Pareto plot.

Sinusoid forcing, eps = 0.1, nu = 10, L = 10 (full mode also L = 20), variants "paper" and "consistent".
x: wall time of one jitted, warm evaluation of ``mean_velocity`` (each configuration compiled and run once
first, so compile time is not counted; then the median over batches of a loop of calls, the batches of all
configurations interleaved in rounds so that a burst of load elsewhere hits them alike). y: relative error
``|U/U_ref - 1|`` against the full model's ODE with dopri8 at rtol 1e-13, atol 1e-16 (its convergence
check, rtol 1e-12, is the grey band). Filled markers: total error; hollow: numerical error, against the
method's own converged limit (quadrature and stroke: N = 256; closed form: exact). Dashed lines: model
errors, the converged limit of each cheaper model against the reference (far field + small stroke: closed;
small stroke: quadrature at fixed L; stroke to first order: the quadrature along L(t); truncation in eps:
order 1, 2, full mode). Step line: the Pareto front of
the total error. Also writes accuracy_cost.json (every measured point). The two variants compile in two
processes (two cores) and are timed in alternating rounds, one process at a time. ``--quick`` (a smoke
test): one point per method, the ODE only by dopri8 (the reference's check) and constant-step heun, L = 10,
fewer batches.
"""

from __future__ import annotations

import json
import multiprocessing
import statistics
import time
import traceback
from dataclasses import dataclass

import jax
import numpy as np

import elastoswim as es

from ._common import parse_args, run_as_program, save

EPS, NU = 0.1, 10.0
VARIANTS = ("paper", "consistent")
FLOOR = 1e-16  # errors below (exact zeros) are drawn here
REFERENCE = dict(solver="dopri8", rtol=1e-13, atol=1e-16)
CHECK = dict(solver="dopri8", rtol=1e-12, atol=1e-15)  # also a point of the dopri8 family
QUADRATURE_LIMIT = 256
ROUNDS = {True: 3, False: 7}  # timing rounds (batches per configuration), by --quick
STYLE = {  # family: (colour, marker, line style, legend label)
    "closed": ("C3", "*", "none", "closed form (far field, small stroke)"),
    "quadrature": ("C0", "s", ":", "quadrature, N points (full fields, fixed L)"),
    "stroke": ("C9", "<", ":", "stroke: quadrature along L(t), N points"),
    "tsit5": ("C1", "o", "-", "ODE tsit5, adaptive (rtol)"),
    "dopri5": ("C2", "^", "-", "ODE dopri5, adaptive (rtol)"),
    "dopri8": ("C4", "D", "-", "ODE dopri8, adaptive (rtol)"),
    "heun": ("C5", "v", "-", "ODE heun, adaptive (loose rtol)"),
    "kvaerno5": ("C6", "p", "-", "ODE kvaerno5 (implicit), adaptive (rtol)"),
    "tsit5 constant": ("C1", "P", "--", "ODE tsit5, constant steps per cycle"),
    "dopri8 constant": ("C4", "X", "--", "ODE dopri8, constant steps per cycle"),
    "heun constant": ("C5", "h", "--", "ODE heun, constant steps per cycle"),
}


@dataclass(frozen=True)
class Job:
    family: str  # a STYLE key, or "reference" / "quadrature limit" / "stroke limit" / "order 1" / "order 2"
    setting: str
    method: str
    config: es.SwimmerConfig


def plan(variant: str, quick: bool) -> list[Job]:
    """Every configuration of one variant (each compiles once)."""
    base = es.SwimmerConfig(variant=variant)
    jobs = [
        Job("reference", "dopri8 rtol 1e-13", "ode", base.replace(**REFERENCE)),
        Job("closed", "exact", "closed", base),
    ]
    points = {
        "quadrature": (5,) if quick else (5, 6, 8, 64),
        "stroke": (8,) if quick else (5, 6, 8, 16, 64),
    }
    for method, ns in points.items():
        jobs.append(
            Job(
                f"{method} limit",
                f"N={QUADRATURE_LIMIT}",
                method,
                base.replace(quadrature_points=QUADRATURE_LIMIT),
            )
        )
        jobs += [Job(method, f"N={n}", method, base.replace(quadrature_points=n)) for n in ns]
    # --quick: each ODE compile costs seconds, so only the check (dopri8 rtol 1e-12, which analyse needs).
    adaptive = (
        {"dopri8": (1e-12,)}
        if quick
        else {
            "tsit5": (1e-4, 1e-6, 1e-8, 1e-10, 1e-12),
            "dopri5": (1e-4, 1e-6, 1e-8, 1e-10),
            "dopri8": (1e-6, 1e-8, 1e-9, 1e-10, 1e-12),
            "heun": (1e-3, 1e-4),
            "kvaerno5": (1e-5, 1e-8),
        }
    )
    for solver, rtols in adaptive.items():
        jobs += [
            Job(solver, f"rtol {rtol:.0e}", "ode", base.replace(solver=solver, rtol=rtol, atol=rtol * 1e-3))
            for rtol in rtols
        ]
    constant = (
        {"heun": (128,)}
        if quick
        else {"tsit5": (8, 16, 32, 64), "dopri8": (4, 8, 16), "heun": (64, 256, 1024)}
    )
    for solver, steps in constant.items():
        jobs += [
            Job(
                f"{solver} constant",
                f"{n} steps",
                "ode",
                base.replace(solver=solver, step="constant", steps_per_cycle=n),
            )
            for n in steps
        ]
    for order in () if quick else (1, 2):  # the truncated model's converged limit (full mode only)
        jobs.append(Job(f"order {order}", "dopri8 rtol 1e-12", "ode", base.replace(order=order, **CHECK)))
    return jobs


def repeats_for(fn, params, target_s: float) -> int:
    """Calls per timed batch, about ``target_s`` of work: loops of 1, 2, 4, ... warm calls until one lasts
    target_s / 4."""
    jax.block_until_ready(fn(params))
    calls = 1
    while (elapsed := 1e-3 * calls * batch_ms(fn, params, calls)) < target_s / 4 and calls < 20_000:
        calls *= 2
    return int(np.clip(calls * target_s / elapsed, 1, 20_000))


def batch_ms(fn, params, repeats: int) -> float:
    """Mean wall time (ms) of one call, over a loop of ``repeats`` calls and one block_until_ready."""
    start = time.perf_counter()
    for _ in range(repeats):
        out = fn(params)
    jax.block_until_ready(out)
    return 1e3 * (time.perf_counter() - start) / repeats


class Variant:
    """One variant's jobs: ``compile`` (compiles and evaluates each: the warm-up), then timing ``round``s
    (one batch of every job and L each, so that a burst of load elsewhere hits all alike), then ``rows``."""

    def __init__(self, variant: str, quick: bool):
        self.variant, self.quick = variant, quick
        self.target = 0.003 if quick else 0.005  # seconds per batch
        self.lengths = (10.0,) if quick else (10.0, 20.0)
        self.params = {L: es.SwimmerParams(EPS, L, es.Sinusoid(NU)) for L in self.lengths}
        self.jobs = plan(variant, quick)
        self.samples: dict = {}

    def compile(self) -> Variant:
        self.fns, self.ubar, self.compile_s = [], [], []
        for job in self.jobs:
            fn = jax.jit(lambda p, job=job: es.mean_velocity(p, job.method, job.config))
            start = time.perf_counter()
            self.ubar.append({L: float(fn(p)) for L, p in self.params.items()})  # compiles on the first
            self.compile_s.append(time.perf_counter() - start)
            self.fns.append(fn)
        self.repeats = {
            (i, L): repeats_for(fn, p, self.target)
            for i, fn in enumerate(self.fns)
            for L, p in self.params.items()
        }
        return self

    def round(self) -> None:
        for (i, L), repeats in self.repeats.items():
            self.samples.setdefault((i, L), []).append(batch_ms(self.fns[i], self.params[L], repeats))

    def rows(self) -> list[dict]:
        return [
            dict(
                variant=self.variant,
                L=L,
                family=job.family,
                setting=job.setting,
                method=job.method,
                ubar=self.ubar[i][L],
                compile_s=self.compile_s[i],
                repeats=self.repeats[(i, L)],
                ms=statistics.median(self.samples[(i, L)]),
                ms_batches=self.samples[(i, L)],
            )
            for i, job in enumerate(self.jobs)
            for L in self.lengths
        ]


def _worker(variant: str, quick: bool, conn) -> None:
    """The second process: compile, say so, then one timing round per "round" (the parent waits meanwhile)."""
    try:
        work = Variant(variant, quick).compile()
        conn.send(("compiled", None))
        while conn.recv() == "round":
            work.round()
            conn.send(("done", None))
        conn.send(("rows", work.rows()))
    except Exception:
        conn.send(("error", traceback.format_exc()))


def _expect(conn, tag):
    got, payload = conn.recv()
    if got == "error":
        raise RuntimeError(f"worker process failed:\n{payload}")
    assert got == tag, got
    return payload


def measure(quick: bool) -> tuple[list[dict], float]:
    """Both variants, compiled in parallel (this process and one spawned), then timed in alternating rounds,
    one process at a time; and the time of a trivial jitted function of the same parameters."""
    context = multiprocessing.get_context("spawn")
    conn, child_conn = context.Pipe()
    child = context.Process(target=_worker, args=(VARIANTS[1], quick, child_conn), daemon=True)
    child.start()
    start = time.perf_counter()
    own = Variant(VARIANTS[0], quick).compile()
    compiled = time.perf_counter() - start
    _expect(conn, "compiled")
    print(
        f"compiled and warmed up: {VARIANTS[0]} in {compiled:.1f} s, {VARIANTS[1]} in "
        f"{time.perf_counter() - start:.1f} s (in parallel)"
    )
    trivial = jax.jit(lambda p: p.eps + p.L)
    params = own.params[10.0]
    trivial_repeats, overhead = repeats_for(trivial, params, own.target), []
    for _ in range(ROUNDS[quick]):
        own.round()
        overhead.append(batch_ms(trivial, params, trivial_repeats))
        conn.send("round")
        _expect(conn, "done")
    conn.send("rows")
    rows = own.rows() + _expect(conn, "rows")
    child.join(timeout=10)
    print(f"timed after {time.perf_counter() - start:.1f} s")
    return rows, statistics.median(overhead)


def relative(u, ref) -> float:
    return abs(u / ref - 1.0)


def analyse(rows: list[dict]) -> dict:
    """Errors of every row against the reference and the method's own limit; floors, fronts, per (variant, L)."""
    panels = {}
    for key in dict.fromkeys((r["variant"], r["L"]) for r in rows):
        sub = [r for r in rows if (r["variant"], r["L"]) == key]
        get = {r["family"]: r for r in sub if r["family"] not in STYLE}
        ref = get["reference"]["ubar"]
        check = next(r for r in sub if r["family"] == "dopri8" and r["setting"] == "rtol 1e-12")
        floors = {
            "closed: far field + small stroke": None,
            "quadrature: small stroke (fixed L)": get["quadrature limit"],
            "stroke: finite stroke beyond first order": get["stroke limit"],
        }
        floors |= {f"{name}: truncation in eps": get[name] for name in ("order 1", "order 2") if name in get}
        model = {}
        for name, r in floors.items():
            u = next(x for x in sub if x["family"] == "closed")["ubar"] if r is None else r["ubar"]
            model[name] = dict(ubar=u, error=relative(u, ref))
        points = []
        for r in sub:
            if r["family"] not in STYLE:
                continue
            limit = {
                "closed": r["ubar"],
                "quadrature": get["quadrature limit"]["ubar"],
                "stroke": get["stroke limit"]["ubar"],
            }.get(r["family"], ref)
            points.append(
                dict(r, total_error=relative(r["ubar"], ref), numerical_error=relative(r["ubar"], limit))
            )
        front, best = [], np.inf
        for p in sorted(points, key=lambda p: (p["ms"], p["total_error"])):
            if max(p["total_error"], FLOOR) < best:
                best = max(p["total_error"], FLOOR)
                front.append(p)
        cheapest = {}
        for target in (1e-6, 1e-10):
            ok = [p for p in points if p["method"] == "ode" and p["total_error"] <= target]
            cheapest[f"{target:.0e}"] = min(ok, key=lambda p: p["ms"]) if ok else None
        panels[key] = dict(
            reference=ref,
            reference_check=relative(check["ubar"], ref),
            model=model,
            points=points,
            front=front,
            cheapest_ode=cheapest,
            reference_cost=dict(ms=get["reference"]["ms"], compile_s=get["reference"]["compile_s"]),
            truncation_cost={n: get[n]["ms"] for n in ("order 1", "order 2") if n in get},
        )
    return panels


def report(panels: dict) -> None:
    for (variant, L), panel in panels.items():
        print(
            f"\n== variant {variant}, L = {L:g}: U_ref = {panel['reference']:.15e} (dopri8 rtol 1e-13), "
            f"|U(rtol 1e-12)/U_ref - 1| = {panel['reference_check']:.1e}"
        )
        print(f"{'method':<18}{'setting':<14}{'ms':>9}{'numerical':>11}{'total':>10}  front")
        front = {id(p) for p in panel["front"]}
        for p in panel["points"]:
            print(
                f"{p['family']:<18}{p['setting']:<14}{p['ms']:9.4f}{p['numerical_error']:11.1e}"
                f"{p['total_error']:10.1e}  {'*' if id(p) in front else ''}"
            )
        print(
            "Pareto front: "
            + ", ".join(
                f"{p['family']} {p['setting']} ({p['ms']:.3f} ms, {p['total_error']:.0e})"
                for p in panel["front"]
            )
        )
        for name, m in panel["model"].items():
            print(f"model error {name:<40} {m['error']:.2e}")
        for target, p in panel["cheapest_ode"].items():
            text = (
                "none"
                if p is None
                else f"{p['family']} {p['setting']}: {p['ms']:.4f} ms (error {p['total_error']:.1e})"
            )
            print(f"cheapest ODE with total error <= {target}: {text}")


def against_the_full_solution(lengths) -> dict:
    """``{(variant, L): (model error, full solution's own error, its ms per value)}`` at ``EPS`` from the stored
    full-order table: each variant's fixed-L model (quadrature, small stroke) against the truth, and the cost
    of the truth (the coupled solves of one odd-part fit, over the eps one fit serves: every eps at that L)."""
    from elastoswim.comparison import compare
    from elastoswim.full_order import load_table

    table = load_table()
    comparison = compare(table, eps=(EPS,))
    out = {}
    for L in lengths:
        matches = np.nonzero(np.isclose(table.L, L))[0]
        if not matches.size or not np.isfinite(comparison.full[matches[0], 0]):
            continue
        i = matches[0]
        ms = 1e3 * float(np.nansum(table.seconds[i]))
        for variant in VARIANTS:
            out[(variant, L)] = (
                float(abs(comparison.relative(variant)[i, 0])),
                float(comparison.error[i, 0] / abs(comparison.full[i, 0])),
                ms,
            )
    return out


def plot(panels: dict, overhead_ms: float, path) -> None:
    import matplotlib.pyplot as plt  # here, not at the top: the spawned worker never draws

    lengths = sorted({L for _, L in panels})
    truth = against_the_full_solution(lengths)
    fig, axes = plt.subplots(
        len(lengths),
        len(VARIANTS),
        figsize=(6.4 * len(VARIANTS), 4.4 * len(lengths) + 1.1),
        squeeze=False,
        sharex=True,
        sharey=True,
    )
    every = (
        [p["ms"] for panel in panels.values() for p in panel["points"]]
        + [overhead_ms]
        + [t[2] for t in truth.values()]
    )
    xlim = (min(every) / 1.6, max(every) * 1.6)
    handles = {}
    for (variant, L), panel in panels.items():
        ax = axes[lengths.index(L), VARIANTS.index(variant)]
        ax.set_xlim(*xlim)
        ax.set_ylim(FLOOR / 3, 4.0)
        for family, (colour, marker, ls, label) in STYLE.items():
            pts = [p for p in panel["points"] if p["family"] == family]  # in order of tightening tolerance
            if not pts:
                continue
            x, size = [p["ms"] for p in pts], 9 if marker == "*" else 5
            (h,) = ax.loglog(
                x,
                [max(p["total_error"], FLOOR) for p in pts],
                marker=marker,
                ls=ls,
                color=colour,
                ms=size,
                lw=0.8,
                label=label,
            )
            handles.setdefault(label, h)
            if family in (
                "closed",
                "quadrature",
                "stroke",
            ):  # numerical error differs from the total only here
                ax.loglog(
                    x,
                    [max(p["numerical_error"], FLOOR) for p in pts],
                    marker=marker,
                    ls="none",
                    mfc="none",
                    color=colour,
                    ms=size,
                )
            if family in ("quadrature", "stroke"):
                side = 1 if family == "quadrature" else -1  # the two families' points can coincide
                for k, p in enumerate(pts[:4]):  # the first few N: their numerical errors crowd further down
                    ax.annotate(  # quadrature right, stroke left; neighbours alternately lower and higher
                        p["setting"][2:],
                        (p["ms"], max(p["numerical_error"], FLOOR)),
                        fontsize=6,
                        color=colour,
                        xytext=(5 * side, -2 if k % 2 == 0 else 5),
                        ha="left" if side > 0 else "right",
                        textcoords="offset points",
                    )
        front = panel["front"]
        y = [max(p["total_error"], FLOOR) for p in front]
        (h,) = ax.step(
            [p["ms"] for p in front] + [xlim[1]],
            y + y[-1:],
            where="post",
            color="k",
            lw=1.8,
            alpha=0.35,
            zorder=0,
            label="Pareto front of the total error (non-dominated points)",
        )
        handles.setdefault(h.get_label(), h)
        ode_front = [(p, error) for p, error in zip(front, y, strict=True) if p["method"] == "ode"]
        for k, (p, error) in enumerate(ode_front):  # alternately below and above: neighbours sit close
            ax.annotate(
                f"{p['family'].replace(' constant', '')} {p['setting']}",
                (p["ms"], error),
                fontsize=6.5,
                xytext=(5, -9) if k % 2 == 0 else (5, 4),
                textcoords="offset points",
            )
        groups = {}
        for name, m in panel["model"].items():
            groups.setdefault(f"{max(m['error'], FLOOR):.3e}", []).append(name.split(":")[0])
        for key, names in groups.items():
            error = float(key)
            colour = {"c": "C3", "q": "C0", "s": "C9"}.get(names[0][0], "0.35")
            ax.axhline(error, color=colour, ls="--", lw=0.9, zorder=0)
            text = f"model error, {' = '.join(names)}: {error:.2g}" + (
                " (Ubar = 0)" if names[0].startswith("order") and error == 1.0 else ""
            )
            ax.text(  # ends short of the right edge, where the full-order solution's marker sits
                0.94,
                error,
                text,
                transform=ax.get_yaxis_transform(),
                fontsize=6.5,
                color=colour,
                ha="right",
                va="top" if names[0] == "closed" else "bottom",
            )
        if (variant, L) in truth:
            model_error, own_error, ms = truth[(variant, L)]
            (h,) = ax.loglog(
                [ms], [own_error], "kP", ms=9, label="full-order FEM solution: its cost and own error"
            )
            handles.setdefault(h.get_label(), h)
            ax.axhline(model_error, color="k", ls="-.", lw=1.1, zorder=0)
            ax.text(
                0.01,
                model_error,
                f"the model against the full solution (fixed L): {model_error:.2g}",
                transform=ax.get_yaxis_transform(),
                fontsize=6.5,
                ha="left",
                va="bottom",
            )
        ax.axhspan(FLOOR / 3, panel["reference_check"], color="0.9", zorder=-1)
        ax.text(
            0.99,
            FLOOR,
            f"grey: below the reference's own convergence check ({panel['reference_check']:.0e})",
            transform=ax.get_yaxis_transform(),
            fontsize=6.5,
            color="0.4",
            ha="right",
            va="center",
        )
        ax.axvline(overhead_ms, color="0.5", ls=":", lw=0.9, zorder=0)
        ax.text(
            overhead_ms,
            1e-15,
            " call overhead of a trivial jitted function",
            rotation=90,
            fontsize=6,
            color="0.4",
            ha="right",
            va="bottom",
        )
        ax.set_title(rf"variant {variant}, $L = {L:g}$, $\epsilon = {EPS}$, $f = \sin({NU:g}t)$", fontsize=10)
        ax.grid(True, which="major", alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("wall time per evaluation (ms; jitted, warm)")
    for row in axes:
        row[0].set_ylabel(r"relative error $|\bar U/\bar U_{ref} - 1|$")
    handles["hollow"] = plt.Line2D(
        [],
        [],
        marker="s",
        mfc="none",
        color="0.3",
        ls="none",
        label="hollow: numerical error vs own converged limit (ODE: = total)",
    )
    handles["floor"] = plt.Line2D(
        [], [], ls="none", label=f"errors < {FLOOR:.0e} (exact zeros) drawn at {FLOOR:.0e}"
    )
    bottom = 1.0 / (4.4 * len(lengths) + 1.1)
    fig.legend(
        handles=list(handles.values()),
        loc="lower center",
        ncol=3,
        fontsize=7.5,
        frameon=False,
        bbox_to_anchor=(0.5, 0.0),
    )
    fig.suptitle(
        "accuracy against cost of the mean swimming velocity (reference: full-model ODE, dopri8 rtol 1e-13)"
    )
    fig.tight_layout(rect=(0, 1.05 * bottom, 1, 1))
    save(fig, path)
    plt.close(fig)


def main(argv=None) -> None:
    args = parse_args(__doc__.splitlines()[0], argv)
    start = time.perf_counter()
    rows, overhead = measure(args.quick)
    panels = analyse(rows)
    report(panels)
    print(f"\ncall overhead of a trivial jitted function of the same parameters: {overhead:.4f} ms")
    plot(panels, overhead, args.out / "accuracy_cost.png")
    data = dict(
        scene=dict(
            eps=EPS,
            nu=NU,
            forcing="sinusoid",
            quick=args.quick,
            floor=FLOOR,
            reference=REFERENCE,
            time="ms per jitted, warm evaluation; median over batches",
            trivial_jit_call_ms=overhead,
        ),
        panels=[dict(variant=v, L=L, **{k: val for k, val in p.items()}) for (v, L), p in panels.items()],
    )
    (args.out / "accuracy_cost.json").write_text(json.dumps(data, indent=1))
    print(f"wrote {args.out / 'accuracy_cost.json'} ({time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    run_as_program(main)
