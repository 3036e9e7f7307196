"""``sailbot sweep EXPERIMENT``: run an experiment (a grid of mission overrides x seeds) and tabulate it.

Every run's mission is validated before the first run starts (unknown keys, bad values, a missing base
mission: exit 2). Runs go through the in-process engine in parallel processes (``--jobs N``) or on a
Dask cluster (``--executor dask --scheduler ADDR``). Writes results.csv, table.md, trajectories.png,
vmg.png and runs/<run_id>/ to ``--out``, and prints the table. Exit code 0 when every run completed
(whatever the missions' success), 1 when some runs failed (they are listed in results.csv and table.md).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

NAME = "sweep"
HELP = "run an experiment: a grid of mission/pilot overrides x seeds, in parallel or on Dask; table and plots"

EXIT_RUNS_FAILED = 1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("experiment", metavar="EXPERIMENT",
                        help="experiment file, or a preset name in config/experiments/ (e.g. compass_period)")
    parser.add_argument("--out", metavar="DIR", type=Path, default=None,
                        help="output folder (default: bags/sweeps/<experiment name>)")
    parser.add_argument("--jobs", "-j", metavar="N", type=int, default=None,
                        help=f"parallel processes for --executor local (default: the CPU count, {os.cpu_count()})")
    parser.add_argument("--executor", default="local", choices=("local", "dask"),
                        help="local processes (default) or an existing Dask distributed cluster")
    parser.add_argument("--scheduler", metavar="ADDR", default=None,
                        help="Dask scheduler address for --executor dask, e.g. tcp://127.0.0.1:8786")
    parser.add_argument("--set", metavar="KEY=VALUE", dest="overrides", action="append", default=[],
                        help="override a mission value in every run, e.g. duration_s=600 (repeatable)")
    parser.add_argument("--seeds", metavar="LIST", default=None,
                        help="replace the experiment's seeds, e.g. 1-3 or 1,4,9")
    parser.add_argument("--run-plots", action="store_true", help="also write track.png and vmg.png for every run")
    parser.add_argument("--no-plots", action="store_true", help="skip the sweep's trajectories.png and vmg.png")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--dry-run", action="store_true",
                        help="expand and validate every run, print the settings and seeds, run nothing")


def run(args: argparse.Namespace) -> int:
    from sail_bringup.sweep import SweepOptions, load_experiment, parse_seeds, run_sweep, with_seeds

    exp = load_experiment(args.experiment)
    if args.seeds is not None:
        exp = with_seeds(exp, parse_seeds(args.seeds))
    jobs = args.jobs if args.jobs is not None else (os.cpu_count() or 1)
    options = SweepOptions(jobs=jobs, executor=args.executor, scheduler=args.scheduler, overrides=args.overrides,
                           run_plots=args.run_plots, plots=not args.no_plots, progress=not args.no_progress)
    out = args.out if args.out is not None else Path("bags") / "sweeps" / exp.name
    if args.dry_run:
        from sail_bringup.sweep import prepare

        runs, _ = prepare(exp, options)
        print(f"{exp.name}: {len(runs)} valid runs = {len(exp.settings)} settings x {len(exp.seeds)} seeds "
              f"({', '.join(map(str, exp.seeds))}) on {Path(runs[0].source).name}; would write to {out}")
        for st in exp.settings:
            print(f"  setting {st.index}: {st.label}")
        return 0
    result = run_sweep(exp, out, options)
    print(result.files["table"].read_text())
    n, failed = len(result.runs), result.n_failed
    where = f"--jobs {jobs}" if args.executor == "local" else f"dask at {args.scheduler}"
    print(f"{exp.name}: {n} runs ({n - failed} completed, {failed} failed) in {result.wall_time_s:.1f} s "
          f"({where}); outputs in {out}: " + ", ".join(p.name for p in result.files.values()))
    if failed:
        first = next(r for r in result.records.values() if r.get("status") != "ok")
        print(f"{failed} run(s) failed, e.g. {first['run_id']}: {first.get('error', '')}")
        return EXIT_RUNS_FAILED
    return 0
