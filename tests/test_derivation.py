"""The sympy derivation regenerates the exact shape-mode fields stored in constants.py."""

import importlib.util
from pathlib import Path

import pytest

pytest.importorskip("sympy")

SCRIPT = Path(__file__).resolve().parents[1] / "derivation" / "shape_modes.py"


def test_derivation_reproduces_the_stored_fields():
    spec = importlib.util.spec_from_file_location("shape_modes", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.compare(module.derive()) == []
