"""Input checks and the error of a nonlinear solve that did not converge."""

from __future__ import annotations

import math

# Unit spheres touch at a centre distance of 2 (R0).
CONTACT = 2.0
# The coarsest element size on a unit sphere that still resolves it (a few elements a quadrant).
COARSEST_RESOLUTION = 0.5


class ConvergenceError(RuntimeError):
    """A Newton or fixed-point iteration that did not converge; ``residual`` is its last residual."""

    def __init__(self, message: str, residual: float):
        super().__init__(f"{message} (residual {residual:.3e})")
        self.residual = residual


def finite(name: str, value) -> float:
    """``value`` as a float, or ``ValueError`` unless it is a finite real number."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


def check_eps(eps) -> float:
    eps = finite("eps", eps)
    if eps < 0:
        raise ValueError(f"eps (viscous over elastic stress) must be >= 0, got {eps}")
    return eps


def check_separation(L) -> float | None:
    """``L`` as a float (``None``: B alone); ``ValueError`` at or inside contact."""
    if L is None:
        return None
    L = finite("L", L)
    if L <= CONTACT:
        raise ValueError(f"L must be > {CONTACT}: unit spheres overlap or touch at L <= 2, got {L}")
    return L


def check_positive(name: str, value) -> float:
    value = finite(name, value)
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value}")
    return value


def check_resolution(resolution) -> float:
    """An element size on the unit spheres, ``0 < resolution <= COARSEST_RESOLUTION`` (R0)."""
    resolution = check_positive("resolution", resolution)
    if resolution > COARSEST_RESOLUTION:
        raise ValueError(
            f"resolution (element size on the unit spheres) must be <= {COARSEST_RESOLUTION}, got {resolution}"
        )
    return resolution


def check_iteration(tol, max_iterations) -> tuple[float, int]:
    """A solve's ``tol`` (finite, > 0) and ``max_iterations`` (an int >= 1): checked before any meshing, so
    a bad value is refused at once (``max_iterations=0`` would never stop, a NaN ``tol`` never converge)."""
    tol = check_positive("tol", tol)
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) or max_iterations < 1:
        raise ValueError(f"max_iterations must be an int >= 1, got {max_iterations!r}")
    return tol, max_iterations
