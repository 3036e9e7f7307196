"""The one compiled lookup of uniformly spaced tables: linear interpolation at a fractional index.

Used by the DSYHS residuary-resistance table (:mod:`sail_sim.delft`, on the Froude number) and the
sail-set coefficient tables (:mod:`sail_sim.sailplan`, on the apparent wind angle in degrees).
"""

from __future__ import annotations

import numpy as np

from sail_sim import kernel_cache
from sail_sim.jit import njit

kernel_cache.ensure_fresh()


@njit(cache=True, inline="always")
def lerp_table(table: np.ndarray, start: int, length: int, x: float) -> float:
    """Linear interpolation of ``table[start:start + length]`` at the fractional index ``x``.

    ``x`` is clamped to ``[0, length - 1]``: below the first entry the first value, past the last
    the last value (flat ends). The caller turns its abscissa into an index (``(a - a0) / step``).
    """
    xi = min(max(x, 0.0), float(length - 1))
    i = int(xi)
    if i >= length - 1:
        return float(table[start + length - 1])
    f = xi - i
    return float((1.0 - f) * table[start + i] + f * table[start + i + 1])
