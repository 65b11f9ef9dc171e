"""Periodic forcing profiles ``f(t)``: the force density on sphere A, ``F_A/V = (9/2) eps f(t) e_z``.

Every profile is an ``AbstractForcing``: an immutable pytree whose numbers are arrays (so ``jax.grad``
and ``optax`` act on them and sweeps do not recompile), with a period and zero mean (a force with a
non-zero mean would drive the spheres steadily apart or together, and no stroke would repeat), and the
methods every consumer needs: value, derivative, integral, moments, peak, minimum quadrature points and
its own input checks. ``Sinusoid``, ``Fourier``, ``Periodic`` and ``Negated`` (another profile, reversed)
are final. Time is in units of
R0/U_ch, so ``f`` is also sphere A's isolated velocity.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ._validate import ModelError, as_real, finite_failure, is_concrete, require_float64

# A callable's periodicity and zero mean are checked at this many points of one period; both must
# hold to this fraction of max|f| (round-off in a user's formula, not a modelling tolerance).
PERIODIC_CHECK_POINTS = 64
PERIODIC_TOLERANCE = 1e-9
# The sampled mean of a smooth zero-mean f is zero to round-off; a discontinuous one (a square wave)
# carries the trapezoidal error of its jumps, so the mean check is looser.
MEAN_TOLERANCE = 1e-6


def frequency_failures(nu):
    """nu must be finite and > 0, with a finite period (nu = 1e-308 would give 2 pi / nu = inf)."""
    return [
        (
            ~jnp.all((nu > 0) & jnp.isfinite(nu) & jnp.isfinite(2 * jnp.pi / nu)),
            "forcing frequency nu must be finite and > 0 (with a finite period 2 pi / nu)",
        )
    ]


def _eager_frequency(nu, where: str):
    """``nu``, checked on the host when concrete: a clear error at construction, not a NaN later."""
    if is_concrete(nu):
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            ok = np.all((np.asarray(nu) > 0) & np.isfinite(2 * np.pi / np.asarray(nu)))
        if not ok:
            raise ModelError(
                f"{where}: forcing frequency nu must be finite and > 0 (with a finite period 2 pi / nu), "
                f"got {np.asarray(nu)}"
            )
    return nu


def sine_moment(k: int) -> float:
    """``<sin^k>`` over a period: ``binom(k, k/2) / 2^k`` for even k, zero for odd k."""
    return math.comb(k, k // 2) / 2**k if k % 2 == 0 else 0.0


class AbstractForcing(eqx.Module):
    """A zero-mean periodic profile of frequency ``nu`` (an array leaf): the interface of every forcing."""

    nu: eqx.AbstractVar[jax.Array]

    @abc.abstractmethod
    def quadrature_minimum(self, degree: int) -> int:
        """Trapezoidal points per period that integrate a polynomial of degree ``degree`` in f exactly
        (1: unknown)."""

    @property
    def period(self):
        """``2 pi / nu`` (units of R0/U_ch)."""
        return 2 * jnp.pi / self.nu

    @abc.abstractmethod
    def __call__(self, t):
        """``f(t)``, t any shape."""

    @abc.abstractmethod
    def derivative(self, t):
        """``df/dt``."""

    @abc.abstractmethod
    def integral(self, t):
        """``int_0^t f``."""

    @abc.abstractmethod
    def peak(self) -> float:
        """``max |f|`` (host value, for warnings and bounds)."""

    def point_shape(self) -> tuple[int, ...]:
        """The shape of the profile's numbers beyond one profile (``()`` for one; a batch's shape
        otherwise): the frequency's, and its coefficients' leading axes."""
        return tuple(jnp.shape(self.nu))

    @abc.abstractmethod
    def failures(self) -> list:
        """``(predicate, message)`` pairs, true where the profile is outside its domain."""

    def moments(self, degree: int, points: int):
        """``<f^k>`` over a period for k = 0..degree, shape (degree + 1,), by the ``points``-point trapezoidal
        rule (exact for trigonometric polynomials of degree < points)."""
        powers = jnp.arange(degree + 1)
        return cycle_mean(lambda t: self(t) ** powers, self.period, points)


class Sinusoid(AbstractForcing):
    """The paper's forcing ``f(t) = amplitude * sin(nu t)``."""

    nu: jax.Array
    amplitude: jax.Array

    def __init__(self, nu=1.0, amplitude=1.0):
        self.nu = _eager_frequency(as_real(nu, "Sinusoid.nu"), "Sinusoid")
        self.amplitude = as_real(amplitude, "Sinusoid.amplitude")

    def quadrature_minimum(self, degree: int) -> int:
        """A polynomial of degree d in sin has harmonics <= d: exact with d + 1 trapezoidal points."""
        return degree + 1

    def __call__(self, t):
        return self.amplitude * jnp.sin(self.nu * t)

    def integral(self, t):
        """``int_0^t f``."""
        return self.amplitude * (1 - jnp.cos(self.nu * t)) / self.nu

    def derivative(self, t):
        """``df/dt``."""
        return self.amplitude * self.nu * jnp.cos(self.nu * t)

    def peak(self):
        """``max |f|`` (host value, for warnings)."""
        return float(np.abs(self.amplitude))

    def moments(self, degree: int, points: int = 0):
        """``amplitude^k <sin^k>``, k = 0..degree, exactly (``sine_moment``; no quadrature)."""
        exact = [sine_moment(k) for k in range(degree + 1)]
        return self.amplitude ** jnp.arange(degree + 1) * jnp.asarray(exact)

    def point_shape(self):
        return tuple(jnp.broadcast_shapes(jnp.shape(self.nu), jnp.shape(self.amplitude)))

    def failures(self):
        return [*frequency_failures(self.nu), finite_failure(self.amplitude, "Sinusoid.amplitude")]


class Fourier(AbstractForcing):
    """Zero-mean Fourier series ``f(t) = sum_{k=1}^K cos_k cos(k nu t) + sin_k sin(k nu t)``.

    ``cos``, ``sin``: arrays of shape (K,). ``Fourier.from_sinusoid(nu, K)`` starts from the paper's forcing.
    """

    nu: jax.Array
    cos: jax.Array
    sin: jax.Array

    def __init__(self, nu, cos, sin):
        self.nu = _eager_frequency(as_real(nu, "Fourier.nu"), "Fourier")
        self.cos = as_real(cos, "Fourier.cos")
        self.sin = as_real(sin, "Fourier.sin")
        # (K,) for one forcing; (batch..., K) with nu of shape (batch...) for a pre-batched sweep.
        if self.cos.ndim < 1 or self.cos.shape != self.sin.shape or self.cos.shape[:-1] != self.nu.shape:
            raise ValueError(
                "Fourier.cos and Fourier.sin must both have shape (K,) (or (batch..., K) with nu of shape "
                f"(batch...)), got {self.cos.shape} and {self.sin.shape} with nu {self.nu.shape}"
            )
        if self.cos.shape[-1] < 1:
            raise ValueError("Fourier needs at least one harmonic (K >= 1)")

    @staticmethod
    def from_sinusoid(nu, harmonics: int, amplitude=1.0) -> Fourier:
        sin = jnp.zeros(harmonics).at[0].set(amplitude)
        return Fourier(nu, jnp.zeros(harmonics), sin)

    @property
    def harmonics(self) -> int:
        return self.cos.shape[-1]

    def quadrature_minimum(self, degree: int) -> int:
        """Trapezoidal points that integrate a polynomial of degree d in f (harmonics <= d K) exactly."""
        return degree * self.harmonics + 1

    def _phases(self, t):
        """``k nu t`` with shape ``t.shape + (K,)``, and ``k nu`` (K,)."""
        t = jnp.asarray(t)
        k_nu = jnp.arange(1, self.harmonics + 1, dtype=self.cos.dtype) * self.nu
        return t[..., None] * k_nu.reshape((1,) * t.ndim + (-1,)), k_nu

    def __call__(self, t):
        phase, _ = self._phases(t)
        return jnp.cos(phase) @ self.cos + jnp.sin(phase) @ self.sin

    def integral(self, t):
        """``int_0^t f``."""
        phase, k_nu = self._phases(t)
        return jnp.sin(phase) @ (self.cos / k_nu) + (1 - jnp.cos(phase)) @ (self.sin / k_nu)

    def derivative(self, t):
        """``df/dt``."""
        phase, k_nu = self._phases(t)
        return jnp.cos(phase) @ (self.sin * k_nu) - jnp.sin(phase) @ (self.cos * k_nu)

    def peak(self):
        """``max |f|`` on a fine grid of one period (host value, for warnings)."""
        phase = np.linspace(0.0, 2 * np.pi, 8 * self.harmonics + 65)[:, None] * np.arange(
            1, self.harmonics + 1
        )
        return float(
            np.max(np.abs(np.cos(phase) @ np.asarray(self.cos) + np.sin(phase) @ np.asarray(self.sin)))
        )

    def failures(self):
        return [
            *frequency_failures(self.nu),
            finite_failure(self.cos, "Fourier.cos"),
            finite_failure(self.sin, "Fourier.sin"),
        ]


def _captures_a_tracer(fn) -> bool:
    """Whether ``fn``'s closure holds a JAX tracer (directly or in a pytree)."""
    cells = getattr(fn, "__closure__", None) or ()
    captured = []
    for cell in cells:
        try:
            captured.append(cell.cell_contents)
        except ValueError:  # an empty cell
            continue
    return any(isinstance(leaf, jax.core.Tracer) for leaf in jax.tree.leaves(captured))


class Periodic(AbstractForcing):
    """Any periodic, zero-mean callable ``fn(t)`` with period ``2 pi / nu`` (for experiments).

    ``fn`` is static (part of the compiled program: one that captures a traced value is refused, use
    ``Fourier`` to differentiate or sweep a forcing's shape); ``nu`` is an array. Periodicity, zero mean and
    finiteness are checked (inside jit too) at ``PERIODIC_CHECK_POINTS`` points of a period.
    """

    fn: Callable = eqx.field(static=True)
    nu: jax.Array

    def __init__(self, fn, nu):
        if not callable(fn):
            raise TypeError("Periodic needs a callable fn(t)")
        if _captures_a_tracer(fn):
            raise TypeError(
                "Periodic.fn captures a traced value (it closes over an array being differentiated, "
                "vmapped or jitted): fn is static, part of the compiled program, so what it captures "
                "cannot be traced. Use Fourier, whose coefficients are arrays, for a forcing to "
                "differentiate or sweep"
            )
        self.fn = fn
        self.nu = _eager_frequency(as_real(nu, "Periodic.nu"), "Periodic")

    def quadrature_minimum(self, degree: int) -> int:
        """Unknown bandwidth: the configuration's quadrature_points decide (spectral for smooth fn)."""
        return 1

    def __call__(self, t):
        return self.fn(t)

    def derivative(self, t):
        """``df/dt`` by forward-mode autodiff of ``fn``."""
        return jax.jvp(self.fn, (t,), (jnp.ones_like(t),))[1]

    def integral(self, t, points: int = 48):
        """``int_0^t f`` by ``points``-node Gauss-Legendre quadrature (t a scalar): spectrally accurate
        for smooth fn (a trapezoid on [0, t] would be only second order). ``t`` is first reduced to one
        period, exactly, since f has zero mean: the rule then never spans more than a period."""
        t = t - jnp.floor(t / self.period) * self.period
        nodes, weights = np.polynomial.legendre.leggauss(points)
        values = jax.vmap(self.fn)((jnp.asarray(nodes) + 1) * (t / 2))
        return jnp.dot(jnp.asarray(weights), values) * (t / 2)

    def peak(self):
        """``max |f|`` at ``PERIODIC_CHECK_POINTS`` points of one period (host value, for warnings)."""
        t = np.arange(PERIODIC_CHECK_POINTS) * (2 * np.pi / float(self.nu)) / PERIODIC_CHECK_POINTS
        return float(np.max(np.abs(np.asarray(jax.vmap(self.fn)(jnp.asarray(t))))))

    def failures(self):
        nu = self.nu
        t = jnp.arange(PERIODIC_CHECK_POINTS) * (2 * jnp.pi / nu) / PERIODIC_CHECK_POINTS
        values = jax.vmap(self.fn)(t)
        shifted = jax.vmap(self.fn)(t + 2 * jnp.pi / nu)
        require_float64(values, where="Periodic forcing")
        scale = jnp.max(jnp.abs(values)) + jnp.finfo(values.dtype).tiny
        return [
            *frequency_failures(nu),
            (~jnp.all(jnp.isfinite(values) & jnp.isfinite(shifted)), "forcing f(t) must be finite"),
            (
                jnp.max(jnp.abs(shifted - values)) > PERIODIC_TOLERANCE * scale,
                "forcing f(t) is not periodic with period 2 pi / nu",
            ),
            (
                jnp.abs(jnp.mean(values)) > MEAN_TOLERANCE * scale,
                "forcing f(t) must have zero mean over a period (a mean force drives the spheres apart or together)",
            ),
        ]


class Negated(AbstractForcing):
    """``-g(t)`` for a profile ``g``: the same stroke pushed the other way (a mirrored scene's tension).
    Equal to ``g`` with its coefficients negated to round-off (negation is exact; a compiled program may
    still group the products differently)."""

    inner: AbstractForcing

    def __init__(self, inner: AbstractForcing):
        if not isinstance(inner, AbstractForcing):
            raise TypeError(f"Negated needs an AbstractForcing, got {type(inner).__name__}")
        self.inner = inner

    @property
    def nu(self):
        return self.inner.nu

    def quadrature_minimum(self, degree: int) -> int:
        return self.inner.quadrature_minimum(degree)

    def __call__(self, t):
        return -self.inner(t)

    def derivative(self, t):
        return -self.inner.derivative(t)

    def integral(self, t):
        return -self.inner.integral(t)

    def peak(self):
        return self.inner.peak()

    def point_shape(self):
        return self.inner.point_shape()

    def moments(self, degree: int, points: int):
        """``(-1)^k <g^k>``: the inner profile's moments, exactly signed."""
        signs = jnp.asarray([(-1.0) ** k for k in range(degree + 1)])
        return signs * self.inner.moments(degree, points)

    def failures(self):
        return self.inner.failures()


# Newton steps from every sample towards the stroke's extremum nearby (closest_approach).
EXTREMUM_NEWTON_STEPS = 4


def closest_approach(forcing: AbstractForcing, rest, sign=1.0, points: int = 64):
    """``min_t L(t)`` over one period of the length stroke ``L(t) = rest - 2 sign int_0^t f``.

    The minimum of ``points`` samples alone misses a closest approach between them, so each sample also
    starts Newton's iteration on ``dL/dt = -2 sign f(t) = 0`` (``EXTREMUM_NEWTON_STEPS`` steps, kept
    within one sample spacing of it): a local minimum next to a sample is found to round-off (quadratic
    convergence where ``df/dt != 0``). Every value compared is the stroke's own, so a contact it reports
    is real."""
    spacing = forcing.period / points
    samples = jnp.arange(points) * spacing

    def extremum_near(start):
        def newton(_, t):
            f, slope = forcing(t), forcing.derivative(t)
            flat = slope == 0
            step = jnp.where(flat, 0.0, f / jnp.where(flat, 1.0, slope))
            return jnp.clip(t - step, start - spacing, start + spacing)

        return jax.lax.fori_loop(0, EXTREMUM_NEWTON_STEPS, newton, start)

    times = jnp.concatenate([samples, jax.vmap(extremum_near)(samples)])
    return jnp.min(rest - 2 * sign * jax.vmap(forcing.integral)(times))


def cycle_mean(fn, period, points: int):
    """``(1/period) int_0^period fn(t) dt`` by the ``points``-point trapezoidal rule (exact for
    trigonometric polynomials of degree < points; spectrally accurate for smooth periodic fn)."""
    t = jnp.arange(points) * (period / points)
    return jnp.mean(jax.vmap(fn)(t), axis=0)
