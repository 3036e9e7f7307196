"""Full-circle lift and drag coefficients of a finite symmetric wing (sail, keel, rudder).

Angle of attack ``alpha`` (rad) is the signed angle from the chord line (leading
edge -> trailing edge) to the relative flow (the velocity of the fluid past the
wing), counter-clockwise positive in the wing's (chord, normal) plane, defined on
the full circle [-pi, pi].

- Attached flow (|alpha| below stall): finite-wing theory (SEED_NOTES section 1):
  ``C_L = a alpha`` with the Helmbold lift slope
  ``a = a0 / (sqrt(1 + (a0 / (pi AR_e))^2) + a0 / (pi AR_e))``, which tends to the
  lifting-line form ``a0 / (1 + a0 / (pi AR_e))`` at large aspect ratio and stays
  right for a low-aspect-ratio keel; ``C_D = C_d0 + C_L^2 / (pi AR_e)``.
- Separated flow: a flat plate, ``C_L = C_Dmax sin(alpha) cos(alpha)``,
  ``C_D = C_d0 + C_Dmax sin^2(alpha)``, with Viterna's ``C_Dmax = 1.11 + 0.018 AR``.
- The two are blended by a C2 quintic smoothstep in ``|alpha|`` over
  ``stall +- 2.5 width``, so both curves are smooth and continuous everywhere. ``C_L`` is odd and
  ``C_D`` even in alpha; ``C_L(0) = 0`` exactly (a cloth sail luffs at zero
  angle of attack: camber is neglected).

The force convention that goes with these coefficients (used by :mod:`sail_sim.model`):
with ``w`` the fluid velocity relative to the wing and ``q = rho |w|^2 / 2``,
``F = q A (C_D w_hat + C_L rot90(w_hat))`` where ``rot90`` turns counter-clockwise
by 90 deg. Drag lies along the flow and lift across it; the side the lift acts on
follows the side the flow comes from automatically (SEED_NOTES tables 2 and 3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sail_sim import kernel_cache
from sail_sim.jit import njit

kernel_cache.ensure_fresh()

SECTION_LIFT_SLOPE_PER_RAD = 0.9 * 2.0 * math.pi
"""2-D section lift slope a0 of a thin symmetric foil, 1/rad (thin-airfoil 2 pi, times 0.9 for viscous loss)."""


def helmbold_slope_per_rad(ar_effective: float, a0_per_rad: float = SECTION_LIFT_SLOPE_PER_RAD) -> float:
    """3-D lift slope dC_L/dalpha (1/rad) of a wing of effective aspect ratio ``ar_effective`` (Helmbold)."""
    if ar_effective <= 0.0:
        raise ValueError(f"effective aspect ratio must be > 0, got {ar_effective}")
    k = a0_per_rad / (math.pi * ar_effective)
    return a0_per_rad / (math.sqrt(1.0 + k * k) + k)


def viterna_cd_max(aspect_ratio: float) -> float:
    """Flat-plate drag coefficient at 90 deg of a finite wing of geometric aspect ratio (Viterna & Corrigan 1982)."""
    return 1.11 + 0.018 * min(max(aspect_ratio, 0.0), 50.0)


@dataclass(frozen=True, slots=True)
class FoilCoefficients:
    """Everything :func:`foil_cl_cd` needs for one wing (dimensionless, angles in rad)."""

    slope_per_rad: float
    """3-D lift slope below stall, 1/rad."""
    ar_effective: float
    """Effective aspect ratio for induced drag."""
    cd0: float
    """Profile (parasitic) drag coefficient at zero angle of attack."""
    stall_rad: float
    """Angle of attack where the blend is half attached, half flat plate, rad."""
    stall_width_rad: float
    """Width parameter of the blend around the stall angle (the blend spans +-2.5 widths), rad."""
    cd_max: float
    """Flat-plate drag coefficient at 90 deg."""
    luff_rad: float = 0.0
    """Cloth only: half-width of the luffing band, rad (0 for a rigid foil; see :func:`foil_cl_cd_sc`)."""

    def as_tuple(self) -> tuple[float, float, float, float, float, float, float]:
        return (self.slope_per_rad, self.ar_effective, self.cd0, self.stall_rad, self.stall_width_rad, self.cd_max,
                self.luff_rad)


@njit(cache=True, inline="always")
def blend_weight(abs_alpha: float, stall: float, width: float) -> float:
    """Separated-flow weight in [0, 1]: a C2 quintic smoothstep over ``stall +- 2.5 width``."""
    x = (abs_alpha - stall) / (5.0 * width) + 0.5
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * x * (10.0 + x * (-15.0 + 6.0 * x))


@njit(cache=True, inline="always")
def foil_cl_cd_sc(
    alpha_rad: float, s: float, c: float, slope: float, ar_e: float, cd0: float, stall: float, width: float,
    cd_max: float, luff: float,
) -> tuple[float, float]:
    """:func:`foil_cl_cd` for ``alpha_rad`` in [-pi, pi] with its sine ``s`` and cosine ``c`` precomputed.

    With ``luff > 0`` (a cloth sail) the attached lift uses the effective angle
    ``alpha^2 / (4 luff)`` below ``2 luff`` and ``|alpha| - luff`` above: zero lift
    and zero slope at zero angle of attack, continuous with a continuous slope.
    """
    sig = blend_weight(abs(alpha_rad), stall, width)
    cl_fp = cd_max * s * c
    cd_fp = cd0 + cd_max * s * s
    if sig >= 1.0:
        return cl_fp, cd_fp
    cl_att = slope * alpha_rad
    if luff > 0.0:  # cloth: the luff flutters and the lift builds up only beyond the luffing band (C1 ramp)
        aa = abs(alpha_rad)
        eff = aa * aa / (4.0 * luff) if aa < 2.0 * luff else aa - luff
        cl_att = slope * eff if alpha_rad > 0.0 else -slope * eff
    # induced drag C_L tan(alpha_i) with the induced angle at most 45 deg (C_Di <= |C_L|): a fin whose
    # effective aspect ratio the heel shrinks (ar_e ~ cos(phi)^2) would otherwise get an unbounded drag at
    # a knock-down; for any aspect ratio at a sailing heel the bound does not bind (C_L < pi ar_e)
    cd_att = cd0 + min(cl_att * cl_att / (math.pi * ar_e), abs(cl_att)) if ar_e > 0.0 else cd0 + abs(cl_att)
    return (1.0 - sig) * cl_att + sig * cl_fp, (1.0 - sig) * cd_att + sig * cd_fp


@njit(cache=True)
def foil_cl_cd(
    alpha_rad: float, slope: float, ar_e: float, cd0: float, stall: float, width: float, cd_max: float,
    luff: float,
) -> tuple[float, float]:
    """Lift and drag coefficients at ``alpha_rad`` (any real angle; wrapped to [-pi, pi])."""
    s = math.sin(alpha_rad)
    c = math.cos(alpha_rad)
    return foil_cl_cd_sc(math.atan2(s, c), s, c, slope, ar_e, cd0, stall, width, cd_max, luff)


def cl_cd(alpha_rad: np.ndarray | float, coeffs: FoilCoefficients) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised :func:`foil_cl_cd` for plots and tests: returns ``(C_L, C_D)`` arrays like ``alpha_rad``."""
    al = np.atleast_1d(np.asarray(alpha_rad, dtype=float))
    cl = np.empty_like(al)
    cd = np.empty_like(al)
    args = coeffs.as_tuple()
    for i, a in enumerate(al.ravel()):
        cl.flat[i], cd.flat[i] = foil_cl_cd(float(a), *args)
    return cl.reshape(np.shape(alpha_rad)), cd.reshape(np.shape(alpha_rad))


@njit(cache=True)
def angle_of_attack(chord_x: float, chord_y: float, flow_x: float, flow_y: float) -> float:
    """Signed angle (rad) from the chord direction to the relative-flow direction, in [-pi, pi]."""
    return math.atan2(chord_x * flow_y - chord_y * flow_x, chord_x * flow_x + chord_y * flow_y)


@njit(cache=True, inline="always")
def wing_force_cs(
    flow_x: float, flow_n: float, cos_te: float, sin_te: float, rho: float, area: float,
    slope: float, ar_e: float, cd0: float, stall: float, width: float, cd_max: float, luff: float,
) -> tuple[float, float, float]:
    """:func:`wing_force` with the trailing-edge angle given by its cosine and sine."""
    sp2 = flow_x * flow_x + flow_n * flow_n
    if sp2 <= 1e-24:
        return 0.0, 0.0, 0.0
    sp = math.sqrt(sp2)
    wx = flow_x / sp
    wn = flow_n / sp
    cx = -cos_te
    cy = sin_te
    sa = cx * wn - cy * wx
    ca = cx * wx + cy * wn
    alpha = math.atan2(sa, ca)
    cl, cd = foil_cl_cd_sc(alpha, sa, ca, slope, ar_e, cd0, stall, width, cd_max, luff)
    q_a = 0.5 * rho * sp2 * area
    # drag along w_hat, lift along rot90(w_hat) = (-wn, wx)
    return q_a * (cd * wx - cl * wn), q_a * (cd * wn + cl * wx), alpha


@njit(cache=True)
def wing_force(
    flow_x: float, flow_n: float, te_angle_rad: float, rho: float, area: float,
    slope: float, ar_e: float, cd0: float, stall: float, width: float, cd_max: float, luff: float = 0.0,
) -> tuple[float, float, float]:
    """Force ``(F_x, F_n)`` (N) on a wing and its angle of attack (rad), in the wing's plane.

    ``(flow_x, flow_n)`` is the fluid velocity relative to the wing (m/s) in body
    axes (x forward, n the wing's normal, +y side at zero heel). The chord runs
    from the pivot aft; ``te_angle_rad`` is the trailing-edge (boom end) angle from
    the aft centreline, positive towards +n (port): chord direction
    ``(-cos(te), sin(te))``.
    """
    return wing_force_cs(flow_x, flow_n, math.cos(te_angle_rad), math.sin(te_angle_rad), rho, area, slope,
                         ar_e, cd0, stall, width, cd_max, luff)
