"""The command line: ``elastoswim reproduce --quick`` runs every experiment and writes the report;
``elastoswim ubar`` prints numbers (``--json`` parses) and rejects bad arguments with exit status 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXPERIMENTS = sorted(p for p in (Path(__file__).parents[1] / "experiments").glob("*.py") if not p.name.startswith("_"))
# Each experiment writes the PNG named after its script.
FIGURES = {p.stem: f"{p.stem}.png" for p in EXPERIMENTS}


def cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "elastoswim", *args], capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    result = cli("reproduce", "--quick", "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    return out


def test_there_are_experiments():
    assert len(EXPERIMENTS) >= 6


@pytest.mark.parametrize("script", EXPERIMENTS, ids=lambda p: p.stem)
def test_each_experiment_writes_its_figure(script, report):
    png = report / FIGURES[script.stem]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_report_embeds_every_figure_and_its_numbers_are_the_librarys(report):
    text = (report / "report.md").read_text()
    data = json.loads((report / "report.json").read_text())
    assert sorted(data["figures"]) == sorted(FIGURES.values())
    for name in data["figures"]:
        assert f"]({name})" in text and (report / name).exists()
    from elastoswim.cli import report_table

    for row, (name, printed, paper, consistent, verdict) in zip(data["table"], report_table()):
        assert row["quantity"] == name and row["verdict"] == verdict and name in text
        for key, value in (("paper", paper), ("consistent", consistent)):
            if value is None:
                assert row[key] is None
            else:
                np.testing.assert_allclose(row[key], value, rtol=1e-12)
    # The paper's printed numbers are reproduced by variant "paper" (to the read-off accuracy).
    for row in data["table"]:
        if row["printed"] is not None:
            np.testing.assert_allclose(row["paper"], row["printed"], rtol=1e-4)


def test_ubar_json_and_gradients():
    result = cli("ubar", "--eps", "0.1", "--L", "10", "--nu", "10", "--method", "closed", "--grad", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    np.testing.assert_allclose(data["ubar"], 24993 / 136192 * 1e-3 / 100, rtol=1e-12)
    np.testing.assert_allclose(data["dubar_deps"], 3 * data["ubar"] / 0.1, rtol=1e-10)
    np.testing.assert_allclose(data["dubar_dL"], -2 * data["ubar"] / 10, rtol=1e-10)


@pytest.mark.parametrize("args, reason", [
    (("ubar", "--eps", "-0.1"), "eps must be finite and >= 0"),
    (("ubar", "--L", "1.5"), "L must be finite and > 2"),
    (("ubar", "--method", "magic"), "invalid choice"),
    (("ubar", "--eps", "abc"), "invalid float value"),
    (("nonsense",), "invalid choice"),
])
def test_bad_arguments_exit_2_with_a_reason(args, reason):
    result = cli(*args)
    assert result.returncode == 2
    assert reason in result.stderr and len(result.stderr.strip().splitlines()[-1]) < 300


@pytest.mark.parametrize("command", [(), ("ubar",), ("reproduce",)])
def test_help(command):
    result = cli(*command, "--help")
    assert result.returncode == 0 and "usage: elastoswim" in result.stdout
