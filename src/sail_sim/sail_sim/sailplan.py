"""The sail plan: per-sail lift and drag coefficients against apparent wind angle, combined into one set (ORC style).

Frames and units: the apparent flow ``(w_x, w_n)`` is in the heeled sail plane
(body x forward, n the sail plane's normal, + port), m/s; angles in rad, tables
in degrees of apparent wind angle (AWA, 0 = head to wind, 180 = dead astern).

**Coefficients.** Each sail has a maximum-lift curve ``C_L(AWA)`` and a profile
(parasitic) drag curve ``C_Dp(AWA)`` at optimum trim: the ORC VPP 2013 tables
("MAIN_HIGH", "JIB_HIGH", "S_SPINNAKER", "A_SPINNAKER on centreline"; ORC VPP
Documentation 2013, section 6 and its appendix), resampled to 1 deg with a
monotone cubic (PCHIP). A sail set (main + headsail, main + spinnaker, or the
main alone while a spinnaker goes up or down) combines them weighted by area
(ORC VPP 2013 eq. 36-37)::

    C_L = sum A_i C_L,i / A_ref,   C_Dp = sum A_i C_Dp,i / A_ref,   A_ref = sum A_i

and adds the induced drag of the rig, with the effective span ``h_eff``
reduced by heel (Larsson and Eliasson, *Principles of Yacht Design*, 4th ed.,
sec. 8.5; ORC VPP 2013 eq. 38-39)::

    C_Di = min(C_L^2 A_ref / (pi (h_eff cos(phi))^2), |C_L|)

(the induced angle at most 45 deg: the span formula is unbounded at a knock-down, phi -> 90 deg)

**Trim.** The simulator's command is the sheet limit (:mod:`sail_sim.sail`).
The boom weathervanes up to the limit, so the angle of attack of the set is
``alpha = AWA - delta`` with ``delta = min(AWA, sheet)``. The optimum angle of
attack is ``alpha_o = max(alpha_opt, AWA - sheet_max)`` (the boom against its stop
downwind leaves a larger one, which the ORC tables at those AWA already hold); the
ORC "flat" depowering variable is then the trim fraction
``t = (alpha - luff) / (alpha_o - luff)``, where ``luff`` (the boat file's
``sail.luff``) is the band of small angles in which the cloth luffs and gives no lift.
The rig cannot be sheeted closer than ``sheet_min``, so when pinching
(``AWA < sheet_min + alpha_opt``) the set works below its optimum, ``t < 1``::

    flat = t (2 - t)                      t <= 1  (eased: lift and induced drag fall, ORC flat; the cloth
                                                   luffs for alpha <= luff, t <= 0: no lift)
    e = t - 1 > 0  (over-sheeted, the set stalls towards a flat plate, g = 1 / (1 + e^2)):
                   C_L = g C_L,max + (1 - g) C_Dfp sin(alpha) cos(alpha),
                   C_Dp = g C_Dp + (1 - g) max(C_Dfp sin(alpha)^2, C_Dp)

so ``C_L = flat C_L,max`` when eased, ``C_Di`` falls as ``flat^2`` (ORC VPP 2013 eq. 40);
an over-sheeted set blends into a flat plate of normal-force coefficient ``C_Dfp`` (``k_stall``,
Viterna and Corrigan's 1.2; Viterna and Corrigan 1982): a stalled sail still pulls, its lift does
not drop to zero, and its separated-flow drag grows towards ``C_Dfp sin^2(alpha)``, so it is slower
than the optimum trim and its forces stay bounded;
plus the windage of hull, mast and rigging as a constant drag coefficient on the
set's area along the apparent flow (ORC VPP 2013 sec. 6.4; Larsson and Eliasson
sec. 8.6)
and a sheet eased until the boom trails the wind gives no lift. The VPP
optimises the sheet, hence the flat; reefing (ORC "reef") scales the areas by
``reef^2`` and the span and heeling arm by ``reef`` (Larsson and Eliasson
sec. 8.5), a per-boat state like the sail set.
"""

from __future__ import annotations

import functools
import json
import math
from pathlib import Path

import numpy as np

from sail_sim import kernel_cache
from sail_sim.jit import njit
from sail_sim.tables import lerp_table

kernel_cache.ensure_fresh()

# ORC VPP 2013 sail coefficient tables at optimum trim: AWA (deg), C_L, C_Dp
ORC_TABLES: dict[str, tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]] = {
    "main": ((0.0, 7.0, 9.0, 12.0, 28.0, 60.0, 90.0, 120.0, 150.0, 180.0),
             (0.000, 0.948, 1.138, 1.250, 1.427, 1.269, 1.125, 0.838, 0.296, -0.112),
             (0.034, 0.017, 0.015, 0.015, 0.026, 0.113, 0.383, 0.969, 1.316, 1.345)),
    "jib": ((7.0, 15.0, 20.0, 27.0, 50.0, 60.0, 100.0, 150.0, 180.0),
            (0.000, 1.100, 1.475, 1.500, 1.430, 1.250, 0.400, 0.000, -0.100),
            (0.050, 0.032, 0.031, 0.037, 0.250, 0.350, 0.730, 0.950, 0.900)),
    "spinnaker": ((28.0, 41.0, 50.0, 60.0, 67.0, 75.0, 100.0, 115.0, 130.0, 150.0, 180.0),
                  (0.000, 0.978, 1.241, 1.454, 1.456, 1.437, 1.190, 0.951, 0.706, 0.425, 0.000),
                  (0.213, 0.321, 0.425, 0.587, 0.598, 0.619, 0.850, 0.911, 0.935, 0.935, 0.935)),
    "spinnaker_asym": ((28.0, 41.0, 50.0, 60.0, 67.0, 75.0, 100.0, 115.0, 130.0, 150.0, 180.0),
                       (0.026, 1.018, 1.277, 1.471, 1.513, 1.444, 1.137, 0.829, 0.560, 0.250, -0.120),
                       (0.191, 0.280, 0.366, 0.523, 0.448, 0.556, 0.757, 0.790, 0.776, 0.620, 0.400)),
}
"""ORC VPP 2013 coefficient tables (ORC VPP Documentation 2013, appendix: MAIN_HIGH, JIB_HIGH,
S_SPINNAKER, A_SPINNAKER on the centreline)."""

N_AWA = 181
"""Entries per resampled table (AWA 0 ... 180 deg, 1 deg apart)."""
SET_UPWIND, SET_SPINNAKER, SET_MAIN_ONLY = 0, 1, 2
"""Sail sets: main + headsail, main + spinnaker, main alone (spinnaker hoist or drop under way)."""
SET_NAMES = ("upwind", "spinnaker", "main_only")
N_SETS = 3


CURVES_PATH = Path(__file__).with_name("data") / "orc_curves.json"
"""The resampled curves of :data:`ORC_TABLES` (:func:`pchip_curve`), stored so that start-up needs no scipy;
rewritten by :func:`write_curves`, used only while its copy of the tables equals :data:`ORC_TABLES`."""


def pchip_curve(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """``(C_L, C_Dp)`` of one sail kind on AWA = 0, 1, ... 180 deg (PCHIP; outside the table: 0 lift, end drag)."""
    from scipy.interpolate import PchipInterpolator

    awa, cl, cd = (np.asarray(a, dtype=float) for a in ORC_TABLES[kind])
    x = np.arange(N_AWA, dtype=float)
    lift = PchipInterpolator(awa, cl, extrapolate=False)(x)
    drag = PchipInterpolator(awa, cd, extrapolate=False)(x)
    lift = np.where(np.isfinite(lift), lift, 0.0)
    drag = np.where(np.isfinite(drag), drag, np.where(x < awa[0], cd[0], cd[-1]))
    return lift, drag


def write_curves(path: Path = CURVES_PATH) -> None:
    """Store :func:`pchip_curve` of every kind with the tables it came from (JSON keeps every bit of a float)."""
    data = {k: {"table": [list(a) for a in ORC_TABLES[k]], "lift": pchip_curve(k)[0].tolist(),
                "drag": pchip_curve(k)[1].tolist()} for k in ORC_TABLES}
    path.write_text(json.dumps(data, indent=1) + "\n", encoding="utf-8")


@functools.cache
def _stored_curves() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    try:
        data = json.loads(CURVES_PATH.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return {k: (np.array(v["lift"], dtype=float), np.array(v["drag"], dtype=float)) for k, v in data.items()
            if k in ORC_TABLES and tuple(tuple(a) for a in v["table"]) == ORC_TABLES[k]}


def sail_curve(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """:func:`pchip_curve` of ``kind``, from :data:`CURVES_PATH` when it holds these very tables."""
    stored = _stored_curves().get(kind)
    if stored is not None:
        return stored[0].copy(), stored[1].copy()
    return pchip_curve(kind)


def set_tables(areas_m2: dict[str, float], k_lift: float, k_drag: float, k_spin: float
               ) -> tuple[np.ndarray, np.ndarray]:
    """Combined ``C_L`` and ``C_Dp`` tables (N_SETS, N_AWA) and the reference areas (N_SETS,) of the three sets.

    ``areas_m2`` holds ``main``, ``jib`` and one of ``spinnaker`` / ``spinnaker_asym`` (0 if none);
    ``k_lift``, ``k_drag`` are the generic calibration factors on every sail, ``k_spin`` an extra
    factor on the spinnaker's coefficients.
    """
    members = {
        SET_UPWIND: (("main", 1.0), ("jib", 1.0)),
        SET_SPINNAKER: (("main", 1.0), ("spinnaker", k_spin), ("spinnaker_asym", k_spin)),
        SET_MAIN_ONLY: (("main", 1.0),),
    }
    tab = np.zeros((2 * N_SETS, N_AWA))
    aref = np.zeros(N_SETS)
    for s, parts in members.items():
        total = sum(areas_m2.get(k, 0.0) for k, _ in parts)
        aref[s] = total
        if total <= 0.0:
            continue
        for kind, k in parts:
            a = areas_m2.get(kind, 0.0)
            if a <= 0.0:
                continue
            cl, cd = sail_curve(kind)
            tab[2 * s] += a / total * k * cl
            tab[2 * s + 1] += a / total * k * cd
    tab[0::2] *= k_lift
    tab[1::2] *= k_drag
    return tab, aref


@njit(cache=True, inline="always")
def awa_lookup(tab: np.ndarray, start: int, awa_deg: float) -> float:
    """Linear interpolation of ``tab[start:start + N_AWA]`` at ``awa_deg`` in [0, 180] (1-deg grid from 0)."""
    return lerp_table(tab, start, N_AWA, awa_deg)


@njit(cache=True, inline="always")
def trim_flat(awa_rad: float, boom_rad: float, sheet_min: float, sheet_max: float, alpha_opt: float,
              alpha_floor: float, luff: float = 0.0) -> tuple[float, float]:
    """The flat factor (lift fraction, 0..1) and the over-sheet ``max(t - 1, 0)`` of the trim (module docstring)."""
    # the optimum attack is alpha_opt, unless the boom is out against its stop (then whatever is left);
    # a headsail that cannot be sheeted closer than sheet_min works below its optimum when pinching
    a_o = max(awa_rad - sheet_max, alpha_opt, alpha_floor)
    t = (awa_rad - boom_rad - luff) / max(a_o - luff, alpha_floor)
    if t <= 0.0:
        return 0.0, 0.0
    if t <= 1.0:
        return t * (2.0 - t), 0.0
    return 1.0, t - 1.0


@njit(cache=True, inline="always")
def set_force(ax: float, an: float, sheet_lim: float, cos_heel: float, tab: np.ndarray, start: int, rho: float,
              area: float, h_eff: float, sheet_min: float, sheet_max: float, alpha_opt: float, alpha_floor: float,
              k_stall: float, cd_windage: float, luff: float) -> tuple[float, float, float]:
    """Force ``(F_x, F_n)`` (N) of a sail set in its plane and its angle of attack (rad, signed like the wing's).

    ``(ax, an)``: apparent flow in the heeled sail plane (m/s, where the air goes);
    ``tab[start:]`` the set's ``C_L`` table followed by its ``C_Dp`` table; ``area`` its
    reference area (m^2), ``h_eff`` its effective span upright (m), ``cd_windage`` the hull and
    rig windage as a drag coefficient on the same area (along the flow), ``luff`` the luffing band (rad).
    Lift acts across the
    flow towards leeward (the side the flow goes to), drag along it.
    """
    sp2 = ax * ax + an * an
    if sp2 <= 1e-24 or area <= 0.0:
        return 0.0, 0.0, 0.0
    sp = math.sqrt(sp2)
    awa = math.atan2(abs(an), -ax)
    boom = min(awa, sheet_lim)
    flat, e = trim_flat(awa, boom, sheet_min, sheet_max, alpha_opt, alpha_floor, luff)
    awa_deg = awa * (180.0 / math.pi)
    cl = flat * awa_lookup(tab, start, awa_deg)
    cdp = awa_lookup(tab, start + N_AWA, awa_deg)
    hc = h_eff * cos_heel
    # induced drag C_L tan(alpha_i), the induced angle at most 45 deg (C_Di <= |C_L|): the span
    # formula has cos(phi)^2 in the denominator and is unbounded at a knock-down (phi -> 90 deg);
    # the bound only binds past ~60 deg of heel, never at a sailing equilibrium
    cdi = cl * cl * area / (math.pi * hc * hc) if hc * hc > 1e-12 else abs(cl)
    cd = cd_windage + min(cdi, abs(cl))
    if e > 0.0:  # over-sheeted: the set stalls towards a flat plate, separated-flow drag grows (both bounded)
        g = 1.0 / (1.0 + e * e)
        sa = math.sin(awa - boom)
        cl = g * cl + (1.0 - g) * k_stall * sa * math.cos(awa - boom)
        cdp = g * cdp + (1.0 - g) * max(k_stall * sa * sa, cdp)
    cd += cdp
    wx = ax / sp
    wn = an / sp
    # lift towards leeward: sign +1 when the air goes to starboard (an < 0); smooth through dead downwind
    sgn = -an / math.sqrt(an * an + 1e-4 * sp2)
    q = 0.5 * rho * sp2 * area
    alpha = (awa - boom) * (1.0 if an < 0.0 else -1.0)
    return q * (cd * wx - cl * sgn * wn), q * (cd * wn + cl * sgn * wx), alpha


def coefficient_curves(tab: np.ndarray, sail_set: int) -> tuple[np.ndarray, np.ndarray]:
    """The set's combined ``C_L, C_Dp`` on AWA 0..180 deg (for plots and tests)."""
    return tab[2 * sail_set].copy(), tab[2 * sail_set + 1].copy()


