"""``elastoswim reproduce --quick`` runs every experiment and writes the report: each figure exists, the
report embeds every figure and its table's numbers are the library's."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

EXPERIMENTS = sorted(p for p in (Path(__file__).parents[1] / "experiments").glob("*.py") if not p.name.startswith("_"))
# Each experiment writes the PNG named after its script.
FIGURES = {p.stem: f"{p.stem}.png" for p in EXPERIMENTS}


@pytest.fixture(scope="module")
def report(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("out")
    result = cli("reproduce", "--quick", "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    return out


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
