"""The simulation VPP (paper 1, section 6.1), batched: sail every case to its steady state, keep the fastest sheet.

The paper sails one boat per (TWS, TWA), holds the heading with a PID, optimises
the sail angle and repeats for each wind speed. Here every (TWS, TWA, sheet
candidate) case is one boat of ONE batch :class:`~sail_sim.simulator.Simulator`
(:func:`sail_sim.vpp.steady.sail_to_steady`): the scan over ``n_scan`` sheets is a
single batch of ``n_cells * n_scan`` boats, then each golden-section step
(:mod:`sail_sim.vpp.sheet_search`) is one more batch of ``n_cells`` boats, each
started from the steady state of its cell's fastest sheet so far (so it settles
quickly). Steady state is detected, not waited for.

``batched=False`` runs the same algorithm the way the paper describes it, one
boat (one cell and one sheet candidate) at a time; it exists for the benchmark.

Dead downwind is sailed 1 deg off 180 deg, as in :mod:`sail_sim.vpp.equilibrium`.
Fresh boats start at :data:`START_FRAC_HULL_SPEED` of hull speed, upright, on course.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import numpy as np

from sail_sim import model as m
from sail_sim.boat import BoatParams
from sail_sim.params import ModelParams, model_params
from sail_sim.vpp.equilibrium import EASE_KEEP_FRAC, sheet_min_rad, solving_twa_rad
from sail_sim.vpp.grid import VppGrid
from sail_sim.vpp.newton import CONVERGED, NO_DRIVE
from sail_sim.vpp.result import PolarResult
from sail_sim.vpp.sheet_search import ease, maximise
from sail_sim.vpp.steady import DEFAULT_CRITERIA, SteadyCriteria, SteadyRun, sail_to_steady

START_FRAC_HULL_SPEED = 0.6
"""Start speed of a fresh boat, fraction of hull speed."""

Progress = Callable[[int], None]


class _Evaluator:
    """Speeds (K, N) at sheets (K, N) by simulation; keeps each cell's fastest steady state as warm start."""

    def __init__(self, mp: ModelParams, tws: np.ndarray, twa: np.ndarray, crit: SteadyCriteria, batched: bool,
                 progress: Progress | None, threads: int = 1) -> None:
        self.mp, self.tws, self.twa, self.crit, self.batched = mp, tws, twa, crit, batched
        self.threads = threads
        n = tws.size
        self.best_u = np.full(n, -np.inf)
        self.state = np.zeros((n, m.NX))
        self.state[:, m.IU] = START_FRAC_HULL_SPEED * mp.boat.hull_speed_mps
        self.rudder = np.zeros(n)
        self.integral = np.zeros(n)
        self.best: dict[str, np.ndarray] = {k: np.full(n, math.nan) for k in ("v", "heel", "rudder", "settle")}
        self.best_status = np.full(n, -1)
        self.progress = progress
        self.batches = 0
        self.boats = 0
        self.steps = 0

    def _run(self, cells: np.ndarray, sheets: np.ndarray) -> SteadyRun:
        args = (self.mp, self.tws[cells], self.twa[cells], sheets, self.state[cells], self.rudder[cells],
                self.integral[cells], self.crit)
        self.batches += 1
        self.boats += cells.size
        run = sail_to_steady(*args, progress=self.progress, threads=self.threads)
        self.steps += run.steps
        return run

    def _run_one_by_one(self, cells: np.ndarray, sheets: np.ndarray) -> SteadyRun:
        runs = [self._run(cells[i:i + 1], sheets[i:i + 1]) for i in range(cells.size)]
        cat = {f: np.concatenate([getattr(r, f) for r in runs]) for f in
               ("status", "u_mps", "v_mps", "heel_rad", "rudder_rad", "settle_s", "state", "rudder_state_rad",
                "integral")}
        return SteadyRun(**cat, steps=sum(r.steps for r in runs))

    def final(self, sheet_rad: np.ndarray) -> SteadyRun:
        """One more run of every cell at its chosen sheet (N,), from its warm start: the reported trim."""
        cells = np.arange(self.tws.size)
        return self._run(cells, sheet_rad) if self.batched else self._run_one_by_one(cells, sheet_rad)

    def __call__(self, sheet_rad: np.ndarray) -> np.ndarray:
        k, n = sheet_rad.shape
        cells = np.tile(np.arange(n), k)
        sheets = sheet_rad.ravel()
        run = self._run(cells, sheets) if self.batched else self._run_one_by_one(cells, sheets)
        speed = np.where((run.status == CONVERGED) | (run.status == NO_DRIVE), run.u_mps, np.nan)
        for j in range(k):
            sl = slice(j * n, (j + 1) * n)
            s = np.where(np.isfinite(speed[sl]), speed[sl], -np.inf)
            better = s > self.best_u
            self.best_u[better] = s[better]
            self.best_status[better] = run.status[sl][better]
            self.best["v"][better] = run.v_mps[sl][better]
            self.best["heel"][better] = run.heel_rad[sl][better]
            self.best["rudder"][better] = run.rudder_rad[sl][better]
            self.best["settle"][better] = run.settle_s[sl][better]
            warm = better & (run.status[sl] == CONVERGED)
            self.state[warm] = run.state[sl][warm]
            self.rudder[warm] = run.rudder_state_rad[sl][warm]
            self.integral[warm] = run.integral[sl][warm]
        return speed.reshape(k, n)


def simulation_polar(boat: BoatParams, grid: VppGrid, n_scan: int = 10, sheet_tol_rad: float = math.radians(0.5),
                     crit: SteadyCriteria = DEFAULT_CRITERIA, batched: bool = True,
                     progress: Progress | None = None, tack: str = "port",
                     keep_frac: float | None = EASE_KEEP_FRAC, mp: ModelParams | None = None,
                     threads: int = 1) -> PolarResult:
    """The simulation polar of ``boat`` on ``grid`` (see the module docstring).

    ``threads``: each batch's boats stepped on that many threads (the same polar, bit for bit).

    ``tack``: ``port`` (wind over the port side, the default) or ``starboard``; ``keep_frac``: ease the
    trim from the fastest while the speed stays above this fraction of it, as the equilibrium method does.
    The reported trim and speed come from a last batch sailed at the chosen sheets.
    ``progress(k)`` is called with the number of simulated steps of each window.
    """
    t0 = time.perf_counter()
    mp = model_params(boat) if mp is None else mp
    tws, twa = grid.cells()
    ev = _Evaluator(mp, tws, solving_twa_rad(twa, tack), crit, batched, progress, threads)
    search = maximise(ev, tws.size, sheet_min_rad(boat), boat.sheet_max_rad, n_scan=n_scan, tol_rad=sheet_tol_rad)
    fastest = search.speed_mps
    if keep_frac is not None and keep_frac < 1.0:
        search = ease(ev, search, boat.sheet_max_rad, keep_frac)
    fin = ev.final(search.sheet_rad)
    status = fin.status.copy()
    good = status == CONVERGED
    shape = grid.shape
    u = np.where(status == NO_DRIVE, 0.0, fin.u_mps)

    def grid_of(x: np.ndarray, fill_no_drive: float = math.nan) -> np.ndarray:
        return np.where(good, x, np.where(status == NO_DRIVE, fill_no_drive, math.nan)).reshape(shape)

    return PolarResult(
        boat=boat.name, method="simulation" if batched else "simulation-sequential", grid=grid,
        speed_mps=grid_of(u, 0.0), sheet_rad=grid_of(search.sheet_rad), heel_rad=grid_of(fin.heel_rad),
        leeway_rad=grid_of(np.arctan2(fin.v_mps, u)), rudder_rad=grid_of(fin.rudder_rad),
        status=status.reshape(shape), wall_s=time.perf_counter() - t0,
        info={"tack": tack, "boat_file": boat.source_path, "keep_frac": keep_frac,
              "fastest_speed_mps": np.where(np.isfinite(fastest), fastest, -1.0).reshape(shape).round(6).tolist(),
              "batches": ev.batches, "boats_simulated": ev.boats, "steps": ev.steps,
              "sheet_evaluations": search.evaluations, "max_settle_s": float(np.nanmax(fin.settle_s))
              if np.any(np.isfinite(fin.settle_s)) else math.nan},
    )
