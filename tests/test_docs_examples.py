"""Every ```python block of README.md and docs/**/*.md runs, so no example goes stale.

The blocks of one markdown file run in order in one fresh namespace, in a subprocess of their own
(JAX_ENABLE_X64=1, the working directory a temporary folder), as a reader pasting them into one session
would. Each block is its own test, named by file and line (`docs/howto/sweep.md:7`); its traceback points
at the markdown's own lines. The files run concurrently (one subprocess per file, as many at a time as
there are cores), once per test session: under pytest-xdist the first worker to need the results runs
them and the others read its record.

A block is marked by an HTML comment on the line before its fence:

- `<!-- docs-test: skip (reason) -->`: not run (a GPU, several processes, a cluster, a long run); the
  test is skipped with the reason;
- `<!-- docs-test: slow -->`: the test is marked `slow` (`make test` deselects it; a deselected slow
  block is not run, so later blocks must not need its names);
- `<!-- docs-test: raises NAME -->`: the block must raise an exception of class NAME (or a subclass), as
  an example of an error does.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import pytest

# Its own step of CI (`make docs-examples`): minutes of subprocesses that `make test` leaves to it.
pytestmark = pytest.mark.docs

ROOT = Path(__file__).resolve().parent.parent
# One file's blocks together may run this long (seconds) before the file is stopped.
FILE_TIMEOUT = 900

_FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>`{3,}|~{3,})[ \t]*(?P<info>[^\s`]*)")
_DIRECTIVE = re.compile(r"^\s*<!--\s*docs-test:\s*(?P<kind>skip|slow|raises)\b\s*(?P<arg>.*?)\s*-->\s*$")


@dataclass(frozen=True)
class Block:
    path: str  # relative to the repository root
    line: int  # 1-based line of the opening fence
    source: str  # dedented code, padded with blank lines so line numbers match the markdown's
    skip: str | None = None
    slow: bool = False
    raises: str | None = None

    @property
    def id(self) -> str:
        return f"{self.path}:{self.line}"


def _directive(lines: list[str], fence_index: int) -> tuple[str, str] | None:
    """The docs-test comment on the nearest non-blank line above the fence, if any."""
    i = fence_index - 1
    while i >= 0 and not lines[i].strip():
        i -= 1
    if i < 0:
        return None
    m = _DIRECTIVE.match(lines[i])
    if m is None:
        if "docs-test" in lines[i]:
            raise ValueError(f"unrecognised docs-test comment above line {fence_index + 1}: {lines[i]!r}")
        return None
    return m["kind"], m["arg"].strip().strip("()").strip()


def _blocks_of(path: Path) -> list[Block]:
    rel = path.relative_to(ROOT).as_posix()
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks, i = [], 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if m is None:
            i += 1
            continue
        indent, fence, info = m["indent"], m["fence"], m["info"].lower()
        start, i = i, i + 1
        body = []
        while i < len(lines):
            stripped = lines[i].strip()
            if stripped.startswith(fence[0] * len(fence)) and not stripped.strip(fence[0]):
                break
            body.append(lines[i])
            i += 1
        i += 1
        if info not in ("python", "py"):
            continue
        dedented = []
        for text in body:
            if text.strip() and not text.startswith(indent):
                raise ValueError(f"{rel}:{start + 1}: a line of the block is less indented than its fence")
            dedented.append(text[len(indent) :])
        directive = _directive(lines, start)
        kind, arg = directive if directive else (None, "")
        if kind == "skip" and not arg:
            raise ValueError(f"{rel}:{start + 1}: `docs-test: skip` needs a reason in parentheses")
        if kind == "raises" and not arg.isidentifier():
            raise ValueError(f"{rel}:{start + 1}: `docs-test: raises` needs an exception's class name")
        blocks.append(
            Block(
                path=rel,
                line=start + 1,
                source="\n" * (start + 1) + "\n".join(dedented) + "\n",
                skip=arg if kind == "skip" else None,
                slow=kind == "slow",
                raises=arg if kind == "raises" else None,
            )
        )
    return blocks


def _markdown_files() -> list[Path]:
    files = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
    return [f for f in files if f.is_file()]


BLOCKS = [block for f in _markdown_files() for block in _blocks_of(f)]


def _param(block: Block):
    marks = []
    if block.skip:
        marks.append(pytest.mark.skip(reason=block.skip))
    if block.slow:
        marks.append(pytest.mark.slow)
    return pytest.param(block, id=block.id, marks=marks)


# Runs in the subprocess: the blocks of one file, in order, in one namespace. Each block's outcome is
# written to the record as soon as it is known, so a file stopped by its timeout still reports the rest.
_RUNNER = r"""
import contextlib, io, json, sys, time, traceback

blocks = json.load(open(sys.argv[1], encoding="utf-8"))
record = sys.argv[2]
namespace = {"__name__": "__main__"}
results = {}
for block in blocks:
    out = io.StringIO()
    start = time.perf_counter()
    error = None
    raised = None
    try:
        code = compile(block["source"], block["file"], "exec")
        with contextlib.redirect_stdout(out):
            exec(code, namespace)
    except BaseException as exc:
        if isinstance(exc, KeyboardInterrupt):
            raise
        raised = [cls.__name__ for cls in type(exc).__mro__]
        error = traceback.format_exc()
    results[block["id"]] = {
        "seconds": time.perf_counter() - start,
        "stdout": out.getvalue()[-4000:],
        "error": error,
        "raised": raised,
    }
    with open(record, "w", encoding="utf-8") as f:
        json.dump(results, f)
"""


def _run_file(blocks: list[Block], workdir: Path) -> dict:
    """Runs one file's blocks in a fresh interpreter; returns {block id: outcome}."""
    workdir.mkdir(parents=True, exist_ok=True)
    plan, record = workdir / "blocks.json", workdir / "record.json"
    plan.write_text(
        json.dumps([{"id": b.id, "file": str(ROOT / b.path), "source": b.source} for b in blocks]),
        encoding="utf-8",
    )
    env = {**os.environ, "JAX_ENABLE_X64": "1", "MPLBACKEND": "Agg", "PYTHONUNBUFFERED": "1"}
    env.pop("XLA_FLAGS", None)
    env.pop("PYTEST_XDIST_WORKER", None)
    cwd = workdir / "cwd"
    cwd.mkdir(exist_ok=True)
    problem = None
    try:
        proc = subprocess.run(
            [sys.executable, "-c", _RUNNER, str(plan), str(record)],
            cwd=cwd,
            env=env,
            capture_output=True,
            text=True,
            timeout=FILE_TIMEOUT,
        )
        if proc.returncode != 0:
            problem = f"the interpreter exited with {proc.returncode}:\n{proc.stderr[-4000:]}"
    except subprocess.TimeoutExpired:
        problem = f"the file's blocks ran past {FILE_TIMEOUT} s and were stopped"
    results = json.loads(record.read_text(encoding="utf-8")) if record.exists() else {}
    for b in blocks:
        if b.id not in results:
            results[b.id] = {"seconds": 0.0, "stdout": "", "error": f"not run: {problem}", "raised": None}
    return results


def _to_run(selected: set[str]) -> dict[str, list[Block]]:
    """Per file, its blocks up to its last selected one (a block's predecessors set up its names), less
    the skipped ones and the slow ones not selected."""
    plan: dict[str, list[Block]] = {}
    for path in dict.fromkeys(b.path for b in BLOCKS):
        blocks = [b for b in BLOCKS if b.path == path]
        last = max((k for k, b in enumerate(blocks) if b.id in selected), default=-1)
        chosen = [b for b in blocks[: last + 1] if not b.skip and (not b.slow or b.id in selected)]
        if chosen:
            plan[path] = chosen
    return plan


def _run_all(plan: dict[str, list[Block]], workdir: Path) -> dict:
    jobs = max(1, min(len(plan), os.cpu_count() or 1))
    with ThreadPoolExecutor(jobs) as pool:
        futures = [
            pool.submit(_run_file, blocks, workdir / f"f{k}") for k, blocks in enumerate(plan.values())
        ]
        results = {}
        for future in futures:
            results.update(future.result())
    return results


@pytest.fixture(scope="session")
def docs_results(request, tmp_path_factory) -> dict:
    selected = {
        item.callspec.params["block"].id
        for item in request.session.items
        if item.originalname == "test_docs_example" and hasattr(item, "callspec")
    }
    plan = _to_run(selected)
    key = hashlib.sha256(json.dumps({p: [b.id for b in bs] for p, bs in plan.items()}).encode()).hexdigest()
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    cache = shared / f"docs-examples-{key[:16]}.json"
    try:
        import fcntl
    except ImportError:  # no file locks: each worker runs its own
        fcntl = None
    with open(shared / "docs-examples.lock", "w") as lock:
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            if cache.exists():
                return json.loads(cache.read_text(encoding="utf-8"))
            results = _run_all(plan, Path(tempfile.mkdtemp(prefix="docs-examples-", dir=base)))
            cache.write_text(json.dumps(results), encoding="utf-8")
            return results
        finally:
            if fcntl is not None:
                fcntl.flock(lock, fcntl.LOCK_UN)


def _failed(block: Block, outcome: dict | None) -> bool:
    if outcome is None:  # skipped, or not run
        return False
    if block.raises:
        return block.raises not in (outcome["raised"] or [])
    return outcome["error"] is not None


@pytest.mark.parametrize("block", [_param(b) for b in BLOCKS])
def test_docs_example(block: Block, docs_results: dict):
    outcome = docs_results[block.id]
    earlier = [
        b.id
        for b in BLOCKS
        if b.path == block.path and b.line < block.line and _failed(b, docs_results.get(b.id))
    ]
    note = (
        f"\n(an earlier block of the file failed, {', '.join(earlier)}: this may follow from it)"
        if earlier
        else ""
    )
    if block.raises:
        raised = outcome["raised"] or []
        assert block.raises in raised, (
            f"{block.id}: the block should raise {block.raises}, "
            + (f"but raised:\n{outcome['error']}" if raised else "but ran without error")
            + note
        )
        return
    if outcome["error"]:
        pytest.fail(
            f"{block.id}: the example failed after {outcome['seconds']:.1f} s\n"
            f"--- its stdout ---\n{outcome['stdout']}\n--- traceback ---\n{outcome['error']}{note}",
            pytrace=False,
        )


def test_blocks_are_found():
    """The collector sees the blocks (a fence it misses would silently go untested)."""
    paths = {b.path for b in BLOCKS}
    assert "README.md" in paths
    assert "docs/getting-started.md" in paths
    assert all(b.source.count("\n") >= b.line for b in BLOCKS)
