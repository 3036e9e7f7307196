"""A batched, damped Newton solver for :class:`~sail_sim.vpp.balance.Balance` (numpy, every cell at once).

Each iteration takes one Jacobian (NZ + 1 batched model evaluations) for the cells
still unsolved, solves the 4x4 systems together, limits the step, clips it to the
bounds and backtracks (halving) wherever the residual norm did not fall. A cell is

- ``CONVERGED`` when its largest scaled residual is below ``tol``;
- ``NO_DRIVE`` when the iterate sits on ``u = 0`` with the surge residual still
  negative: no sheet trim gives forward drive there (head to wind, or a luffing or
  fully stalled sail), so the steady speed is 0, a real answer and not a failure;
- ``FAILED`` otherwise (no balance inside the bounds, e.g. the rudder cannot hold
  the course). The caller reports such cells as not converged.

It is the fast inner loop of the sheet search; :mod:`sail_sim.vpp.equilibrium`
re-solves the final point of every cell with ``scipy.optimize.root`` (MINPACK).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sail_sim.vpp.balance import NZ, Balance

CONVERGED, NO_DRIVE, FAILED = 0, 1, 2
STATUS_NAMES = ("converged", "no_drive", "failed")


@dataclass(frozen=True)
class Solution:
    """Unknowns (N, NZ), status (N,) and the largest scaled residual per cell (N,)."""

    z: np.ndarray
    status: np.ndarray
    residual: np.ndarray
    iterations: int


def _step_limit(bal: Balance) -> np.ndarray:
    hs = bal.hull_speed_mps
    return np.array([0.3 * hs, 0.2 * hs, 0.15, 0.15])


def _solve_lin(jac: np.ndarray, f: np.ndarray) -> np.ndarray:
    """``-J^-1 f`` per cell; a non-finite or singular Jacobian gives a zero step (the line search then stalls)."""
    good = np.all(np.isfinite(jac), axis=(1, 2)) & np.all(np.isfinite(f), axis=1)
    jac = np.where(good[:, None, None], jac, np.eye(NZ))
    f = np.where(good[:, None], f, 0.0)
    try:
        return -np.linalg.solve(jac, f[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:
        out = np.zeros_like(f)
        for i in range(f.shape[0]):
            try:
                out[i] = -np.linalg.solve(jac[i], f[i])
            except np.linalg.LinAlgError:
                out[i] = 0.0
        return out


def solve(bal: Balance, sheet_rad: np.ndarray, z0: np.ndarray, tol: float = 1e-9, max_iter: int = 60
          ) -> Solution:
    """Solve the balance of every cell from the start ``z0`` (N, NZ) at sheet limits ``sheet_rad`` (N,)."""
    lo, hi = bal.lower(), bal.upper()
    lim = _step_limit(bal)
    z = np.clip(np.array(z0, dtype=float), lo, hi)
    n = z.shape[0]
    status = np.full(n, FAILED)
    res = np.full(n, np.inf)
    active = np.arange(n)
    f = bal.residual(z, sheet_rad)
    it = 0
    while it < max_iter:
        it += 1
        fa = f[active]
        r = np.max(np.abs(fa), axis=1)
        res[active] = r
        done = r < tol
        nod = (~done) & (z[active, 0] <= lo[0] + 1e-12) & (fa[:, 0] < 0.0)
        status[active[done]] = CONVERGED
        status[active[nod]] = NO_DRIVE
        keep = ~(done | nod)
        active, fa = active[keep], fa[keep]
        if active.size == 0:
            break
        za, sa = z[active], sheet_rad[active]
        dz = _solve_lin(bal.jacobian(za, sa, fa, active), fa)
        dz[~np.isfinite(dz)] = 0.0
        scale = np.min(np.where(np.abs(dz) > lim, lim / np.maximum(np.abs(dz), 1e-300), 1.0), axis=1)
        dz *= scale[:, None]
        norm0 = np.sum(fa * fa, axis=1)
        alpha = np.ones(active.size)
        z_new = np.clip(za + dz, lo, hi)
        f_new = bal.residual(z_new, sa, active)
        for _ in range(6):  # backtracking where the residual did not fall
            worse = ~(np.sum(f_new * f_new, axis=1) < norm0)
            if not np.any(worse):
                break
            alpha[worse] *= 0.5
            zt = np.clip(za[worse] + alpha[worse, None] * dz[worse], lo, hi)
            z_new[worse] = zt
            f_new[worse] = bal.residual(zt, sa[worse], active[worse])
        z[active] = z_new
        f[active] = f_new
    if active.size:
        fa = bal.residual(z[active], sheet_rad[active], active)
        r = np.max(np.abs(fa), axis=1)
        res[active] = r
        status[active[r < tol]] = CONVERGED
    return Solution(z, status, res, it)


def start(bal: Balance, u_frac_hull_speed: float) -> np.ndarray:
    """A start for every cell: ``u`` a fraction of hull speed, no leeway, rudder or heel (N, NZ)."""
    z = np.zeros((bal.n, NZ))
    z[:, 0] = u_frac_hull_speed * bal.hull_speed_mps
    return z
