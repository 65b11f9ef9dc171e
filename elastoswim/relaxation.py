"""B's shape at finite frequency: the periodic steady-state response of its O(eps) modes.

An O(eps) shape mode of the elastic sphere relaxes towards the shape its instantaneous load gives,
``tau da/dt + a = a_qs``, with ``tau = kappa eps`` in units of R0/U_ch (``constants.RELAXATION_P2``,
``constants.RELAXATION_SLIDING``; docs/physics.md section 2.7). The loads are linear in the driving force
``f(t)`` at this order, so in the periodic steady state each harmonic of f is filtered:

- B's P2 shape in A's strain follows ``phi``, f through ``1/(1 + i omega tau_2)``;
- the sliding surface moves B as the quasi-static sliding term does with ``df/dt`` replaced by the
  rate ``r``, f through ``i omega/(1 + i omega tau_1)`` (the exact l = 1 response, whose first term in
  ``omega tau_1`` is ``df/dt``).

The harmonics come from samples of f over one period (``relax``): exact for a band-limited f sampled finely
enough (``Sinusoid``, ``Fourier``), spectrally accurate for a smooth one.
"""

from __future__ import annotations

import equinox as eqx
import jax
import jax.numpy as jnp

from .constants import RELAXATION_P2, RELAXATION_SLIDING


class Relaxed(eqx.Module):
    """The relaxed drive of one period: ``(phi(t), r(t)) = relaxed(t)``, the force B's P2 shape follows and
    the sliding surface's rate (module docstring); ``shape``, ``rate``: their complex harmonics
    ``(..., K + 1)``, ``sum_k Re(c_k exp(i k nu t))``."""

    shape: jax.Array
    rate: jax.Array
    nu: jax.Array

    def __call__(self, t):
        phase = self._phase(t)
        return jnp.real(jnp.sum(self.shape * phase, axis=-1)), jnp.real(jnp.sum(self.rate * phase, axis=-1))

    def rate_integral(self, t):
        """``int_0^t r``: the sliding surface's displacement (the rate has no mean)."""
        k = jnp.arange(self.rate.shape[-1])
        per_harmonic = jnp.where(k == 0, 0.0, 1.0) / (1j * jnp.where(k == 0, 1, k) * self.nu)
        return jnp.real(jnp.sum(self.rate * per_harmonic * (self._phase(t) - 1), axis=-1))

    def _phase(self, t):
        return jnp.exp(1j * jnp.arange(self.shape.shape[-1]) * (self.nu * t))


def relax(samples, nu, eps) -> Relaxed:
    """``Relaxed`` from ``samples`` (n,) of f at ``t_j = j T/n`` over one period (frequency ``nu``, time
    constants ``kappa eps``). The Nyquist term of an even n is dropped: it has no phase to filter, and a
    band-limited f sampled finely enough has none."""
    n = samples.shape[-1]
    harmonics = jnp.fft.rfft(samples) / n
    k = jnp.arange(harmonics.shape[-1])
    weight = jnp.where(k == 0, 1.0, 2.0)  # f = c_0 + sum_{k >= 1} 2 Re(c_k e^{i k nu t})
    if n % 2 == 0:
        weight = weight.at[-1].set(0.0)
    omega = 1j * k * nu
    shape = harmonics * weight / (1 + omega * (float(RELAXATION_P2) * eps))
    rate = harmonics * weight * omega / (1 + omega * (float(RELAXATION_SLIDING) * eps))
    return Relaxed(shape, rate, jnp.asarray(nu))


def shape_gain(nu_eps):
    """``G(nu eps) = 1/(1 + (kappa_2 nu eps)^2)``: the leading-order swimming of the relaxing model over the
    quasi-static one for ``f = sin(nu t)`` at fixed L, ``Ubar = (3/16)(eps/L^2) G`` (docs/physics.md
    section 2.7)."""
    return 1 / (1 + (float(RELAXATION_P2) * nu_eps) ** 2)
