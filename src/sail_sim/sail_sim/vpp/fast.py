"""The fast VPP path for calibration: the same balance as :mod:`sail_sim.vpp.equilibrium`, compiled per cell.

Same physics (the model's own state derivative, :func:`sail_sim.model.deriv_one`),
same unknowns ``(u, v, rudder, heel)`` (:mod:`sail_sim.vpp.balance`), solved by a
damped Newton with a forward-difference Jacobian inside one numba loop over the
cells, with the sheet limit chosen by a coarse scan (warm-started from the
previous sheet) and a golden-section refinement. No scipy polish and no trim
easing: it returns the fastest trim's speed. ``bench/fidelity.py`` uses it to fit
the generic coefficients and checks it against the full equilibrium VPP (the
largest difference is printed).
"""

from __future__ import annotations

import math

import numpy as np

from sail_sim import kernel_cache
from sail_sim import model as m
from sail_sim.jit import njit
from sail_sim.params import ModelParams

kernel_cache.ensure_fresh()

_CALM = np.zeros(8)


@njit(cache=True)
def _residual(z: np.ndarray, sheet: float, wx: float, wy: float, P: np.ndarray, scale: np.ndarray,
              x: np.ndarray, fbuf: np.ndarray, dx: np.ndarray, wave: np.ndarray, wdf: np.ndarray,
              heel_on: bool, out: np.ndarray) -> None:
    x[:] = 0.0
    x[m.IU] = z[0]
    x[m.IV] = z[1]
    x[m.IPHI] = z[3] if heel_on else 0.0
    cr, sr, sl, cs, ss = m.controls(z[2], sheet, P)
    m.deriv_one(x, cr, sr, sl, cs, ss, wx, wy, 0.0, 0.0, wave, wdf, 0.0, P, fbuf, dx)
    out[0] = dx[m.IU] * scale[0]
    out[1] = dx[m.IV] * scale[1]
    out[2] = dx[m.IR] * scale[2]
    out[3] = dx[m.IP] * scale[3] if heel_on else z[3]


@njit(cache=True)
def _newton(z: np.ndarray, sheet: float, wx: float, wy: float, P: np.ndarray, scale: np.ndarray,
            lo: np.ndarray, hi: np.ndarray, steps: np.ndarray, lim: np.ndarray, heel_on: bool,
            tol: float, max_iter: int) -> int:
    """Solve in place; returns 0 converged, 1 no drive (u pinned at 0 with negative surge), 2 failed."""
    x = np.zeros(m.NX)
    fbuf = np.empty(m.NF)
    dx = np.empty(m.NX)
    wave = _CALM
    wdf = np.ones(3)
    f = np.empty(4)
    fp = np.empty(4)
    jac = np.empty((4, 4))
    zt = np.empty(4)
    _residual(z, sheet, wx, wy, P, scale, x, fbuf, dx, wave, wdf, heel_on, f)
    for _ in range(max_iter):
        nrm = np.max(np.abs(f))
        if nrm < tol:
            return 0
        for k in range(4):
            zt[:] = z
            zt[k] += steps[k]
            _residual(zt, sheet, wx, wy, P, scale, x, fbuf, dx, wave, wdf, heel_on, fp)
            for i in range(4):
                jac[i, k] = (fp[i] - f[i]) / steps[k]
        if not np.all(np.isfinite(jac)):
            return 2
        try:
            d = -np.linalg.solve(jac, f)
        except Exception:
            return 2
        for k in range(4):
            d[k] = min(max(d[k], -lim[k]), lim[k])
        t = 1.0
        ok = False
        for _ls in range(8):
            for k in range(4):
                zt[k] = min(max(z[k] + t * d[k], lo[k]), hi[k])
            _residual(zt, sheet, wx, wy, P, scale, x, fbuf, dx, wave, wdf, heel_on, fp)
            if np.max(np.abs(fp)) < nrm:
                ok = True
                break
            t *= 0.5
        if not ok:
            if z[0] <= lo[0] + 1e-9 and f[0] < 0.0:
                return 1
            return 2
        z[:] = zt
        f[:] = fp
    if np.max(np.abs(f)) < tol:
        return 0
    if z[0] <= lo[0] + 1e-9 and f[0] < 0.0:
        return 1
    return 2


@njit(cache=True)
def _polar(P: np.ndarray, tws: np.ndarray, twa: np.ndarray, scale_all: np.ndarray, lo: np.ndarray, hi: np.ndarray,
           steps: np.ndarray, lim: np.ndarray, heel_on: bool, smin: float, smax: float, n_scan: int,
           n_golden: int, hs: float, out_u: np.ndarray, out_z: np.ndarray, out_sheet: np.ndarray) -> None:
    inv_phi = (math.sqrt(5.0) - 1.0) / 2.0
    z = np.empty(4)
    zb = np.empty(4)
    for c in range(tws.size):
        wx = -tws[c] * math.cos(twa[c])
        wy = -tws[c] * math.sin(twa[c])
        scale = scale_all[c]
        best = -1.0
        best_s = smin
        zb[:] = 0.0
        zprev = np.array([0.6 * hs, 0.0, 0.0, 0.0])
        for j in range(n_scan):
            s = smin + (smax - smin) * j / (n_scan - 1)
            for start in range(2):
                if start == 0:
                    z[:] = zprev
                else:
                    z[:] = 0.0
                    z[0] = 0.9 * hs
                st = _newton(z, s, wx, wy, P, scale, lo, hi, steps, lim, heel_on, 1e-8, 40)
                u = z[0] if st == 0 else (0.0 if st == 1 else -1.0)
                if st == 0:
                    zprev[:] = z
                if u > best:
                    best = u
                    best_s = s
                    zb[:] = z
        # golden section on the bracket around the best scanned sheet
        h = (smax - smin) / (n_scan - 1)
        a = max(smin, best_s - h)
        b = min(smax, best_s + h)
        for _ in range(n_golden):
            s1 = b - inv_phi * (b - a)
            s2 = a + inv_phi * (b - a)
            us = np.empty(2)
            for q, s in enumerate((s1, s2)):
                z[:] = zb
                st = _newton(z, s, wx, wy, P, scale, lo, hi, steps, lim, heel_on, 1e-8, 40)
                us[q] = z[0] if st == 0 else (0.0 if st == 1 else -1.0)
                if us[q] > best:
                    best = us[q]
                    best_s = s
                    zb[:] = z
            if us[0] >= us[1]:
                b = s2
            else:
                a = s1
        out_u[c] = best if best >= 0.0 else math.nan
        out_z[c] = zb
        out_sheet[c] = best_s


def fast_polar(mp: ModelParams, tws_mps: np.ndarray, twa_rad: np.ndarray, n_scan: int = 7,
               n_golden: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fastest steady speed (m/s; NaN where no balance), unknowns (N, 4) and sheet (rad) per cell.

    ``tws_mps``, ``twa_rad`` (N,): the cells (TWA > 0: port tack, as the equilibrium VPP solves).
    """
    tws = np.ascontiguousarray(tws_mps, dtype=float)
    twa = np.ascontiguousarray(np.minimum(twa_rad, math.pi - math.radians(1.0)), dtype=float)
    b = mp.boat
    hs = b.hull_speed_mps
    f_ref = 0.5 * mp.rho_air_kgpm3 * b.sail.area_m2 * tws**2
    inertia = np.array([mp.m11_kg, mp.m22_kg, mp.m33_kgm2, mp.m44_kgm2])
    lwl = b.hull.lwl_m
    scale = np.ascontiguousarray(inertia[None, :] / (f_ref[:, None] * np.array([1.0, 1.0, lwl, lwl])))
    hl = 1.4 if mp.heel_enabled else 0.0
    lo = np.array([0.0, -2.0 * hs, -b.rudder_max_rad, -hl])
    hi = np.array([4.0 * hs, 2.0 * hs, b.rudder_max_rad, hl])
    steps = np.array([1e-6 * hs, 1e-6 * hs, 1e-7, 1e-7])
    lim = np.array([0.3 * hs, 0.2 * hs, 0.15, 0.15])
    out_u = np.empty(tws.size)
    out_z = np.empty((tws.size, 4))
    out_s = np.empty(tws.size)
    smin = float(getattr(b.sail, "sheet_min_rad", 0.0))
    _polar(mp.P, tws, twa, scale, lo, hi, steps, lim, mp.heel_enabled, smin, b.sheet_max_rad, n_scan, n_golden,
           hs, out_u, out_z, out_s)
    return out_u, out_z, out_s
