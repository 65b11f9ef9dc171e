import jax
import numpy as np
import pytest

# float64 before any array exists (JAX-NOTES); shapes must match exactly (no silent broadcasting).
jax.config.update("jax_enable_x64", True)
jax.config.update("jax_numpy_rank_promotion", "raise")


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)
