"""Anderson acceleration of a fixed-point iteration x = G(x) (Walker & Ni 2011, SIAM J. Numer. Anal. 49,
1715-1735; their "type II" form with mixing parameter 1)."""

from __future__ import annotations

import numpy as np


class Anderson:
    """Next iterate from the last ``memory`` pairs (x, G(x)): ``G(x) - dG gamma``, ``gamma`` the least-squares
    fit of the newest residual ``G(x) - x`` by the residual differences ``dF``."""

    def __init__(self, memory: int):
        self.memory = memory
        self._last = None
        self._dG: list[np.ndarray] = []
        self._dF: list[np.ndarray] = []

    def __call__(self, x: np.ndarray, gx: np.ndarray) -> np.ndarray:
        residual = gx - x
        if self._last is not None:
            last_gx, last_residual = self._last
            self._dG = [*self._dG, gx - last_gx][-self.memory :]
            self._dF = [*self._dF, residual - last_residual][-self.memory :]
        self._last = (gx, residual)
        if not self._dF or self.memory == 0:
            return gx
        dF, dG = np.stack(self._dF, axis=1), np.stack(self._dG, axis=1)
        gamma = np.linalg.lstsq(dF, residual, rcond=None)[0]
        return gx - dG @ gamma
