"""Water-current fields (world ENU, m/s, the velocity the water moves with).

- :class:`UniformCurrent`: one vector everywhere.
- :class:`StationCurrent`: a weighted average of the ``nearest`` station points
  (paper 2: the two nearest database points), by inverse distance (power 2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sail_sim.wind import inverse_distance_weights


@dataclass(frozen=True)
class UniformCurrent:
    """A uniform, steady current: ENU velocity (m/s)."""

    ve_mps: float = 0.0
    vn_mps: float = 0.0

    def velocity(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray) -> np.ndarray:
        """Current ENU velocity (m/s) at N positions: (N, 2)."""
        out = np.empty((np.shape(np.atleast_1d(east_m))[0], 2))
        out[:, 0] = self.ve_mps
        out[:, 1] = self.vn_mps
        return out


@dataclass(frozen=True)
class StationCurrent:
    """Current known at station points, blended by inverse distance over the ``nearest`` of them."""

    east_m: np.ndarray
    north_m: np.ndarray
    ve_mps: np.ndarray
    vn_mps: np.ndarray
    nearest: int = 2

    def velocity(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray) -> np.ndarray:
        """Current ENU velocity (m/s) at N positions: (N, 2)."""
        w = inverse_distance_weights(np.atleast_1d(east_m), np.atleast_1d(north_m), self.east_m, self.north_m,
                                     nearest=self.nearest)
        return np.stack([w @ self.ve_mps, w @ self.vn_mps], axis=1)
