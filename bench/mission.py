"""Benchmark the in-process engine: real-time factor of the default mission, peak RSS of a 24-hour leg.

Prints figures and ratios (no assertions). Goals: at least 5,000x real time on the default mission
(issue 18; 1,000x in issue 5), and under 300 MB peak RSS for 24 simulated hours of ``microtransat_leg``
(the trajectory is streamed to disk, not held in memory). Beside the real-time factor, the fraction
of the limit: the mission's real-time factor (CPU) against the bare single-boat kernel's on the same
boat and environment (``Simulator.advance`` of many steps in one call, nothing read in between).

Usage: ``.venv/bin/python bench/mission.py [--hours H] [--skip-rss]``
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
RTF_GOAL = 5000.0
RSS_GOAL_MB = 300.0


def real_time_factor(repeats: int = 3) -> None:
    from sail_bringup.engine import RunOptions, get_engine
    from sail_bringup.mission import load_mission

    engine = get_engine("inprocess")
    mission = load_mission("default")
    opts = RunOptions(progress=False, plots=False, stop_when_done=False)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        first = engine(mission, Path(tmp) / "cold", opts)
        cold_s = time.perf_counter() - t0
        walls, cpus = [], []
        for k in range(repeats):
            c0 = time.process_time()
            res = engine(mission, Path(tmp) / f"warm{k}", opts)
            cpus.append(time.process_time() - c0)
            walls.append(res.wall_time_s)
    best = min(walls)
    sim_s = first.sim_time_s
    print(f"default mission ({mission.name}, pilot {mission.strategy}, physics dt {first.summary['dt_s']} s): "
          f"{sim_s:.0f} s simulated")
    print(f"  cold run (incl. numba compile / imports): {cold_s:.2f} s wall")
    print(f"  warm runs: best {best:.3f} s, median {sorted(walls)[len(walls) // 2]:.3f} s wall")
    rtf = sim_s / best
    print(f"  real-time factor: {rtf:,.0f}x (goal >= {RTF_GOAL:,.0f}x: {'met' if rtf >= RTF_GOAL else 'NOT met'})")
    cpu = min(cpus)
    print(f"  CPU time of a whole run (setup, loop, files): best {cpu:.3f} s -> {sim_s / cpu:,.0f}x simulated "
          f"per CPU second (less sensitive to other load on the machine; load average now "
          f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; goal {RTF_GOAL:,.0f}x: "
          f"{'met' if sim_s / cpu >= RTF_GOAL else 'NOT met'})")
    kern = kernel_rtf(mission, sim_s)
    print(f"  bare single-boat kernel, same boat and environment: {kern:,.0f}x real time per CPU second; "
          f"the mission reaches {sim_s / cpu / kern:.0%} of it (the rest: sensors, pilot, rows, files)")


def kernel_rtf(mission: object, sim_s: float) -> float:
    """Simulated seconds per CPU second of the mission's simulator alone, advanced in 2,000-step calls."""
    from sail_bringup.engine.world import build_world

    sim = build_world(mission).sim  # type: ignore[arg-type]
    n = round(sim_s / sim.dt_s)
    sim.advance(2, 0.0, 0.6)
    best = float("inf")
    for _ in range(3):
        c0, k = time.process_time(), 0
        while k < n:
            k += sim.advance(min(2000, n - k), 0.02, 0.6)
        best = min(best, time.process_time() - c0)
    return n * sim.dt_s / best


def peak_rss(hours: float) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [
            sys.executable, "-m", "sail_bringup.cli.main", "run", "microtransat_leg", "--engine", "inprocess",
            "--out", str(Path(tmp) / "leg"), "--no-progress", "--full-duration",
            "--set", f"duration_s={hours * 3600.0:g}",
        ]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
        wall = time.perf_counter() - t0
        if proc.returncode != 0:
            print(f"microtransat_leg run failed (exit {proc.returncode}):\n{proc.stderr[-2000:]}")
            return
        rss_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0  # Linux: KiB
        traj = Path(tmp) / "leg" / "trajectory.csv"
        size_mb = traj.stat().st_size / 1e6
        rows = sum(1 for _ in traj.open()) - 1
    print(f"microtransat_leg, {hours:g} h simulated: {wall:.1f} s wall ({hours * 3600 / wall:,.0f}x real time)")
    print(f"  trajectory.csv: {rows:,} rows, {size_mb:.1f} MB on disk")
    print(f"  peak RSS: {rss_mb:.0f} MB (goal < {RSS_GOAL_MB:.0f} MB: {'met' if rss_mb < RSS_GOAL_MB else 'NOT met'})")
    print(f"  run: {proc.stdout.strip().splitlines()[0] if proc.stdout.strip() else ''}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=24.0, help="simulated hours of microtransat_leg (default 24)")
    ap.add_argument("--repeats", type=int, default=3, help="warm runs of the default mission (default 3)")
    ap.add_argument("--skip-rss", action="store_true", help="only the real-time factor")
    args = ap.parse_args()
    real_time_factor(args.repeats)
    if not args.skip_rss:
        peak_rss(args.hours)
    return 0


if __name__ == "__main__":
    sys.exit(main())
