"""Benchmark: wall time of a 40-run sweep with --jobs 1 against --jobs 2 (goal: ratio <= 0.60).

    .venv/bin/python bench/sweep.py [--experiment compass_period] [--seeds 1-8] [--set duration_s=1823]

Runs the in-process engine through :func:`sail_bringup.sweep.run_sweep` twice into a temporary folder
(no per-run plots, no sweep plots, so it times the runs themselves), checks that both give the same
results.csv, and prints both wall times and their ratio, with the CPU time used and the load average
(on a shared machine a wall-time ratio only means something when the load is low). Prints figures;
asserts nothing about time.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from sail_bringup.sweep import SweepOptions, load_experiment, parse_seeds, run_sweep, with_seeds
from sail_bringup.sweep.driver import code_version


def _busy(cpu_s: float) -> int:
    """Burn ``cpu_s`` of CPU time (the control task: pure Python, no I/O, no imports)."""
    t0, n = time.process_time(), 0
    while time.process_time() - t0 < cpu_s:
        n += 1
    return n


def control_ratio(tasks: int = 8, cpu_s: float = 0.5) -> tuple[float, float]:
    """(wall with 1 process, wall with 2 spawned processes) for ``tasks`` pure-CPU tasks: the speed-up
    this machine gives a process group right now. Linux shares the CPU between sessions (autogroups),
    not processes, so on a machine busy with other sessions two workers may get no more than one."""
    import concurrent.futures as cf
    import multiprocessing

    t0 = time.perf_counter()
    for _ in range(tasks):
        _busy(cpu_s)
    one = time.perf_counter() - t0
    with cf.ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as ex:
        list(ex.map(_busy, [0.01, 0.01]))  # start both workers before timing
        t0 = time.perf_counter()
        list(ex.map(_busy, [cpu_s] * tasks))
        two = time.perf_counter() - t0
    return one, two


def _cpu_s() -> float:
    """CPU seconds of this process and its reaped children (the pool's workers once it has shut down)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--experiment", default="compass_period", help="experiment preset or file")
    p.add_argument("--seeds", default="1-8", help="seeds (default 1-8: 5 settings x 8 seeds = 40 runs)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--jobs", type=int, nargs="+", default=[1, 2], help="job counts to time (default 1 2)")
    p.add_argument("--batches", type=int, default=2,
                   help="batches timed per job count (default 2: the second reuses the live worker pool)")
    p.add_argument("--no-warmup", action="store_true",
                   help="skip the untimed 10 s run that imports and JIT-compiles the engine in this process first")
    args = p.parse_args(argv)
    exp = with_seeds(load_experiment(args.experiment), parse_seeds(args.seeds))
    print(f"{exp.name}: {exp.n_runs} runs ({len(exp.settings)} settings x {len(exp.seeds)} seeds), "
          f"overrides {args.overrides or 'none'}; {os.cpu_count()} CPUs; load {os.getloadavg()[0]:.2f}; "
          f"code {code_version()}")
    walls: dict[int, float] = {}
    texts: dict[int, bytes] = {}
    with tempfile.TemporaryDirectory(prefix="sailbot-bench-sweep-") as tmp:
        if not args.no_warmup:  # so that --jobs 1 is not charged for the imports and numba compilation
            warm = with_seeds(exp, exp.seeds[:1])
            run_sweep(warm, Path(tmp) / "warmup", SweepOptions(jobs=1, overrides=[*args.overrides, "duration_s=10"],
                                                               plots=False, progress=False))
        from sail_bringup.sweep.executors import shutdown_pools

        for jobs in args.jobs:
            c0 = _cpu_s()
            batch_walls = []
            for batch in range(args.batches):
                l0, t0 = os.getloadavg()[0], time.perf_counter()
                res = run_sweep(exp, Path(tmp) / f"j{jobs}b{batch}",
                                SweepOptions(jobs=jobs, overrides=args.overrides, plots=False, progress=True))
                wall = time.perf_counter() - t0
                batch_walls.append(wall)
                texts.setdefault(jobs, res.files["results"].read_bytes())
                same = res.files["results"].read_bytes() == texts[jobs]
                sim = sum(r.get("sim_time_s", 0.0) or 0.0 for r in res.records.values() if r.get("status") == "ok")
                print(f"--jobs {jobs} batch {batch + 1}: {wall:.1f} s wall for {len(res.runs)} runs "
                      f"({res.n_failed} failed), {wall / len(res.runs):.2f} s/run, {sim:.0f} s simulated "
                      f"({sim / wall:.0f}x real time overall); results.csv as batch 1: {same}; load average "
                      f"{l0:.2f} -> {os.getloadavg()[0]:.2f}" + (" (the same live workers: no start-up)"
                                                                 if batch and jobs > 1 else ""), flush=True)
            shutdown_pools()  # the workers exit, so their CPU time is counted
            walls[jobs] = batch_walls[0]
            cpu = _cpu_s() - c0
            print(f"--jobs {jobs}: CPU {cpu:.1f} s over {args.batches} batch(es) (this process and its workers), "
                  f"CPU/wall {cpu / sum(batch_walls):.2f}", flush=True)
    one, two = control_ratio()
    print(f"control (8 x 0.5 s of pure CPU): 1 process {one:.1f} s, 2 processes {two:.1f} s, ratio {two / one:.3f} "
          f"(what this machine allows right now; ~0.5 on an idle 2-core machine)")
    ref = args.jobs[0]
    for jobs in args.jobs[1:]:
        ratio = walls[jobs] / walls[ref]
        print(f"ratio wall(--jobs {jobs}) / wall(--jobs {ref}) = {ratio:.3f} (goal <= 0.60: "
              f"{'met' if ratio <= 0.60 else 'NOT met'}); results.csv identical: {texts[jobs] == texts[ref]}"
              + ("" if texts[jobs] == texts[ref] else " (did the code or a config file change between the runs?)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
