"""The derivation scripts (``derivation/*.py``) as modules, for the tests that check them."""

import importlib.util
import sys
from pathlib import Path

DERIVATION = Path(__file__).resolve().parents[1] / "derivation"


def load(name: str):
    """``derivation/<name>.py`` as a module (its folder on sys.path, for the scripts' own imports)."""
    if str(DERIVATION) not in sys.path:
        sys.path.insert(0, str(DERIVATION))
    spec = importlib.util.spec_from_file_location(name, DERIVATION / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up while it executes
    spec.loader.exec_module(module)
    return module
