"""What the simulator shows, for a whole batch in one compiled pass (:meth:`sail_sim.simulator.Simulator.outputs`).

:func:`batch_outputs` evaluates the full force breakdown once per boat (:func:`sail_sim.model.forces_cs`)
and, from its totals, the state derivative the way :func:`sail_sim.model.deriv_one` does, then the
observables: velocity over ground (ENU and body), speed and course over ground, the kinematic
acceleration in body axes, apparent wind, boom, sheet, rudder, true wind and current. The same
operations as the NumPy code they replace, so the values are bit-identical.

Columns of the (N, :data:`NO`) output (ENU world, FLU body, SI, rad): :data:`OUTPUT_COLUMNS`.
"""

from __future__ import annotations

import math

import numpy as np

from sail_sim import kernel_cache
from sail_sim.jit import njit
from sail_sim.model import (
    IE,
    IN,
    IP,
    IPHI,
    IR,
    IU,
    IV,
    IYAW,
    NF,
    O_AWA,
    O_AWS,
    O_BOOM,
    P_M11,
    P_M22,
    controls,
    forces_cs,
    wave_depth_factors,
)

kernel_cache.ensure_fresh()

OUTPUT_COLUMNS = ("east_m", "north_m", "yaw_enu_rad", "u_water_mps", "v_water_mps", "u_ground_mps",
                  "v_ground_mps", "r_radps", "heel_rad", "p_radps", "vel_ground_e_mps", "vel_ground_n_mps",
                  "sog_mps", "cog_enu_rad", "awa_rad", "aws_mps", "sail_rad", "sheet_rad", "rudder_rad",
                  "true_wind_e_mps", "true_wind_n_mps", "current_e_mps", "current_n_mps", "accel_x_mps2",
                  "accel_y_mps2")
"""Columns of :func:`batch_outputs` (see :class:`sail_sim.simulator.SimOutputs` for their meaning)."""
NO = len(OUTPUT_COLUMNS)
(C_E, C_N, C_YAW, C_U, C_V, C_UG, C_VG, C_R, C_HEEL, C_P, C_VE, C_VN, C_SOG, C_COG, C_AWA, C_AWS, C_SAIL,
 C_SHEET, C_RUDDER, C_WE, C_WN, C_CE, C_CN, C_AX, C_AY) = range(NO)


@njit(cache=True)
def batch_outputs(state: np.ndarray, rudder: np.ndarray, sheet: np.ndarray, wind: np.ndarray,
                  current: np.ndarray, wave: np.ndarray, t: float, P: np.ndarray, out: np.ndarray) -> None:
    """The observables of every boat (``state`` (N, NX), actual ``rudder`` and ``sheet`` (N,)) into ``out`` (N, NO)."""
    fbuf = np.empty(NF)
    wdf = wave_depth_factors(wave, P)
    m11 = P[P_M11]
    m22 = P[P_M22]
    for i in range(state.shape[0]):
        x = state[i]
        cr, sr, sl, cs, ss = controls(rudder[i], sheet[i], P)
        we = wind[i, 0]
        wn = wind[i, 1]
        ce = current[i, 0]
        cn = current[i, 1]
        cy = math.cos(x[IYAW])
        sy = math.sin(x[IYAW])
        heel = x[IPHI]
        forces_cs(x[IE], x[IN], cy, sy, x[IU], x[IV], x[IR], heel, math.cos(heel), math.sin(heel), x[IP], cr, sr, sl,
                  cs, ss, we, wn, ce, cn, wave, wdf, t, P, True, fbuf)
        u = x[IU]
        v = x[IV]
        r = x[IR]
        de = cy * u - sy * v + ce  # as deriv_one
        dn = sy * u + cy * v + cn
        du = (fbuf[0] + m22 * v * r) / m11
        dv = (fbuf[1] - m11 * u * r) / m22
        o = out[i]
        o[C_E] = x[IE]
        o[C_N] = x[IN]
        o[C_YAW] = x[IYAW]
        o[C_U] = u
        o[C_V] = v
        o[C_UG] = cy * de + sy * dn
        o[C_VG] = -sy * de + cy * dn
        o[C_R] = r
        o[C_HEEL] = x[IPHI]
        o[C_P] = x[IP]
        o[C_VE] = de
        o[C_VN] = dn
        o[C_SOG] = math.hypot(de, dn)
        o[C_COG] = math.atan2(dn, de)
        o[C_AWA] = fbuf[O_AWA]
        o[C_AWS] = fbuf[O_AWS]
        o[C_SAIL] = fbuf[O_BOOM]
        o[C_SHEET] = sheet[i]
        o[C_RUDDER] = rudder[i]
        o[C_WE] = we
        o[C_WN] = wn
        o[C_CE] = ce
        o[C_CN] = cn
        o[C_AX] = du - r * v
        o[C_AY] = dv + r * u
