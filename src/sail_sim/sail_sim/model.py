"""The 4-DOF sailboat model (surge, sway, yaw, roll): forces, moments and state derivatives.

Frames: world ``map`` ENU; body FLU (x forward, y left, z up) about the centre of
mass, in the horizontal (yaw-only) body axes; heel ``phi`` is roll about x
(positive = starboard side down). SI units, radians.

State vector per boat (:data:`STATE_NAMES`)::

    [east_m, north_m, yaw_enu_rad, u_water_mps, v_water_mps, r_radps, heel_rad, p_radps]

``u_water, v_water`` are the body velocity relative to the (current-carried)
water. Kinematics (SEED_NOTES section 1): ``eta_dot = R(yaw) nu_r + v_current``.
Dynamics, with ``M = M_RB + M_A`` diagonal (``m11 = m - X_udot`` ...) and the
rigid-body plus added-mass Coriolis terms written in the relative velocity
(exact for an irrotational, slowly varying current; Fossen 2011, property 8.1)::

    m11 u_dot = X + m22 v r
    m22 v_dot = Y - m11 u r
    m33 r_dot = N - (m22 - m11) u v          (Munk moment)
    m44 p_dot = K                            (K includes the righting moment)

``tau = (X, Y, N, K)`` sums: the sail (finite wing in the apparent wind at its
centre of effort, with the yaw- and roll-rate terms, heeled), the keel and the
rudder (finite wings in the local water flow, heeled, including wave orbital
velocity), the hull (ITTC-57 friction + residuary resistance, cross-flow drag by
strips, linear low-speed damping), the hydrostatic righting moment and roll
damping, and the first-order Froude-Krylov wave force and yaw moment.
Everything here is numba-compiled and loops over the batch; N = 1 uses the same
code. :func:`derivatives` and :func:`body_forces` are the pure-function entry
points for the VPP.
"""

from __future__ import annotations

import math

import numpy as np

from sail_sim import kernel_cache
from sail_sim.delft import TABLE_LEN, heel_factor, table_lookup
from sail_sim.heel import righting_moment_nm
from sail_sim.hull import G_MPS2, GAUSS_W, GAUSS_X, crossflow_strip, resistance_n
from sail_sim.jit import njit
from sail_sim.sail import apparent_wind_at_ce, boom_angle_rad
from sail_sim.sailplan import N_AWA, N_SETS, set_force
from sail_sim.wing import wing_force_cs

kernel_cache.ensure_fresh()

STATE_NAMES = ("east_m", "north_m", "yaw_enu_rad", "u_water_mps", "v_water_mps", "r_radps", "heel_rad", "p_radps")
NX = len(STATE_NAMES)
IE, IN, IYAW, IU, IV, IR, IPHI, IP = range(NX)

# --- parameter vector layout (built by sail_sim.params.model_params) ---
P_M, P_M11, P_M22, P_M33, P_M44, P_RHOW, P_RHOA = range(7)
P_LWL, P_WET, P_FF, P_VOL, P_CRMAX, P_FNH, P_CREXP, P_CCF, P_TC = range(7, 16)
P_DU, P_DV, P_DR, P_DP, P_GM, P_HEEL = range(16, 22)
F_AREA, F_X, F_ARM, F_SLOPE, F_ARE, F_CD0, F_STALL, F_WIDTH, F_CDMAX, F_LUFF = range(10)
FOIL_LEN = 10
P_KEEL, P_RUDDER, P_SAIL = 22, 22 + FOIL_LEN, 22 + 2 * FOIL_LEN
P_RMAX, P_RRATE, P_SMAX, P_AMAX, P_ZH, P_FNHN, P_SMIN = range(22 + 3 * FOIL_LEN, 29 + 3 * FOIL_LEN)
_B = 29 + 3 * FOIL_LEN
# ORC-style sail plan (sail_sim.sailplan), DSYHS residuary resistance (sail_sim.delft), crew on the rail
(P_SPF, P_SET, P_REEF, P_HEFF, P_AOPT, P_AFLOOR, P_KSTALL, P_AREF0, P_AREF1, P_AREF2,
 P_RRF, P_VOLC, P_KRR, P_CREWM, P_CREWARM, P_HEELSPAN, P_CDW) = range(_B, _B + 17)
P_SPTAB = _B + 17
P_RRTAB = P_SPTAB + 2 * N_SETS * N_AWA
NP = P_RRTAB + 2 * TABLE_LEN
CREW_SWITCH_RAD = math.radians(2.0)
"""Heel over which the crew's moment changes side (a smooth tanh): they hike on whichever side is to windward."""

# --- force breakdown layout (out rows of forces_one) ---
FORCE_NAMES = (
    "X", "Y", "N", "K",
    "sail_X", "sail_Y", "sail_N", "sail_K",
    "keel_X", "keel_Y", "keel_N", "keel_K",
    "rudder_X", "rudder_Y", "rudder_N", "rudder_K",
    "hull_X", "hull_Y", "hull_N", "hull_K",
    "wave_X", "wave_Y", "wave_N",
    "awa_rad", "aws_mps", "sail_rad", "sail_alpha_rad", "keel_alpha_rad", "rudder_alpha_rad",
)
NF = len(FORCE_NAMES)
O_SAIL, O_KEEL, O_RUDDER, O_HULL, O_WAVE = 4, 8, 12, 16, 20
O_AWA, O_AWS, O_BOOM, O_SALPHA, O_KALPHA, O_RALPHA = 23, 24, 25, 26, 27, 28


@njit(cache=True)
def wave_depth_factors(wave: np.ndarray, P: np.ndarray) -> np.ndarray:
    """Orbital-velocity depth factors ``f(z)`` at the keel CE, the rudder CE and the hull strips (upright depths)."""
    out = np.ones(3)
    if wave[0] == 0.0:
        return out
    k = wave[2]
    h = wave[6]
    for i, z in enumerate((-P[P_KEEL + F_ARM], -P[P_RUDDER + F_ARM], P[P_ZH])):
        zz = min(z, 0.0)
        out[i] = math.cosh(k * (zz + h)) / math.sinh(k * h) if h > 0.0 else math.exp(k * zz)
    return out


@njit(cache=True, inline="always")
def _foil(P: np.ndarray, o: int, flow_x: float, flow_n: float, cos_te: float, sin_te: float, rho: float,
          c: float, s: float, z_arm: float, are_scale: float = 1.0) -> tuple[float, float, float, float, float]:
    """One wing's ``(X, Y, N, K, alpha)`` in body axes about the CM.

    ``c, s``: cosine and sine of the heel; ``z_arm``: span position of the CE along
    the mast-up axis (positive for the sail, negative for fins). The CE sits at
    ``(x, -z_arm sin(phi), z_arm cos(phi))``, so ``N = x Y - y X`` and ``K = -z_arm F_n``.
    ``are_scale`` multiplies the effective aspect ratio of the induced drag (``cos^2(phi)``
    for a fin whose effective span the heel reduces: the hull's mirror plane tilts away,
    Larsson and Eliasson, *Principles of Yacht Design*, sec. 6.6).
    """
    fx, fn, alpha = wing_force_cs(flow_x, flow_n, cos_te, sin_te, rho, P[o + F_AREA], P[o + F_SLOPE],
                                  P[o + F_ARE] * are_scale, P[o + F_CD0], P[o + F_STALL], P[o + F_WIDTH],
                                  P[o + F_CDMAX], P[o + F_LUFF])
    y = fn * c
    return fx, y, P[o + F_X] * y + z_arm * s * fx, -z_arm * fn, alpha


@njit(cache=True, inline="always")
def _fin(P: np.ndarray, o: int, cos_te: float, sin_te: float, c: float, s: float, u: float, v: float, r: float,
         p: float, ph0: float, kx: float, vamp: float, dbx: float, dby: float
         ) -> tuple[float, float, float, float, float]:
    """Keel or rudder in the local water flow: current removed, wave orbital velocity added.

    ``ph0`` is the wave phase at the CM, ``kx`` its gradient along body x (rad/m),
    ``vamp`` the orbital velocity amplitude at the fin's depth, ``(dbx, dby)`` the
    wave direction in body axes.
    """
    xf = P[o + F_X]
    zf = -P[o + F_ARM]
    obx = 0.0
    oby = 0.0
    if vamp != 0.0:
        vel = vamp * math.cos(ph0 + kx * xf)
        obx = vel * dbx
        oby = vel * dby
    fx_rel = -(u + r * zf * s - obx)
    fn_rel = -(c * (v + r * xf - oby) - p * zf)
    are_scale = c * c if P[P_HEELSPAN] > 0.5 else 1.0
    return _foil(P, o, fx_rel, fn_rel, cos_te, sin_te, P[P_RHOW], c, s, zf, are_scale)


@njit(cache=True, inline="always")
def _hull(P: np.ndarray, u: float, v: float, r: float, heel: float, cos_heel: float, p: float, c0: float, s0: float,
          kx: float,
          vamp: float, dbx: float, dby: float, wave_omega: float
          ) -> tuple[float, float, float, float, float, float, float]:
    """Hull ``(X, Y, N, K)`` and Froude-Krylov wave ``(X_w, Y_w, N_w)``, body axes.

    Resistance on the surge velocity relative to the mean orbital velocity; cross-flow
    drag on 4 Gauss strips, each with its own orbital velocity; linear low-speed
    damping; righting moment and roll damping; FK force ``rho A(x) du/dt`` per strip.
    ``c0, s0``: cosine and sine of the wave phase at the CM.
    """
    rho = P[P_RHOW]
    half = 0.5 * P[P_LWL]
    hy = 0.0
    hn = 0.0
    wxf = 0.0
    wyf = 0.0
    wnf = 0.0
    obx_mean = 0.0
    waves = vamp != 0.0
    ca = 1.0
    sa = 0.0
    cb = 1.0
    sb = 0.0
    if waves:
        # cos/sin of kx x_i: the Gauss stations come in +-x pairs (x_3 = -x_0, x_2 = -x_1)
        ca = math.cos(kx * half * GAUSS_X[0])
        sa = math.sin(kx * half * GAUSS_X[0])
        cb = math.cos(kx * half * GAUSS_X[1])
        sb = math.sin(kx * half * GAUSS_X[1])
    aamp = vamp * wave_omega
    for i in range(4):
        xi = half * GAUSS_X[i]
        wi = half * GAUSS_W[i]
        oby = 0.0
        if waves:
            if i == 0:
                cd, sd = ca, sa
            elif i == 1:
                cd, sd = cb, sb
            elif i == 2:
                cd, sd = cb, -sb
            else:
                cd, sd = ca, -sa
            vel = vamp * (c0 * cd - s0 * sd)
            acc = aamp * (s0 * cd + c0 * sd)
            obx_mean += vel * dbx * wi / (2.0 * half)
            oby = vel * dby
            fk = rho * P[P_AMAX] * (1.0 - (xi / half) ** 2) * acc * wi
            wxf += fk * dbx
            wyf += fk * dby
            wnf += fk * dby * xi
        fy, fn = crossflow_strip(v - oby, xi, r, wi, rho, P[P_CCF], P[P_TC])
        hy += fy
        hn += fn
    uh = u - obx_mean
    res = resistance_n(uh, rho, P[P_LWL], P[P_WET], P[P_FF], P[P_VOL], P[P_CRMAX], P[P_FNHN], P[P_CREXP])
    if P[P_RRF] > 0.5:  # DSYHS residuary resistance, upright plus the heel delta (sail_sim.delft)
        fn = abs(uh) / math.sqrt(G_MPS2 * P[P_LWL])
        rr = table_lookup(P, P_RRTAB, fn) + heel_factor(heel) * table_lookup(P, P_RRTAB + TABLE_LEN, fn)
        res += rho * G_MPS2 * P[P_VOLC] * P[P_KRR] * rr
    hx = -res * (1.0 if uh > 0.0 else -1.0 if uh < 0.0 else 0.0) - P[P_DU] * u
    hk = righting_moment_nm(heel, P[P_M] - P[P_CREWM], P[P_GM]) - P[P_DP] * p
    if P[P_CREWM] > 0.0:  # crew on the windward rail: lever arm cos(phi), side follows the heel
        hk -= P[P_CREWM] * G_MPS2 * P[P_CREWARM] * cos_heel * math.tanh(heel / CREW_SWITCH_RAD)
    return hx, hy - P[P_DV] * v, hn - P[P_DR] * r, hk, wxf, wyf, wnf


@njit(cache=True, inline="always")
def controls(rudder: float, sheet: float, P: np.ndarray) -> tuple[float, float, float, float, float]:
    """``(cos, sin)`` of the rudder angle, the effective sheet limit and its ``(cos, sin)``.

    The sheet limit is saturated to ``[sheet_min, sheet_max]``: the rig cannot be
    sheeted closer to the centreline than its sheeting angle (the headsail lead).
    """
    sl = min(max(sheet, P[P_SMIN]), P[P_SMAX])
    return math.cos(rudder), math.sin(rudder), sl, math.cos(sl), math.sin(sl)


@njit(cache=True, inline="always")
def forces_one(
    east: float, north: float, yaw: float, u: float, v: float, r: float, heel: float, p: float,
    cos_r: float, sin_r: float, sheet_lim: float, cos_s: float, sin_s: float,
    wind_e: float, wind_n: float, cur_e: float, cur_n: float,
    wave: np.ndarray, wdf: np.ndarray, t: float, P: np.ndarray, full: bool, out: np.ndarray,
) -> tuple[float, float, float, float]:
    """All forces and moments on one boat (body FLU, N and N m) into ``out``.

    The controls come as :func:`controls` gives them (trigonometry done once per
    step). With ``full`` ``out`` receives the totals ``(X, Y, N, K)`` and the whole breakdown of
    :data:`FORCE_NAMES`; without, nothing (the totals are returned either way). ``wdf`` is
    :func:`wave_depth_factors`.
    """
    return forces_cs(east, north, math.cos(yaw), math.sin(yaw), u, v, r, heel, math.cos(heel), math.sin(heel), p,
                     cos_r, sin_r, sheet_lim, cos_s, sin_s, wind_e, wind_n, cur_e, cur_n, wave, wdf, t, P, full, out)


@njit(cache=True, inline="always")
def forces_cs(
    east: float, north: float, cy: float, sy: float, u: float, v: float, r: float, heel: float, c: float, s: float,
    p: float, cos_r: float, sin_r: float, sheet_lim: float, cos_s: float, sin_s: float,
    wind_e: float, wind_n: float, cur_e: float, cur_n: float,
    wave: np.ndarray, wdf: np.ndarray, t: float, P: np.ndarray, full: bool, out: np.ndarray,
) -> tuple[float, float, float, float]:
    """:func:`forces_one` with the yaw's (``cy, sy``) and the heel's (``c, s``) cosine and sine given.

    For callers that need them too (:func:`deriv_one`): each is computed once per evaluation. Returns
    the totals ``(X, Y, N, K)``; ``out`` receives them and the breakdown with ``full`` only, so that an
    evaluation without it writes no memory (what lets a loop over boats vectorise, :mod:`sail_sim.vector`).
    """
    # true wind and current in body axes
    wx = cy * wind_e + sy * wind_n
    wy = -sy * wind_e + cy * wind_n
    ug = u + cy * cur_e + sy * cur_n
    vg = v - sy * cur_e + cy * cur_n
    # --- sail: apparent wind at the CE in the heeled sail plane; the boom trails it up to the sheet limit
    o = P_SAIL
    zs = P[o + F_ARM]
    ax, an = apparent_wind_at_ce(wx, wy, ug, vg, r, p, c, s, P[o + F_X], zs)
    sp = math.sqrt(ax * ax + an * an)
    luff = sp > 0.0 and -ax >= sp * cos_s  # the free boom angle is inside the sheet limit
    if P[P_SPF] > 0.5:  # ORC-style sail plan (sail_sim.sailplan): the current set, reefed
        sset = int(P[P_SET])
        reef = P[P_REEF]
        zr = zs * reef
        sfx, sfn, salpha = set_force(ax, an, sheet_lim, c, P, P_SPTAB + 2 * N_AWA * sset, P[P_RHOA],
                                     P[P_AREF0 + sset] * reef * reef, P[P_HEFF] * reef, P[P_SMIN], P[P_SMAX],
                                     P[P_AOPT], P[P_AFLOOR], P[P_KSTALL], P[P_CDW], P[o + F_LUFF])
        sX = sfx
        sY = sfn * c
        sN = P[o + F_X] * sY + zr * s * sfx
        sK = -zr * sfn
    else:
        if luff:
            cb, sb = -ax / sp, an / sp  # the chord lies along the flow
        else:
            cb = cos_s
            sb = sin_s if an >= 0.0 else -sin_s
        sX, sY, sN, sK, salpha = _foil(P, o, ax, an, cb, sb, P[P_RHOA], c, s, zs)
        if an == 0.0 and not luff:  # dead astern: either side is as likely, so the side forces cancel out
            sY = 0.0
            sN = zs * s * sX
            sK = 0.0
    # --- waves: phase at the CM and its gradient along the body axis
    ph0 = 0.0
    kx = 0.0
    dbx = 0.0
    dby = 0.0
    w_om = wave[1]
    amp_om = wave[0] * w_om
    if wave[0] != 0.0:
        ph0 = wave[2] * (wave[3] * east + wave[4] * north) - w_om * t + wave[5]
        kx = wave[2] * (wave[3] * cy + wave[4] * sy)
        dbx = cy * wave[3] + sy * wave[4]
        dby = -sy * wave[3] + cy * wave[4]
    # --- keel and rudder
    kX, kY, kN, kK, kalpha = _fin(P, P_KEEL, 1.0, 0.0, c, s, u, v, r, p, ph0, kx, amp_om * wdf[0], dbx, dby)
    rX, rY, rN, rK, ralpha = _fin(P, P_RUDDER, cos_r, sin_r, c, s, u, v, r, p, ph0, kx,
                                  amp_om * wdf[1], dbx, dby)
    # --- hull and waves
    c0 = math.cos(ph0) if wave[0] != 0.0 else 1.0
    s0 = math.sin(ph0) if wave[0] != 0.0 else 0.0
    hX, hY, hN, hK, wX, wY, wN = _hull(P, u, v, r, heel, c, p, c0, s0, kx, amp_om * wdf[2], dbx, dby, w_om)
    tX = sX + kX + rX + hX + wX
    tY = sY + kY + rY + hY + wY
    tN = sN + kN + rN + hN + wN
    tK = sK + kK + rK + hK
    if full:
        out[0] = tX
        out[1] = tY
        out[2] = tN
        out[3] = tK
        vals = (sX, sY, sN, sK, kX, kY, kN, kK, rX, rY, rN, rK, hX, hY, hN, hK, wX, wY, wN)
        for j in range(19):
            out[4 + j] = vals[j]
        out[O_AWA] = math.atan2(-an, -ax)
        out[O_AWS] = sp
        if luff or P[P_SPF] > 0.5:
            out[O_BOOM] = boom_angle_rad(ax, an, sheet_lim)
        else:
            out[O_BOOM] = sheet_lim if an >= 0.0 else -sheet_lim
        out[O_SALPHA] = salpha
        out[O_KALPHA] = kalpha
        out[O_RALPHA] = ralpha
    return tX, tY, tN, tK


@njit(cache=True, inline="always")
def deriv_values(east: float, north: float, yaw: float, u: float, v: float, r: float, heel: float, p: float,
                 cos_r: float, sin_r: float, sheet_lim: float, cos_s: float, sin_s: float, wind_e: float, wind_n: float,
                 cur_e: float, cur_n: float, wave: np.ndarray, wdf: np.ndarray, t: float, P: np.ndarray,
                 fbuf: np.ndarray) -> tuple[float, float, float, float, float, float, float, float]:
    """State derivative of one boat (layout :data:`STATE_NAMES`) from its state values; writes no memory.

    ``fbuf`` is not written (:func:`forces_cs` without ``full``): any float array. The controls are
    :func:`controls` of the rudder angle and sheet limit.
    """
    cy = math.cos(yaw)
    sy = math.sin(yaw)
    X, Y, N, K = forces_cs(east, north, cy, sy, u, v, r, heel, math.cos(heel), math.sin(heel), p, cos_r, sin_r,
                           sheet_lim, cos_s, sin_s, wind_e, wind_n, cur_e, cur_n, wave, wdf, t, P, False, fbuf)
    m11 = P[P_M11]
    m22 = P[P_M22]
    heel_on = P[P_HEEL] > 0.5
    return (cy * u - sy * v + cur_e, sy * u + cy * v + cur_n, r, (X + m22 * v * r) / m11, (Y - m11 * u * r) / m22,
            (N - (m22 - m11) * u * v) / P[P_M33], p if heel_on else 0.0, K / P[P_M44] if heel_on else 0.0)


@njit(cache=True, inline="always")
def deriv_one(x: np.ndarray, cos_r: float, sin_r: float, sheet_lim: float, cos_s: float, sin_s: float,
              wind_e: float, wind_n: float, cur_e: float, cur_n: float, wave: np.ndarray, wdf: np.ndarray,
              t: float, P: np.ndarray, fbuf: np.ndarray, dx: np.ndarray) -> None:
    """State derivative of one boat into ``dx`` (layout :data:`STATE_NAMES`): :func:`deriv_values` of ``x``.

    ``fbuf`` is not written (any float array). The controls are :func:`controls` of the rudder angle and
    sheet limit.
    """
    d = deriv_values(x[IE], x[IN], x[IYAW], x[IU], x[IV], x[IR], x[IPHI], x[IP], cos_r, sin_r, sheet_lim, cos_s,
                     sin_s, wind_e, wind_n, cur_e, cur_n, wave, wdf, t, P, fbuf)
    for j in range(NX):
        dx[j] = d[j]


@njit(cache=True)
def batch_derivatives(state: np.ndarray, rudder: np.ndarray, sheet: np.ndarray, wind: np.ndarray,
                      current: np.ndarray, wave: np.ndarray, t: float, P: np.ndarray, out: np.ndarray) -> None:
    """:func:`deriv_one` over a batch: ``state`` (N, NX) -> ``out`` (N, NX)."""
    fbuf = np.empty(NF)
    wdf = wave_depth_factors(wave, P)
    for i in range(state.shape[0]):
        cr, sr, sl, cs, ss = controls(rudder[i], sheet[i], P)
        deriv_one(state[i], cr, sr, sl, cs, ss, wind[i, 0], wind[i, 1], current[i, 0], current[i, 1],
                  wave, wdf, t, P, fbuf, out[i])


@njit(cache=True)
def batch_forces(state: np.ndarray, rudder: np.ndarray, sheet: np.ndarray, wind: np.ndarray,
                 current: np.ndarray, wave: np.ndarray, t: float, P: np.ndarray, out: np.ndarray) -> None:
    """:func:`forces_one` (full breakdown) over a batch: ``state`` (N, NX) -> ``out`` (N, NF)."""
    wdf = wave_depth_factors(wave, P)
    for i in range(state.shape[0]):
        x = state[i]
        cr, sr, sl, cs, ss = controls(rudder[i], sheet[i], P)
        forces_one(x[IE], x[IN], x[IYAW], x[IU], x[IV], x[IR], x[IPHI], x[IP], cr, sr, sl, cs, ss,
                   wind[i, 0], wind[i, 1], current[i, 0], current[i, 1], wave, wdf, t, P, True, out[i])
