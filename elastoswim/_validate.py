"""Input checks shared by the public functions: precision, variants, orders, domains, and readable errors.

Static properties (dtype, variant, order) raise Python errors at trace time. Properties of traced values
(eps < 0, a point outside a field's domain, an overflow) raise through ``equinox.error_if``, which works
under ``jit``, ``vmap`` and ``grad``. A check is attached to the *result* it guards (``guard``), so it
cannot be dropped as dead code when the checked value does not reach the result (e.g. eps at order 0).
At the public entry points ``readable`` turns the runtime's wrapped report into a ``ModelError`` whose
message is the reason itself.
"""

from __future__ import annotations

import contextvars
import functools
import logging
import math
import os
import re
import sys
import warnings

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .constants import VARIANTS, Coefficients

# Points on a boundary carry rounding: |x| = 1 +- a few ulps must count as on the sphere.
DOMAIN_SLACK = 1e-9
# Warn when the first neglected term of the eps-expansion, estimated as (eps |f|)^(order + 1)
# relative to the leading term, exceeds this.
EXPANSION_WARN = 1e-2


class Float64Required(TypeError):
    """Raised when a precision-critical function would compute in less than float64."""


class ModelError(ValueError):
    """Bad input, or a state the model cannot handle (contact, a failed solve, an overflow). Raised at the
    call with the reason as its message, also when the check runs inside compiled code."""


class ModelWarning(UserWarning):
    """The result is computed, but where the model is doubtful: the base of elastoswim's warnings."""


class ExpansionWarning(ModelWarning):
    """The eps-expansion is used where its first neglected term is not small."""


class FirstReflectionWarning(ModelWarning):
    """The spheres are close enough for the first reflection's pair mobility to be off by > 1 %."""


class DriftWarning(ModelWarning):
    """Under force actuation the separation drifts secularly: the stroke does not repeat."""


class FrequencyWarning(ModelWarning):
    """The forcing is too fast for the solid model in use: B's shape cannot follow its load (quasi-static),
    or its higher-order shapes, which stay quasi-static, carry a share of Ubar that is not small."""


class ResolutionWarning(ModelWarning):
    """The ODE's absolute tolerance is not small against the mean velocity it integrates: Ubar is not
    resolved (a numerical, not a modelling, doubt)."""


_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


def warn_user(message: str, category: type[Warning]) -> None:
    """``warnings.warn`` naming the caller's line: the first frame outside this package (however deep
    inside it the warning is raised), so a warning points at the user's code, not the library's."""
    frame, level = sys._getframe(1), 2  # stacklevel 2 is the caller of warn_user
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(_PACKAGE_DIR + os.sep):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category, stacklevel=level)


_X64_HELP = (
    "elastoswim computes in float64 only (the swimming drift is ~1e-6 of the stroke; float32 "
    "cannot hold it). Enable 64-bit JAX at program start, before any array is created: "
    "`jax.config.update('jax_enable_x64', True)` or set the environment variable JAX_ENABLE_X64=1. "
    "elastoswim never changes jax.config itself."
)


def _dtype(value):
    if hasattr(value, "dtype"):  # arrays carry their dtype (cheap: this runs on every eager call)
        return np.dtype(value.dtype)
    if isinstance(value, (list, tuple)):
        return jnp.asarray(value).dtype  # a list may hold tracers
    return jnp.result_type(value)  # Python scalars are weak-typed


def require_float64(*values, where: str) -> None:
    """Raise ``Float64Required`` unless x64 is on and no floating input is narrower than float64."""
    if not jax.config.read("jax_enable_x64"):
        raise Float64Required(f"{where}: 64-bit JAX is disabled. {_X64_HELP}")
    for value in values:
        dtype = _dtype(value)
        if jnp.issubdtype(dtype, jnp.inexact) and jnp.finfo(dtype).bits < 64:
            raise Float64Required(f"{where}: got a {dtype} input. {_X64_HELP}")


def restart_in_float64(argv: list[str], env: dict | None = None) -> None:
    """For programs (the command line, the figures), never the library: if 64-bit JAX is off, replace this
    process by ``argv`` started with ``JAX_ENABLE_X64=1`` (and ``env``), so it runs in float64 from its
    first array, as JAX recommends, and jax.config is never changed at run time."""
    if not jax.config.read("jax_enable_x64"):
        os.execve(sys.executable, argv, {**os.environ, **(env or {}), "JAX_ENABLE_X64": "1"})


def as_real(value, where: str):
    """``value`` as a float64 array: integers and booleans are promoted (so an integer point is not
    truncated), lists become arrays; ``Float64Required`` for a narrower float, ``TypeError`` for complex."""
    require_float64(value, where=where)
    dtype = _dtype(value)
    if jnp.issubdtype(dtype, jnp.complexfloating):
        raise TypeError(f"{where}: expected real numbers, got {dtype}")
    if not (jnp.issubdtype(dtype, jnp.number) or jnp.issubdtype(dtype, jnp.bool_)):
        raise TypeError(f"{where}: expected numbers, got {dtype}")
    return jnp.asarray(value, dtype=jnp.float64)


def variant_coefficients(variant: str) -> Coefficients:
    try:
        return VARIANTS[variant]
    except (KeyError, TypeError):
        raise ValueError(f"unknown variant {variant!r}; choose one of {sorted(VARIANTS)}") from None


def check_order(order: int, lowest: int = 0, highest: int = 3) -> int:
    if isinstance(order, bool) or not isinstance(order, int) or not lowest <= order <= highest:
        raise ValueError(f"order must be an integer in {lowest}..{highest}, got {order!r}")
    return order


# A failure is ``(predicate, message)``: the predicate is true where the input is bad.


def eps_failure(eps):
    return ~jnp.all((eps >= 0) & jnp.isfinite(eps)), "eps must be finite and >= 0"


def finite_failure(value, name: str):
    return ~jnp.all(jnp.isfinite(value)), f"{name} must be finite"


def point_failures(x, *, inside: bool, what: str):
    """Failures unless every point of ``x`` (shape (..., 3)) is finite and in the field's domain."""
    if x.shape[-1:] != (3,):
        raise ValueError(f"{what}: points must have shape (..., 3), got {x.shape}")
    r2 = jnp.sum(x * x, axis=-1)
    if inside:
        bad = ~(r2 <= (1 + DOMAIN_SLACK) ** 2)
        msg = f"{what} is defined in the reference sphere |X| <= 1 (material coordinates)"
    else:
        bad = ~(r2 >= (1 - DOMAIN_SLACK) ** 2)
        msg = f"{what} is defined in the fluid, r >= 1 (the reference sphere's outside)"
    return [finite_failure(x, f"{what}: points"), (jnp.any(bad), msg)]


def overflow_failure(value, where: str):
    return ~jnp.all(
        jnp.isfinite(value)
    ), f"{where}: the result overflows float64 (inputs too large for the model)"


def guard(value, *failures):
    """``value`` carrying an error (raised under jit too) for each ``(predicate, message)`` that holds."""
    for predicate, message in failures:
        value = eqx.error_if(value, predicate, message)
    return value


def check_eps(eps):
    eps = jnp.asarray(eps)
    return guard(eps, eps_failure(eps))


def check_finite(value, name: str):
    value = jnp.asarray(value)
    return guard(value, finite_failure(value, name))


def _runtime_message(error: Exception) -> str:
    """The reason inside equinox's runtime report (the text after its class name, before the advice)."""
    match = re.search(r"EquinoxRuntimeError: (.*?)(?:\n\s*\n|\n-{3,}|$)", str(error), flags=re.S)
    return match.group(1).strip() if match else str(error).strip()


_INSIDE = contextvars.ContextVar("elastoswim_entry_point", default=False)


class _OwnChecks(logging.Filter):
    """Drops JAX's log of a failed callback when it is one of our checks inside an entry point: the same
    reason is raised as a ``ModelError``, and the log would print a second, longer traceback."""

    def filter(self, record):
        error = record.exc_info[1] if record.exc_info else None
        return not (_INSIDE.get() and error is not None and "EquinoxRuntimeError" in type(error).__name__)


_CALLBACK_LOG = logging.getLogger("jax._src.callback")
_CALLBACK_LOG.addFilter(_OwnChecks())


# Our message for JAX's error when a jvp meets diffrax's reverse-only adjoint (a custom_vjp).
_ADJOINT_MODES = (
    "a diffrax solve was differentiated in a mode its adjoint does not support. mean_velocity and mean_rates "
    "take first derivatives in either mode with every SwimmerConfig.adjoint (their own rule); simulate, the "
    "scenes, and second derivatives of anything (jax.hessian is forward over reverse) differentiate the solve "
    "itself: forward mode needs adjoint='forward' or 'direct', reverse mode 'recursive' or 'direct'; 'direct' "
    "supports both, to every order (at about 5x the cost of a solve)"
)


def readable(fn):
    """Public entry points: a check that fails inside compiled code raises ``ModelError(reason)``, not the
    runtime's multi-line report."""

    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        token = _INSIDE.set(True)
        try:
            return fn(*args, **kwargs)
        except eqx.EquinoxRuntimeError as error:
            raise ModelError(_runtime_message(error)) from None
        except TypeError as error:  # forward mode through a reverse-only adjoint: say which one works
            if "forward-mode autodiff (jvp) to a custom_vjp" not in str(error):
                raise
            raise TypeError(_ADJOINT_MODES) from error
        finally:
            _INSIDE.reset(token)

    return wrapper


def is_concrete(*values) -> bool:
    """True when no value is a tracer (an eager call: warnings and host-side checks are possible)."""
    return not any(isinstance(x, jax.core.Tracer) for x in jax.tree.leaves(values))


def _expansion_message(size: float, order: int, where: str) -> str | None:
    if not size >= 0 or not math.isfinite(size):  # negative, NaN or inf input gets its own error
        return None
    # In logs: (eps |f|)^(order + 1) overflows for eps |f| > ~1e77.
    log_estimate = (order + 1) * math.log10(size) if size > 0 else -math.inf
    if not log_estimate > math.log10(EXPANSION_WARN):
        return None
    estimate = f"{10**log_estimate:.1e}" if log_estimate < 300 else f"1e{log_estimate:.0f}"
    return (
        f"{where}: eps*|f| = {size:.3g} is large for an expansion truncated at O(eps^{order}); "
        f"the first neglected term is estimated at ~{estimate} relative to the leading one."
    )


def warn_expansion(f, eps, order: int, where: str) -> None:
    """Warn (for concrete inputs only) when the eps-expansion truncated at ``order`` is doubtful."""
    if not is_concrete(f, eps):
        return  # traced values cannot be inspected; only eager calls warn
    with np.errstate(over="ignore", invalid="ignore"):
        size = float(np.max(np.abs(np.asarray(f, dtype=np.float64)))) * float(
            np.max(np.asarray(eps, dtype=np.float64))
        )
    message = _expansion_message(size, order, where)
    if message:
        warn_user(message, ExpansionWarning)
