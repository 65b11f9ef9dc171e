"""``elastoswim reproduce --quick`` runs every figure and writes the report: each figure exists, the
report embeds every figure and its table's numbers are the library's; every script of ``experiments/``
launches its figure."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from elastoswim.figures import FIGURES as NAMES

EXPERIMENTS = Path(__file__).parents[1] / "experiments"
# Each figure writes the PNG named after its module.
FIGURES = {name: f"{name}.png" for name in NAMES}


@pytest.fixture(scope="module")
def report(tmp_path_factory, cli):
    out = tmp_path_factory.mktemp("out")
    result = cli("reproduce", "--quick", "--out", str(out))
    assert result.returncode == 0, result.stderr[-3000:]
    return out


def test_every_figure_has_its_script_and_no_script_is_orphaned():
    assert sorted(p.stem for p in EXPERIMENTS.glob("*.py")) == sorted(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_each_figure_is_written(name, report):
    png = report / FIGURES[name]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000


def test_report_embeds_every_figure_and_its_numbers_are_the_librarys(report):
    text = (report / "report.md").read_text()
    data = json.loads((report / "report.json").read_text())
    assert sorted(data["figures"]) == sorted(FIGURES.values())
    for name in data["figures"]:
        assert f"]({name})" in text and (report / name).exists()
    from elastoswim.report import paper_table

    fresh = paper_table()
    assert [row["quantity"] for row in data["table"]] == [row["quantity"] for row in fresh]
    for row, again in zip(data["table"], fresh, strict=True):
        assert row["quantity"] in text and row["verdict"] == again["verdict"]
        for key in ("paper", "consistent"):
            assert (row[key] is None) == (again[key] is None)
            if row[key] is not None:
                np.testing.assert_allclose(row[key], again[key], rtol=1e-12)
    # the marks: every printed number is reproduced by variant "paper" and none by variant "consistent";
    # "(reproduced)" only where the route is independent, the rest marked as read back
    printed = [row for row in data["table"] if row["printed"] is not None]
    independent = [row for row in printed if row["independent"]]
    assert all(row["reproduced"] for row in printed) and text.count("(reproduced) |") == len(independent)
    assert text.count("(the stored coefficient, read back) |") == len(printed) - len(independent) > 0
    assert not any(
        row["consistent"] is not None and abs(row["consistent"] / row["printed"] - 1) < 1e-3
        for row in printed
    )


def test_the_reports_read_off_routes_are_independent_and_agree():
    """U_2 from the drag of the projected shape and from sphere_velocity: two routes, one number; and a
    read-off that cannot reproduce a wrong printed value: the consistent variant's differs from it."""
    from elastoswim import report

    for variant in ("paper", "consistent"):
        np.testing.assert_allclose(report.velocity2(variant), report.velocity2_direct(variant), rtol=1e-10)
    np.testing.assert_allclose(report.velocity2("paper"), -31 / 380, rtol=1e-10)
    np.testing.assert_allclose(report.shape3("consistent"), -1213 / 50160, rtol=1e-10)
    np.testing.assert_allclose(report.aspect2("consistent"), 111 / 152, rtol=1e-10)
    np.testing.assert_allclose(report.paper_faxen_coefficient(0.05), 31 / 228, rtol=1e-9)


def test_a_script_of_experiments_draws_its_figure(tmp_path):
    import subprocess
    import sys

    result = subprocess.run(
        [sys.executable, str(EXPERIMENTS / "deformed_shape.py"), "--quick", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    assert (tmp_path / "deformed_shape.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
