import os
import subprocess
import sys

import jax
import numpy as np
import pytest
from hypothesis import HealthCheck, settings

# float64 before any array exists; shapes must match exactly (no silent broadcasting).
jax.config.update("jax_enable_x64", True)
jax.config.update("jax_numpy_rank_promotion", "raise")

# Property-based tests (tests/test_fuzz.py): a small reproducible profile inside `make test`, a large one
# for `make fuzz` (HYPOTHESIS_PROFILE=fuzz: 1200 examples for each of its 14 properties, 300 for the Faxen
# laws, which recompile per drawn shape: 15,900 examples).
_COMMON = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
settings.register_profile("ci", max_examples=10, derandomize=True, **_COMMON)
settings.register_profile("fuzz", max_examples=1200, **_COMMON)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


@pytest.fixture(scope="session")
def cli():
    """``cli(*args)``: run ``python -m elastoswim *args`` in a subprocess; the CompletedProcess."""

    # x64 on from the start, as the command line would re-execute itself to have it (that restart costs a
    # second import of JAX per call; tests/test_cli.py checks it once).
    env = {**os.environ, "JAX_ENABLE_X64": "1"}

    def run(*args, timeout=None):
        return subprocess.run(
            [sys.executable, "-m", "elastoswim", *args],
            capture_output=True,
            text=True,
            timeout=timeout,
            env=env,
        )

    return run
