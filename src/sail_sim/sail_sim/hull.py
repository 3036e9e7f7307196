"""Hull hydrodynamics: calm-water resistance, added mass, cross-flow drag and the strip stations.

Frames and units: body FLU (x forward, y left), SI. The body origin is the centre
of mass, taken at mid-waterline-length (LCG = LCB = 0).

- **Resistance** ``R_T = R_F + R_R`` along the surge axis:
  frictional, ITTC-1957 ``C_F = 0.075 / (log10 Re - 2)^2`` on the wetted area with
  a form factor ``(1 + k)``; Re is floored at :data:`RE_MIN` (laminar start, where
  the ITTC line is undefined); residuary/wave-making
  ``R_R = rho g Vol * cr_max Fn^n / (Fn^n + Fn_half^n)``, a smooth fit of the
  Delft Systematic Yacht Hull Series trend: negligible below Fn 0.25, steep between
  Fn 0.35 and 0.5 (hull speed is Fn ~ 0.40), levelling off as the hull starts to plane.
- **Added mass** (SEED_NOTES section 1, "hull as a semi-ellipsoid"): Lamb's
  k-factors of the prolate spheroid of the same length and displaced volume.
- **Cross-flow drag** (Fossen's strip integral, the paper's ``Y_|v|v``, ``N_|r|r``):
  ``Y = -rho/2 C_cf T ∫ |v + x r| (v + x r) dx``, ``N = -rho/2 C_cf T ∫ x |v + x r| (v + x r) dx``,
  integrated by 4-point Gauss-Legendre over the waterline length.
"""

from __future__ import annotations

import math

import numpy as np

from sail_sim import kernel_cache
from sail_sim.jit import njit

kernel_cache.ensure_fresh()

G_MPS2 = 9.80665
"""Standard gravity, m/s^2."""
NU_WATER_M2PS = 1.19e-6
"""Kinematic viscosity of sea water at 15 degC, m^2/s (ITTC 2011)."""
RE_MIN = 1.0e5
"""Reynolds-number floor of the ITTC-57 line (below it the formula is meaningless), dimensionless."""

GAUSS_X = np.array([-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526])
"""4-point Gauss-Legendre abscissae on [-1, 1]."""
GAUSS_W = np.array([0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538])
"""4-point Gauss-Legendre weights on [-1, 1] (sum 2)."""


def hull_speed_mps(lwl_m: float) -> float:
    """The classic displacement hull speed 1.34 sqrt(LWL in ft) knots, in m/s (Fn ~ 0.40)."""
    return 1.34 * math.sqrt(lwl_m / 0.3048) * 1852.0 / 3600.0


@njit(cache=True, inline="always")
def ittc57_cf(re: float) -> float:
    """ITTC-1957 model-ship correlation line ``C_F(Re)``; Re is floored at :data:`RE_MIN`."""
    r = max(re, RE_MIN)
    d = math.log10(r) - 2.0
    return 0.075 / (d * d)


@njit(cache=True, inline="always")
def resistance_n(
    u_abs_mps: float, rho: float, lwl_m: float, wetted_m2: float, form_factor: float, vol_m3: float,
    cr_max: float, fn_half_pow: float, cr_exp: float,
) -> float:
    """Calm-water resistance magnitude (N, >= 0) at speed ``u_abs_mps`` through the water.

    ``fn_half_pow`` is ``fn_half ** cr_exp`` (precomputed).
    """
    u = abs(u_abs_mps)
    re = u * lwl_m / NU_WATER_M2PS
    rf = 0.5 * rho * wetted_m2 * (1.0 + form_factor) * ittc57_cf(re) * u * u
    fn = u / math.sqrt(G_MPS2 * lwl_m)
    if fn <= 0.0:
        fnn = 0.0
    elif cr_exp == math.floor(cr_exp) and cr_exp <= 12.0:  # integer exponent: multiply (no exp/log)
        fnn = 1.0
        for j in range(12):  # a fixed count (the loop over boats around it vectorises): int(cr_exp) products
            fnn = fnn * fn if j < cr_exp else fnn
    else:
        fnn = math.pow(fn, cr_exp)
    rr = rho * G_MPS2 * vol_m3 * cr_max * fnn / (fnn + fn_half_pow)
    return rf + rr


def resistance_curve_n(u_mps: np.ndarray, rho: float, lwl_m: float, wetted_m2: float, form_factor: float,
                       vol_m3: float, cr_max: float, fn_half: float, cr_exp: float) -> np.ndarray:
    """Vectorised :func:`resistance_n` (N) for plots and tests."""
    return np.array([resistance_n(float(u), rho, lwl_m, wetted_m2, form_factor, vol_m3, cr_max,
                                  fn_half**cr_exp, cr_exp)
                     for u in np.ravel(u_mps)]).reshape(np.shape(u_mps))


def lamb_k_factors(length_m: float, volume_m3: float) -> tuple[float, float, float]:
    """Lamb's added-mass factors ``(k1, k2, k')`` of a prolate spheroid (surge, sway, yaw).

    The spheroid has the hull's length and, as a semi-spheroid, its displaced volume:
    ``b = sqrt(3 Vol / (2 pi a))`` with ``a = L / 2``. Returns dimensionless factors:
    ``X_udot = -k1 m``, ``Y_vdot = -k2 m``, ``N_rdot = -k' I_z,fluid``.
    """
    a = 0.5 * length_m
    b = math.sqrt(3.0 * volume_m3 / (2.0 * math.pi * a))
    if b >= a:
        b = 0.999 * a
    e = math.sqrt(1.0 - (b / a) ** 2)
    lg = math.log((1.0 + e) / (1.0 - e))
    alpha0 = 2.0 * (1.0 - e * e) / e**3 * (0.5 * lg - e)
    beta0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e**3) * lg
    k1 = alpha0 / (2.0 - alpha0)
    k2 = beta0 / (2.0 - beta0)
    kp = e**4 * (beta0 - alpha0) / ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (beta0 - alpha0)))
    return k1, k2, kp


def spheroid_fluid_yaw_inertia(length_m: float, volume_m3: float, rho: float) -> float:
    """Yaw moment of inertia (kg m^2) of the displaced semi-spheroid's fluid, ``m (a^2 + b^2) / 5``."""
    a = 0.5 * length_m
    b = math.sqrt(3.0 * volume_m3 / (2.0 * math.pi * a))
    return rho * volume_m3 * (a * a + b * b) / 5.0


@njit(cache=True, inline="always")
def crossflow_strip(v_rel_mps: float, x_m: float, r_radps: float, weight_m: float, rho: float, cd_cf: float,
                    draft_m: float) -> tuple[float, float]:
    """One Gauss strip of the cross-flow drag: sway force (N) and yaw moment (N m), body FLU.

    ``v_rel_mps`` is the strip's sway velocity relative to the local water (current
    and wave orbital velocity removed), ``x_m`` the strip's station, ``weight_m``
    its Gauss weight times the half length.
    """
    vx = v_rel_mps + x_m * r_radps
    f = -0.5 * rho * cd_cf * draft_m * weight_m * abs(vx) * vx
    return f, f * x_m


def crossflow_yn(v_mps: float, r_radps: float, rho: float, cd_cf: float, draft_m: float, lwl_m: float
                 ) -> tuple[float, float]:
    """Cross-flow drag of the canoe body in calm water: sway force (N) and yaw moment (N m)."""
    half = 0.5 * lwl_m
    y = n = 0.0
    for gx, gw in zip(GAUSS_X, GAUSS_W, strict=True):
        fy, fn = crossflow_strip(v_mps, half * gx, r_radps, half * gw, rho, cd_cf, draft_m)
        y += fy
        n += fn
    return y, n
