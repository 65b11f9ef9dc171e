"""The command line's subcommands from a subprocess: ``ubar``, ``sweep`` and ``optimise`` print numbers
(``--json`` parses and equals the library), draw progress bars, and reject bad arguments with exit 2 (those,
and ``--help``, through ``cli.main`` in this process: a subprocess would spend seconds importing JAX)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

from elastoswim import cli as command_line


@pytest.fixture
def in_process(capsys):
    """``in_process(*args)``: ``(exit code, stdout, stderr)`` of ``cli.main(args)`` here, its global warning
    settings restored."""

    def run(*args):
        with warnings.catch_warnings():
            try:
                code = command_line.main(list(args))
            except SystemExit as stop:  # argparse's errors and --help
                code = stop.code
        out = capsys.readouterr()
        return code, out.out, out.err

    return run


def test_ubar_json_and_gradients(cli):
    result = cli(*"ubar --eps 0.1 --L 10 --nu 10 --method closed --variant paper --grad --json".split())
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    np.testing.assert_allclose(data["ubar"], 24993 / 136192 * 1e-3 / 100, rtol=1e-12)
    np.testing.assert_allclose(data["dubar_deps"], 3 * data["ubar"] / 0.1, rtol=1e-10)
    np.testing.assert_allclose(data["dubar_dL"], -2 * data["ubar"] / 10, rtol=1e-10)


def test_ubar_auto_reports_the_chosen_method_and_meets_its_tolerance(cli):
    result = cli("ubar", "--method", "auto", "--tol", "1e-2", "--L", "40", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["method"] in ("closed", "quadrature", "stroke") and data["estimated_error"] <= 1e-2
    import elastoswim as es
    from elastoswim.choose import reference_velocity

    assert data["variant"] == "consistent" and data["dynamics"] == "quasi-static"  # the defaults
    reference = reference_velocity(es.SwimmerParams(0.05, 40.0, es.Sinusoid(1.0)), es.SwimmerConfig())
    assert abs(data["ubar"] / reference - 1) <= 1e-2


def test_sweep_json_equals_the_library(cli):
    result = cli(
        "sweep", "--eps", "0.05", "0.1", "--L", "10", "20", "40", "--nu", "10", "--method", "closed", "--json"
    )
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    ubar = np.array(data["ubar"])
    assert ubar.shape == (2, 3, 1)
    import elastoswim as es

    for i, eps in enumerate(data["eps"]):
        for j, L in enumerate(data["L"]):
            np.testing.assert_allclose(
                ubar[i, j, 0],
                es.mean_velocity(es.SwimmerParams(eps, L, es.Sinusoid(10.0)), "closed"),
                rtol=1e-13,
            )


def test_sweep_quick_draws_a_progress_bar_and_prints_a_table(cli):
    result = cli("sweep", "--quick", "--method", "ode")
    assert result.returncode == 0, result.stderr
    assert "chunks" in result.stderr and "eps = 0.01, nu = 1:" in result.stdout


def test_optimise_quick_json(cli):
    result = cli("optimise", "--quick", "--harmonics", "3", "--odd-only", "--variant", "paper", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert len(data["cos"]) == len(data["sin"]) == 3 and data["sin"][1] == 0.0 and data["cos"][1] == 0.0
    # better than the sinusoid, never above the bound 8/3 of |f| <= 1 (paper variant, <f^3> = 0)
    assert 1.0 < data["ratio_to_sinusoid"] <= 8 / 3


def test_optimise_where_the_sinusoid_does_not_swim_draws_a_progress_bar(cli):
    result = cli("optimise", "--quick", "--harmonics", "2", "--eps", "0")
    assert result.returncode == 0, result.stderr
    assert "the sinusoid does not swim here" in result.stdout and "100/100 steps" in result.stderr


@pytest.mark.slow
def test_optimise_reports_its_ratio_to_the_sinusoid(cli):
    result = cli("optimise", "--quick", "--harmonics", "2")
    assert result.returncode == 0, result.stderr
    assert "100/100 steps" in result.stderr and "x the sinusoid" in result.stdout


@pytest.mark.parametrize(
    "args, reason",
    [
        (("ubar", "--eps", "-0.1"), "eps must be finite and >= 0"),
        (("ubar", "--method", "auto", "--tol", "-1"), "tol must be a number > 0"),
        (("sweep", "--L", "1.5", "10"), "L must be > 2"),
        (("sweep", "--eps"), "expected at least one argument"),
        (("optimise", "--harmonics", "0"), "--harmonics must be >= 1"),
        (("optimise", "--f-max", "-1"), "f_max"),
        (("optimise", "--L", "2.3"), "leaves no stroke above min_separation"),
        (("ubar", "--L", "1.5"), "L must be > 2"),
        (("ubar", "--variant", "paper", "--dynamics", "relaxing"), "needs variant 'consistent'"),
        (("ubar", "--method", "magic"), "invalid choice"),
        (("ubar", "--eps", "abc"), "invalid float value"),
        (("nonsense",), "invalid choice"),
    ],
)
def test_bad_arguments_exit_2_with_a_reason(args, reason, in_process):
    code, _, err = in_process(*args)
    assert code == 2
    assert reason in err and len(err.strip().splitlines()[-1]) < 300


def test_a_bad_argument_from_a_subprocess(cli):
    result = cli("ubar", "--L", "1.5")
    assert result.returncode == 2 and "L must be > 2" in result.stderr


@pytest.mark.parametrize("command", [(), ("ubar",), ("sweep",), ("optimise",), ("reproduce",)])
def test_help(command, in_process):
    code, out, _ = in_process(*command, "--help")
    assert code == 0 and "usage: elastoswim" in out


def test_the_command_line_restarts_itself_in_float64(cli):
    """Started without x64 (the suite's subprocesses have it), it re-executes itself with it: the value is
    the float64 library's."""
    import elastoswim as es

    env = {key: value for key, value in os.environ.items() if key != "JAX_ENABLE_X64"}
    args = "ubar --eps 0.1 --L 10 --nu 10 --method closed --variant paper --json --quiet".split()
    result = subprocess.run(
        [sys.executable, "-m", "elastoswim", *args], capture_output=True, text=True, env=env
    )
    assert result.returncode == 0, result.stderr
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        params = es.SwimmerParams(0.1, 10.0, es.Sinusoid(10.0))
        expected = float(es.mean_velocity(params, "closed", es.SwimmerConfig(variant="paper")))
    assert json.loads(result.stdout)["ubar"] == expected


def test_the_parser_offers_the_library_s_methods_and_variants():
    """The parser's choices are copies (it works before jax starts): they must stay the library's."""
    import elastoswim as es
    from elastoswim import cli
    from elastoswim.params import SWIMMER_VARIANTS

    assert cli.METHOD_CHOICES == es.METHODS and cli.VARIANT_CHOICES == SWIMMER_VARIANTS


def test_ubar_calibrated(cli):
    result = cli(
        "ubar",
        "--eps",
        "0.1",
        "--L",
        "10",
        "--nu",
        "100",
        "--method",
        "quadrature",
        "--variant",
        "calibrated",
        "--actuation",
        "length",
        "--json",
    )
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["variant"] == "calibrated" and data["ubar"] > 0


def test_warnings_are_one_line_each_and_quiet_silences_them(cli):
    """A default ubar under force actuation drifts (DriftWarning): one line ``warning: ...``, no path, no
    code; ``--quiet`` prints none."""
    result = cli("ubar", "--method", "closed")
    assert result.returncode == 0, result.stderr
    lines = result.stderr.strip().splitlines()
    assert lines and all(line.startswith("warning: ") for line in lines), lines
    assert ".py:" not in result.stderr
    quiet = cli("ubar", "--method", "closed", "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == ""


def test_reproduce_into_an_existing_file_is_a_clean_error(cli, tmp_path):
    target = tmp_path / "taken"
    target.write_text("")
    result = cli("reproduce", "--quick", "--out", str(target))
    assert result.returncode == 2 and "not a folder" in result.stderr and "Traceback" not in result.stderr


def test_relaxing_dynamics_from_the_command_line(cli):
    args = ("ubar", "--eps", "0.1", "--nu", "10", "--L", "20", "--method", "closed", "--json", "--quiet")
    relaxing = json.loads(cli(*args, "--dynamics", "relaxing").stdout)
    quasi_static = json.loads(cli(*args).stdout)
    assert relaxing["dynamics"] == "relaxing" and 0.3 < relaxing["ubar"] / quasi_static["ubar"] < 0.34
