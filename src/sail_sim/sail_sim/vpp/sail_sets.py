"""Sail set and reef as the VPP's discrete trim states: solve each candidate, keep the fastest per cell.

A boat with an ORC-style sail plan (:mod:`sail_sim.sailplan`) sails either main +
headsail (``upwind``) or, when it has one, main + spinnaker (``spinnaker``). The
upwind set can also be reefed (the ORC "reef" depowering variable: areas x
``reef^2``, span and heeling arm x ``reef``): the VPP tries the reef levels of
:func:`reef_levels`, from full hoist (1) down to the boat file's
``sail_plan.reef_min`` in steps of :data:`REEF_STEP` (the ORC "flat" is the sheet,
which every solve already optimises). The spinnaker is flown unreefed (in a
breeze the crew drops it rather than reef under it).

The polar of each candidate comes from the same method (equilibrium or
simulation); every cell keeps the fastest converged candidate, except that a
reef must win by more than :data:`REEF_MIN_GAIN` over the fastest less-reefed
candidate (a crew shakes out a reef that buys nothing; it also keeps solver noise
from picking a reef in light air). ``info["sail_set"]`` (a grid of set names,
``polar.json`` ``vpp.sail_set``) and ``info["reef"]`` (a grid of reef factors,
``polar.json`` ``vpp.reef``) say what each cell used. A single-wing boat (no sail
plan) has one candidate: ``main``, reef 1.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from sail_sim.boat import BoatParams
from sail_sim.coefficients import GenericCoefficients
from sail_sim.params import ModelParams, model_params
from sail_sim.sailplan import SET_NAMES, SET_SPINNAKER, SET_UPWIND
from sail_sim.vpp.grid import VppGrid
from sail_sim.vpp.newton import FAILED
from sail_sim.vpp.result import PolarResult

PolarFn = Callable[[ModelParams, VppGrid], PolarResult]
"""Solve one candidate's polar on a grid (the equilibrium or the simulation method)."""

REEF_STEP = 0.1
"""Spacing of the reef levels the VPP tries (fraction of full hoist)."""
REEF_MIN_GAIN = 0.002
"""A reefed candidate must be faster than the best less-reefed one by more than this fraction."""


def reef_levels(boat: BoatParams) -> tuple[float, ...]:
    """Reef factors the VPP tries, full hoist first: 1, 1 - step, ... down to ``sail_plan.reef_min``."""
    sp = boat.sail_plan
    lo = 1.0 if sp is None else sp.reef_min
    n = math.floor((1.0 - lo) / REEF_STEP + 1e-9)
    levels = [round(1.0 - k * REEF_STEP, 6) for k in range(n + 1)]
    if levels[-1] - lo > 1e-9:
        levels.append(round(lo, 6))
    return tuple(levels)


def candidate_sets(boat: BoatParams) -> tuple[int, ...]:
    """The sail sets the VPP tries for this boat (indices into :data:`sail_sim.sailplan.SET_NAMES`)."""
    sp = boat.sail_plan
    if sp is None:
        return (SET_UPWIND,)
    return (SET_UPWIND, SET_SPINNAKER) if sp.has_spinnaker else (SET_UPWIND,)


def candidates(boat: BoatParams) -> tuple[tuple[int, float], ...]:
    """``(sail_set, reef)`` pairs the VPP solves: the upwind set at every reef level, the spinnaker unreefed."""
    out = [(SET_UPWIND, r) for r in (reef_levels(boat) if boat.sail_plan is not None else (1.0,))]
    out += [(s, 1.0) for s in candidate_sets(boat) if s != SET_UPWIND]
    return tuple(out)


def pick_fastest(speeds: np.ndarray, reefs: np.ndarray) -> np.ndarray:
    """Index of the chosen candidate per cell: ``speeds`` (K, ...) (-inf = not converged), ``reefs`` (K,).

    The fastest, except that a candidate reefed deeper than the fastest less-reefed one must beat it
    by more than :data:`REEF_MIN_GAIN` (see the module docstring).
    """
    order = np.argsort(-np.asarray(reefs), kind="stable")  # full hoist first; ties keep the candidate order
    best = np.full(speeds.shape[1:], order[0], dtype=int)
    best_u = speeds[order[0]].copy()
    for k in order[1:]:
        u = speeds[k]
        deeper = reefs[k] < reefs[best]
        need = np.where(deeper & np.isfinite(best_u), best_u * (1.0 + REEF_MIN_GAIN), best_u)
        win = u > need
        best = np.where(win, k, best)
        best_u = np.where(win, u, best_u)
    return best


def _embed(sub: PolarResult | None, like: PolarResult, rows: np.ndarray, cols: np.ndarray) -> PolarResult:
    """``sub`` (solved on ``like.grid``'s rows x cols; None: nothing solved) on the whole grid, the rest ``failed``."""
    grid = like.grid

    def full(name: str) -> np.ndarray:
        out = np.full(grid.shape, math.nan)
        if sub is not None:
            out[np.ix_(rows, cols)] = getattr(sub, name)
        return out

    status = np.full(grid.shape, FAILED, dtype=like.status.dtype)
    if sub is not None:
        status[np.ix_(rows, cols)] = sub.status
    src = sub if sub is not None else like
    return PolarResult(boat=src.boat, method=src.method, grid=grid, speed_mps=full("speed_mps"),
                       sheet_rad=full("sheet_rad"), heel_rad=full("heel_rad"), leeway_rad=full("leeway_rad"),
                       rudder_rad=full("rudder_rad"), status=status, wall_s=sub.wall_s if sub is not None else 0.0,
                       info=dict(src.info))


def _speeds(r: PolarResult) -> np.ndarray:
    return np.where(r.converged, r.speed_mps, -np.inf)


def best_set_polar(boat: BoatParams, grid: VppGrid, solve: PolarFn,
                   coeffs: GenericCoefficients | None = None) -> PolarResult:
    """The fastest candidate per cell: ``solve(model_params(boat, coeffs=coeffs, sail_set=s, reef=r), g)``.

    Full hoist, the first reef level and the spinnaker are solved on the whole ``grid``; each deeper
    reef level only on the rows x columns holding a cell where the level above it was still the best
    upwind trim (the speed is unimodal in the reef: more sail drives harder and heels harder), so a
    light-air cell costs two reef levels, not all of them. ``info["cells_solved"]``: per candidate.
    """
    if boat.sail_plan is None:
        res = solve(model_params(boat, coeffs=coeffs), grid)
        res.info["sail_set"] = [["main"] * res.grid.shape[1] for _ in range(res.grid.shape[0])]
        res.info["reef"] = np.ones(res.grid.shape).tolist()
        return res
    cands = candidates(boat)
    results: list[PolarResult] = []
    solved: list[int] = []
    best_up = np.full(grid.shape, -np.inf)  # the best upwind speed so far, reef levels in descending order
    best_reef = np.ones(grid.shape)
    upwind_levels: list[float] = []
    for s, r in cands:
        mp = model_params(boat, coeffs=coeffs, sail_set=s, reef=r)
        if s == SET_UPWIND and len(upwind_levels) >= 2:
            active = best_reef == upwind_levels[-1]
            rows, cols = np.flatnonzero(active.any(axis=1)), np.flatnonzero(active.any(axis=0))
            sub = solve(mp, VppGrid(grid.tws_mps[rows], grid.twa_rad[cols])) if rows.size else None
            res = _embed(sub, results[0], rows, cols)
            solved.append(int(rows.size * cols.size))
        else:
            res = solve(mp, grid)
            solved.append(int(grid.tws_mps.size * grid.twa_rad.size))
        if s == SET_UPWIND:
            upwind_levels.append(r)
            u = _speeds(res)
            deeper = np.isfinite(best_up) & (r < best_reef)
            win = u > np.where(deeper, best_up * (1.0 + REEF_MIN_GAIN), best_up)
            best_up = np.where(win, u, best_up)
            best_reef = np.where(win, r, best_reef)
        results.append(res)
    speeds = np.stack([_speeds(x) for x in results])
    reefs = np.array([r for _, r in cands])
    pick = pick_fastest(speeds, reefs)
    first = results[0]

    def take(name: str) -> np.ndarray:
        arr = np.stack([getattr(x, name) for x in results])
        return np.asarray(np.take_along_axis(arr, pick[None], axis=0)[0])

    names = np.array([SET_NAMES[s] for s, _ in cands], dtype=object)[pick]
    info = dict(first.info)
    info["sail_set"] = names.tolist()
    info["sail_sets_tried"] = [SET_NAMES[s] for s in candidate_sets(boat)]
    info["reef"] = reefs[pick].round(6).tolist()
    info["reef_levels_tried"] = list(reef_levels(boat))
    info["cells_solved"] = [{"sail_set": SET_NAMES[s], "reef": r, "cells": n} for (s, r), n in zip(cands, solved,
                                                                                                  strict=True)]
    return PolarResult(boat=first.boat, method=first.method, grid=first.grid, speed_mps=take("speed_mps"),
                       sheet_rad=take("sheet_rad"), heel_rad=take("heel_rad"), leeway_rad=take("leeway_rad"),
                       rudder_rad=take("rudder_rad"), status=take("status"),
                       wall_s=sum(x.wall_s for x in results), info=info)
