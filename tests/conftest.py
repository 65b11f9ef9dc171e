import subprocess
import sys

import jax
import numpy as np
import pytest

# float64 before any array exists; shapes must match exactly (no silent broadcasting).
jax.config.update("jax_enable_x64", True)
jax.config.update("jax_numpy_rank_promotion", "raise")


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)


@pytest.fixture(scope="session")
def cli():
    """``cli(*args)``: run ``python -m elastoswim *args`` in a subprocess; the CompletedProcess."""

    def run(*args, timeout=600):
        return subprocess.run([sys.executable, "-m", "elastoswim", *args], capture_output=True, text=True,
                              timeout=timeout)

    return run
