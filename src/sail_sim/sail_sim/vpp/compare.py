"""Cross-check of two polars of the same grid: relative speed deviation where the boat really moves.

The deviation of a cell is ``(b - a) / a`` with ``a`` the reference polar (the
equilibrium). Cells count where both converged and ``a`` exceeds
``min_speed_mps`` (0.3 m/s by default: below it a relative error means nothing).
A cell that converged in one polar only is listed as a disagreement.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sail_sim.vpp.errors import VppInputError
from sail_sim.vpp.result import PolarResult

MIN_SPEED_MPS = 0.3


@dataclass(frozen=True)
class Comparison:
    """Deviation grid (NaN where not compared) and its summary."""

    deviation: np.ndarray
    max_abs_deviation: float
    worst_tws_mps: float
    worst_twa_deg: float
    cells_compared: int
    converged_in_one_only: list[tuple[float, float]]
    min_speed_mps: float

    def summary(self) -> str:
        if self.cells_compared == 0:
            return "no cell to compare (no converged cell above the speed floor in both polars)"
        one = f"; {len(self.converged_in_one_only)} cell(s) converged in one method only" \
            if self.converged_in_one_only else ""
        return (f"largest deviation {100 * self.max_abs_deviation:.2f} % at TWS {self.worst_tws_mps:.2f} m/s, "
                f"TWA {self.worst_twa_deg:g} deg, over {self.cells_compared} cells above "
                f"{self.min_speed_mps:g} m/s{one}")


def compare(ref: PolarResult, other: PolarResult, min_speed_mps: float = MIN_SPEED_MPS) -> Comparison:
    """Compare ``other`` against ``ref`` (same grid)."""
    if ref.grid.shape != other.grid.shape or not (np.allclose(ref.grid.tws_mps, other.grid.tws_mps)
                                                   and np.allclose(ref.grid.twa_rad, other.grid.twa_rad)):
        raise VppInputError("compare: the two polars must have the same grid")
    a, b = ref.speed_mps, other.speed_mps
    both = np.isfinite(a) & np.isfinite(b)
    use = both & (a > min_speed_mps)
    dev = np.full(a.shape, math.nan)
    dev[use] = (b[use] - a[use]) / a[use]
    one = np.isfinite(a) ^ np.isfinite(b)
    ones = [(float(ref.grid.tws_mps[i]), float(ref.grid.twa_deg[j])) for i, j in zip(*np.nonzero(one), strict=True)]
    if not np.any(use):
        return Comparison(dev, math.nan, math.nan, math.nan, 0, ones, min_speed_mps)
    k = np.nanargmax(np.abs(dev))
    i, j = np.unravel_index(k, dev.shape)
    return Comparison(dev, float(abs(dev[i, j])), float(ref.grid.tws_mps[i]), float(ref.grid.twa_deg[j]),
                      int(np.count_nonzero(use)), ones, min_speed_mps)
