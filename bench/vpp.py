#!/usr/bin/env python3
"""VPP benchmark: First Class 8 on the issue's grid (7 TWS x 31 TWA).

Prints the wall time of

1. the equilibrium method (first call, which may include numba compilation, and a
   second, warm call; goal < 3 s);
2. the batched simulation method (one Simulator batch per sheet evaluation), on one thread and on
   every core (``threads``);
3. a naive sequential simulation, one cell and one sheet candidate at a time (the
   same algorithm with batches of one boat, the way paper 1 describes it). It is
   timed on a representative subset of cells and extrapolated to the full grid;
   the output says so. Goal: the batched simulation >= 20x faster.

Usage: ``.venv/bin/python bench/vpp.py [--boat first_class_8] [--subset-tws-kn 6,20] [--subset-twa-deg 45,90,150]``
Figures, not assertions: they depend on the machine and its load (printed).
"""

from __future__ import annotations

import argparse
import os
import time

from sail_sim.advance import max_threads
from sail_sim.boat import load_boat
from sail_sim.vpp.compare import compare
from sail_sim.vpp.equilibrium import equilibrium_polar
from sail_sim.vpp.grid import VppGrid
from sail_sim.vpp.simulation import simulation_polar


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--boat", default="first_class_8")
    ap.add_argument("--subset-tws-kn", default="6,20")
    ap.add_argument("--subset-twa-deg", default="45,90,150")
    args = ap.parse_args()
    boat = load_boat(args.boat)
    grid = VppGrid.from_specs()
    n_cells = grid.shape[0] * grid.shape[1]
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; boat {boat.name}; "
          f"grid {grid.shape[0]} TWS x {grid.shape[1]} TWA = {n_cells} cells")
    t = time.perf_counter()
    eq = equilibrium_polar(boat, grid)
    first = time.perf_counter() - t
    eq = equilibrium_polar(boat, grid)
    print(f"equilibrium:          {first:7.2f} s first call (with any numba compilation), {eq.wall_s:6.2f} s warm "
          f"(goal < 3 s); {eq.n_failed} not converged")
    sim = simulation_polar(boat, grid)
    print(f"simulation, batched:  {sim.wall_s:7.2f} s; {sim.info['boats_simulated']} boat runs in "
          f"{sim.info['batches']} batches, {sim.info['steps']} batch steps; {sim.n_failed} not converged")
    print(f"  cross-check vs equilibrium: {compare(eq, sim).summary()}")
    threads = max_threads()  # numba's limit: the CPUs this process may use, or NUMBA_NUM_THREADS
    if threads > 1:  # the same batches on every core (Simulator(threads=...): batches of >= 128 boats)
        simulation_polar(boat, VppGrid.from_specs(tws_kn="6", twa_deg="30:180:5"), threads=threads)  # compile/load
        par = simulation_polar(boat, grid, threads=threads)
        same = all(getattr(par, f).tobytes() == getattr(sim, f).tobytes() for f in ("speed_mps", "sheet_rad", "status"))
        print(f"simulation, batched on {threads} threads: {par.wall_s:7.2f} s ({sim.wall_s / par.wall_s:.2f}x the one "
              f"thread's); {'the same' if same else 'NOT the same'} polar, bit for bit")
    sub = VppGrid.from_specs(tws_kn=args.subset_tws_kn, twa_deg=args.subset_twa_deg)
    n_sub = sub.shape[0] * sub.shape[1]
    naive = simulation_polar(boat, sub, batched=False)
    per_cell = naive.wall_s / n_sub
    full = per_cell * n_cells
    print(f"simulation, naive:    {naive.wall_s:7.2f} s for a subset of {n_sub} cells (TWS {args.subset_tws_kn} kn x "
          f"TWA {args.subset_twa_deg} deg; {naive.info['boats_simulated']} single-boat runs), "
          f"{per_cell:.2f} s per cell")
    print(f"  EXTRAPOLATED to {n_cells} cells: {full:7.1f} s")
    print(f"speed-up batched vs naive (extrapolated): {full / sim.wall_s:6.1f}x (goal >= 20x)")


if __name__ == "__main__":
    main()
