"""``sailbot vpp``: compute a boat's polar by equilibrium, by simulation, or both (cross-checked).

Writes into ``--out``: ``polar.csv``, ``polar.json`` and ``polar.png`` (the
equilibrium polar when it ran, else the simulation's). With ``--method both`` the
simulation polar goes to ``--out/simulation/`` and ``compare.csv`` holds the
relative deviation per cell (percent; empty where not compared); the largest
deviation is printed and stored in ``polar.json`` (``vpp.cross_check``).
Wind speeds in knots (``--tws-kn``, default 6,8,10,12,14,16,20) or m/s
(``--tws-mps``); angles in degrees; lists like ``6,8,10`` or ranges ``30:180:5``.
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sail_sim.vpp.compare import Comparison
    from sail_sim.vpp.result import PolarResult

NAME = "vpp"
HELP = "compute a boat's polar (equilibrium, simulation or both, cross-checked); write polar.csv/.json/.png"
METHODS = ("equilibrium", "simulation", "both")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--boat", required=True, metavar="FILE", help="boat file or preset name (config/boats)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--tws-kn", metavar="LIST", default=None,
                   help="true wind speeds in knots: list or start:stop:step (default 6,8,10,12,14,16,20)")
    g.add_argument("--tws-mps", metavar="LIST", default=None, help="true wind speeds in m/s (instead of --tws-kn)")
    p.add_argument("--twa-deg", metavar="LIST", default="30:180:5",
                   help="true wind angles in degrees, within [0, 180] (default 30:180:5)")
    p.add_argument("--method", choices=METHODS, default="equilibrium",
                   help="equilibrium (fast, steady force balance), simulation (the paper's method, batched) or "
                        "both (cross-check; default equilibrium)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder (created)")
    p.add_argument("--sheet-scan", type=int, default=10, metavar="K",
                   help="sheet candidates of the coarse scan before golden-section refinement (default 10)")
    p.add_argument("--trim-keep", type=float, default=0.99, metavar="F",
                   help="report the sheet eased out from the fastest while the speed stays >= F of the best, off "
                        "the stall edge (default 0.99; 1 = the fastest trim)")
    p.add_argument("--threads", type=int, default=1, metavar="N",
                   help="simulation method: step each batch's boats on N threads, e.g. the machine's cores (the "
                        "same polar; the first run with N > 1 compiles the threaded kernels, about 1 min, then "
                        "cached; default 1)")
    p.add_argument("--no-plot", action="store_true", help="skip polar.png")


def _check(args: argparse.Namespace) -> None:
    from sail_sim.vpp.errors import VppInputError

    if not 3 <= args.sheet_scan <= 60:
        raise VppInputError(f"--sheet-scan {args.sheet_scan} is out of range; allowed: 3-60")
    if not 0.9 <= args.trim_keep <= 1.0:
        raise VppInputError(f"--trim-keep {args.trim_keep} is out of range; allowed: 0.9-1.0")
    from sail_sim.advance import max_threads

    cores = max_threads()
    if not 1 <= args.threads <= cores:
        raise VppInputError(f"--threads {args.threads} is out of range; allowed: 1-{cores} (the CPUs this process "
                            "may use, or NUMBA_NUM_THREADS)")


def _write_compare(path: Path, res: PolarResult, cmp: Comparison) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["tws_mps", *(f"{a:g}" for a in res.grid.twa_deg)])
        for tws, row in zip(res.grid.tws_mps, cmp.deviation, strict=True):
            w.writerow([f"{tws:.6g}", *("" if not math.isfinite(v) else f"{100 * v:.4f}" for v in row)])


def _report(res: PolarResult) -> None:
    import numpy as np

    from sail_msgs_py.frames import mps_to_knots

    print(f"{res.method}: {res.grid.shape[0]} TWS x {res.grid.shape[1]} TWA in {res.wall_s:.2f} s; "
          f"{res.n_failed} cell(s) not converged, {res.n_no_drive} with no drive")
    print("  TWS kn | best upwind TWA deg, VMG kn | best downwind TWA deg, VMG kn | top speed kn")
    for i, v in enumerate(res.vmg()):
        top = res.speed_mps[i]
        top_kn = float(mps_to_knots(float(np.nanmax(top)))) if np.any(np.isfinite(top)) else math.nan
        print(f"  {float(mps_to_knots(v.tws_mps)):6.1f} | {math.degrees(v.upwind_twa_rad):6.1f} "
              f"{float(mps_to_knots(v.upwind_vmg_mps)):5.2f}           | {math.degrees(v.downwind_twa_rad):6.1f} "
              f"{float(mps_to_knots(v.downwind_vmg_mps)):5.2f}             | {top_kn:5.2f}")


def run(args: argparse.Namespace) -> int:
    import numpy as np
    from tqdm import tqdm

    from sail_sim.boat import load_boat
    from sail_sim.vpp.compare import compare
    from sail_sim.vpp.equilibrium import equilibrium_polar
    from sail_sim.vpp.grid import VppGrid
    from sail_sim.vpp.output import write_polar
    from sail_sim.vpp.plot import plot_polar
    from sail_sim.vpp.sail_sets import best_set_polar
    from sail_sim.vpp.simulation import simulation_polar

    _check(args)
    grid = VppGrid.from_specs(tws_kn=args.tws_kn, tws_mps=args.tws_mps, twa_deg=args.twa_deg)
    boat = load_boat(args.boat)
    out = Path(args.out)
    keep = None if args.trim_keep >= 1.0 else args.trim_keep
    n_tws, n_twa = grid.shape
    print(f"{boat.name}: {n_tws} TWS x {n_twa} TWA, method {args.method}")
    eq = sim = None
    if args.method in ("equilibrium", "both"):
        with tqdm(desc="equilibrium", unit="batch", leave=False) as bar:
            eq = best_set_polar(boat, grid, lambda mp, g: equilibrium_polar(boat, g, n_scan=args.sheet_scan,
                                                                             progress=bar.update, keep_frac=keep,
                                                                             mp=mp))
        _report(eq)
    if args.method in ("simulation", "both"):
        if args.threads > 1:
            print(f"simulation on {args.threads} threads (batches of 128 boats or more; numba's JIT: the first "
                  "run compiles the threaded kernels, about a minute, then they are cached)")
        with tqdm(desc="simulation", unit="step", unit_scale=True, leave=False) as bar:
            sim = best_set_polar(boat, grid, lambda mp, g: simulation_polar(boat, g, n_scan=args.sheet_scan,
                                                                            progress=bar.update, keep_frac=keep,
                                                                            mp=mp, threads=args.threads))
        _report(sim)
    main = eq if eq is not None else sim
    assert main is not None
    if not np.any(main.converged):
        print(f"sailbot vpp: no cell converged for {boat.name}; nothing written")
        return 1
    extra: dict = {"grid": {"tws_mps": grid.tws_mps.round(6).tolist(), "twa_deg": grid.twa_deg.round(6).tolist()},
                   "boat_file": _display_path(boat.source_path)}
    if eq is not None and sim is not None:
        cmp = compare(eq, sim)
        print(f"cross-check simulation vs equilibrium: {cmp.summary()}")
        extra["cross_check"] = {"max_abs_deviation": None if not math.isfinite(cmp.max_abs_deviation)
                                else round(cmp.max_abs_deviation, 6), "tws_mps": cmp.worst_tws_mps
                                if math.isfinite(cmp.worst_tws_mps) else None,
                                "twa_deg": cmp.worst_twa_deg if math.isfinite(cmp.worst_twa_deg) else None,
                                "cells_compared": cmp.cells_compared, "min_speed_mps": cmp.min_speed_mps,
                                "converged_in_one_only": cmp.converged_in_one_only,
                                "simulation_wall_s": round(sim.wall_s, 3)}
        write_polar(sim, out / "simulation")
        if not args.no_plot:
            plot_polar(sim, out / "simulation" / "polar.png", boat.hull_speed_mps)
        _write_compare(out / "compare.csv", eq, cmp)
        print(f"wrote {out / 'simulation'}/polar.csv, polar.json" + ("" if args.no_plot else ", polar.png")
              + f" and {out / 'compare.csv'}")
    paths = write_polar(main, out, extra)
    if not args.no_plot:
        paths = (*paths, plot_polar(main, out / "polar.png", boat.hull_speed_mps))
    print("wrote " + ", ".join(str(p) for p in paths))
    return 0


def _display_path(path: str) -> str:
    """The boat file relative to the current folder when it lies below it (no machine paths in polars)."""
    from pathlib import Path

    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)
