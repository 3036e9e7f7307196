"""Residuary resistance of the canoe body from the Delft Systematic Yacht Hull Series (DSYHS), upright and heeled.

Units SI; Froude number ``Fn = u / sqrt(g LWL)``. The regressions are those of
Keuning, J.A. and Sonnenberg, U.B. (1998), *Approximation of the hydrodynamic
forces on a sailing yacht based on the 'Delft Systematic Yacht Hull Series'*,
15th International HISWA Symposium, Amsterdam (also quoted in Larsson and
Eliasson, *Principles of Yacht Design*, 4th ed., ch. 5 and 7):

- upright, per unit weight of the canoe body (their eq. 1, Series 4 fit)::

    R_rh / (rho g Vc) = a0 + (a1 LCB/LWL + a2 Cp + a3 Vc^(2/3)/Aw + a4 BWL/LWL) Vc^(1/3)/LWL
                           + (a5 Vc^(2/3)/Sc + a6 LCB/LCF + a7 (LCB/LWL)^2 + a8 Cp^2) Vc^(1/3)/LWL

  with ``a0..a8`` tabulated at Fn 0.10 ... 0.60 (:data:`KS98_UPRIGHT`);
- the change at 20 deg heel (their eq. 3), per unit weight::

    dR_rh(20) / (rho g Vc) = 1e-3 (u0 + u1 LWL/BWL + u2 BWL/Tc + u3 (BWL/Tc)^2 + u4 LCB + u5 LCB^2)

  (LCB in % of LWL from mid-ship, forward positive), scaled to any heel by
  ``6 phi^1.7`` (phi in rad), their eq. 4.

Between the tabulated Froude numbers the values are interpolated linearly;
below 0.10 the curve goes to zero as ``Fn^4`` (negligible wave-making), above
0.60 it is extended with the last slope. Negative regression values (the fit
dips below zero at low Fn for some hulls) are clipped to zero. The kernel
interpolates one per-boat table on a uniform Fn grid (:func:`rr_table`), so the
hot path costs one lookup. The validity range of the series
(:data:`DSYHS_RANGE`) is what ``sailbot boat derive`` checks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sail_sim import kernel_cache
from sail_sim.jit import njit
from sail_sim.tables import lerp_table

kernel_cache.ensure_fresh()

FN_TABLE = (0.10, 0.15, 0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.55, 0.60)
"""Froude numbers of the Keuning & Sonnenberg (1998) upright coefficients."""

# a0 ... a8 at each Fn of FN_TABLE (Keuning & Sonnenberg 1998, table 1)
KS98_UPRIGHT = np.array([
    [-0.0014, 0.0403, 0.0470, -0.0227, -0.0119, 0.0061, -0.0086, -0.0307, -0.0553],
    [0.0004, -0.1808, 0.1793, -0.0004, 0.0097, 0.0118, -0.0055, 0.1721, -0.1728],
    [0.0014, -0.1071, 0.0637, 0.0090, 0.0153, 0.0011, 0.0012, 0.1021, -0.0648],
    [0.0027, 0.0463, -0.1263, 0.0150, 0.0274, -0.0299, 0.0110, -0.0595, 0.1220],
    [0.0056, -0.8005, 0.4891, 0.0269, 0.0519, -0.0313, 0.0292, 0.7314, -0.3619],
    [0.0032, -0.1011, -0.0813, -0.0382, 0.0320, -0.1481, 0.0837, 0.0223, 0.1587],
    [-0.0064, 2.3095, -1.5152, 0.0751, -0.0858, -0.5349, 0.1715, -2.4550, 1.1865],
    [-0.0171, 3.4017, -1.9862, 0.3242, -0.1450, -0.8043, 0.2952, -3.5284, 1.3575],
    [-0.0201, 7.1576, -6.3304, 0.5829, 0.1630, -0.3966, 0.5023, -7.1579, 5.2534],
    [0.0495, 1.5618, -6.0661, 0.8641, 1.1702, 1.7610, 0.9176, -2.1191, 5.4281],
    [0.0808, -5.3233, -1.1513, 0.9663, 1.6084, 2.7459, 0.8491, 4.7129, 1.1089],
])

FN_HEEL_TABLE = (0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.55)
# u0 ... u5 at each Fn of FN_HEEL_TABLE (Keuning & Sonnenberg 1998, table 3)
KS98_HEEL20 = np.array([
    [-0.0268, -0.0014, -0.0057, 0.0016, -0.0070, -0.0017],
    [0.6628, -0.0632, -0.0699, 0.0069, 0.0459, -0.0004],
    [1.6433, -0.2144, -0.1640, 0.0199, -0.0540, -0.0268],
    [-0.8659, -0.0354, 0.2226, 0.0188, -0.5800, -0.1133],
    [-3.2715, 0.1372, 0.5547, 0.0268, -1.0064, -0.2026],
    [-0.1976, -0.1480, -0.6593, 0.1862, -0.7489, -0.1648],
    [1.5873, -0.3749, -0.7105, 0.2146, -0.4818, -0.1174],
])

DSYHS_RANGE = {
    "lwl_bwl": (2.73, 5.0),
    "bwl_tc": (2.46, 19.38),
    "lwl_vol": (4.34, 8.5),
    "cp": (0.52, 0.60),
    "lcb": (0.500, 0.582),
}
"""Parameter ranges of the DSYHS models behind the regressions (Keuning & Sonnenberg 1998)."""

TABLE_DFN = 0.01
"""Spacing of the per-boat Froude-number table used by the kernel."""
TABLE_FN_MAX = 0.80
"""Last Froude number of the per-boat table (extrapolated linearly past 0.60)."""
TABLE_LEN = round(TABLE_FN_MAX / TABLE_DFN) + 1


@dataclass(frozen=True, slots=True)
class CanoeBody:
    """The DSYHS hull parameters of a canoe body (SI; ``lcb``/``lcf`` are fractions of LWL from the bow)."""

    lwl_m: float
    bwl_m: float
    tc_m: float
    volume_m3: float
    waterplane_m2: float
    wetted_m2: float
    cp: float
    lcb: float
    lcf: float


def upright_rr_per_weight(hull: CanoeBody) -> np.ndarray:
    """``R_rh / (rho g Vc)`` at each Fn of :data:`FN_TABLE` (Keuning & Sonnenberg 1998, eq. 1)."""
    v13 = hull.volume_m3 ** (1.0 / 3.0)
    v23 = v13 * v13
    s = v13 / hull.lwl_m
    a = KS98_UPRIGHT
    out = (a[:, 0] + (a[:, 1] * hull.lcb + a[:, 2] * hull.cp + a[:, 3] * v23 / hull.waterplane_m2
                      + a[:, 4] * hull.bwl_m / hull.lwl_m) * s
           + (a[:, 5] * v23 / hull.wetted_m2 + a[:, 6] * hull.lcb / hull.lcf + a[:, 7] * hull.lcb**2
              + a[:, 8] * hull.cp**2) * s)
    return np.asarray(np.maximum(out, 0.0), dtype=float)


def heel20_drr_per_weight(hull: CanoeBody) -> np.ndarray:
    """``dR_rh(20 deg) / (rho g Vc)`` at each Fn of :data:`FN_HEEL_TABLE` (Keuning & Sonnenberg 1998, eq. 3)."""
    lcb_pct = (0.5 - hull.lcb) * 100.0  # % of LWL forward of mid-ship (negative: aft)
    bt = hull.bwl_m / hull.tc_m
    u = KS98_HEEL20
    out = 1e-3 * (u[:, 0] + u[:, 1] * hull.lwl_m / hull.bwl_m + u[:, 2] * bt + u[:, 3] * bt * bt
                  + u[:, 4] * lcb_pct + u[:, 5] * lcb_pct**2)
    return np.asarray(np.maximum(out, 0.0), dtype=float)


def _resample(fn_pts: tuple[float, ...], vals: np.ndarray, low_power: float) -> np.ndarray:
    """Values on the kernel's uniform grid: ``Fn^low_power`` ramp below the first point, linear past the last."""
    fn = np.arange(TABLE_LEN) * TABLE_DFN
    x = np.asarray(fn_pts)
    out = np.interp(fn, x, vals)
    lo = fn < x[0]
    out[lo] = vals[0] * (fn[lo] / x[0]) ** low_power
    slope = (vals[-1] - vals[-2]) / (x[-1] - x[-2])
    hi = fn > x[-1]
    out[hi] = vals[-1] + max(slope, 0.0) * (fn[hi] - x[-1])
    return np.asarray(np.maximum(out, 0.0), dtype=float)


def rr_table(hull: CanoeBody) -> tuple[np.ndarray, np.ndarray]:
    """Per-boat tables on ``Fn = k TABLE_DFN``: upright ``R_rh/(rho g Vc)`` and the 20-deg heel delta (same unit)."""
    up = _resample(FN_TABLE, upright_rr_per_weight(hull), 4.0)
    heel = _resample(FN_HEEL_TABLE, heel20_drr_per_weight(hull), 4.0)
    return up, heel


@njit(cache=True, inline="always")
def table_lookup(table: np.ndarray, start: int, fn: float) -> float:
    """Linear interpolation of ``table[start:start + TABLE_LEN]`` at Froude number ``fn`` (>= 0; flat past the end).

    The table starts at Fn 0, where the residuary resistance is 0 (:func:`rr_table`), so Fn <= 0 gives 0.
    """
    return lerp_table(table, start, TABLE_LEN, fn / TABLE_DFN)


@njit(cache=True, inline="always")
def heel_factor(heel_rad: float) -> float:
    """Scaling of the 20-deg heel resistance delta to heel ``phi``: ``6 |phi|^1.7`` (Keuning & Sonnenberg 1998)."""
    a = abs(heel_rad)
    if a <= 0.0:
        return 0.0
    return 6.0 * math.exp(1.7 * math.log(a))


def in_range(hull: CanoeBody) -> dict[str, tuple[float, tuple[float, float]]]:
    """The hull's DSYHS parameters with their allowed ranges (for the derive-time checks)."""
    return {
        "lwl_bwl": (hull.lwl_m / hull.bwl_m, DSYHS_RANGE["lwl_bwl"]),
        "bwl_tc": (hull.bwl_m / hull.tc_m, DSYHS_RANGE["bwl_tc"]),
        "lwl_vol": (hull.lwl_m / hull.volume_m3 ** (1.0 / 3.0), DSYHS_RANGE["lwl_vol"]),
    }
