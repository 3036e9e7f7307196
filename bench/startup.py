"""Benchmark whole ``sailbot open-loop`` processes: start-up (``--duration 1``) and a 1500 s run (30,000 rows).

Each figure is the best of ``--repeats`` runs, in wall time and in CPU time (user + sys, which other load
on the machine disturbs less), warm: after a first run that fills numba's and Python's bytecode caches
(``PYTHONDONTWRITEBYTECODE`` is dropped for the runs). Three ways of running are measured, interleaved:

- on the ahead-of-time kernels (:mod:`sail_sim.aot`, the default after ``make setup``);
- on numba's JIT with a warm cache (``SAILBOT_AOT=0``);
- with ``--baseline REV``: the code of another commit (checked out into a temporary git worktree and run
  with this venv, its numba cache warmed first). ``ef2ca27`` is the code before issue 18.

Goals (issue 18): start-up <= 0.5 s (wall and CPU); ``--duration 1500`` >= 10x faster than before
issue 18, in wall time: how long a user waits. Its CPU time is printed beside it but is not the
measure: the command formats its CSV on a second thread while the physics runs, so it uses more CPU
than wall time. Prints figures and ratios, asserts nothing.

Usage: ``.venv/bin/python bench/startup.py [--repeats 5] [--baseline ef2ca27]``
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
PACKAGES = ("sail_msgs_py", "sail_sim", "sail_pilot", "sail_drivers", "sail_bringup")
OPEN_LOOP = ["open-loop", "--boat", "first_class_8", "--wind-from-deg", "0", "--wind-mps", "5", "--rudder-deg", "3",
             "--sheet-deg", "30", "--gust-speed-sigma-mps", "0.8", "--current-mps", "0.3", "--waves-height-m", "0.3",
             "--waves-period-s", "3.5"]
STARTUP_GOAL_S = 0.5
SPEEDUP_GOAL = 10.0


def one_run(kind: tuple[dict[str, str], Path], duration_s: float, out: Path) -> tuple[float, float]:
    """(wall s, CPU s) of one whole process, run with ``kind`` = (environment, working directory)."""
    env, cwd = kind
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-m", "sail_bringup.cli.main", *OPEN_LOOP, "--duration", f"{duration_s:g}",
                          "--out", str(out)], env=env, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        raise SystemExit(f"open-loop failed (exit {res.returncode}) in {cwd}:\n{res.stderr[-2000:]}")
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5, help="runs of each kind (default 5), best one reported")
    ap.add_argument("--baseline", metavar="REV", help="also run the code of this commit (e.g. ef2ca27)")
    args = ap.parse_args()

    from sail_sim.aot import loader

    print(f"sailbot open-loop, whole process (first_class_8, gusts, current and waves on); {loader.status()}")
    # a warm start: Python's bytecode cache written and used, like numba's (some shells set this variable)
    base = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    kinds: dict[str, tuple[dict[str, str], Path]] = {
        "ahead-of-time": ({**base, "SAILBOT_AOT": "1"}, REPO),
        "numba JIT": ({**base, "SAILBOT_AOT": "0"}, REPO),
    }
    with tempfile.TemporaryDirectory(prefix="sailbot-startup-") as tmp:
        if args.baseline:
            tree = Path(tmp) / "baseline"
            subprocess.run(["git", "-C", str(REPO), "worktree", "add", "--detach", str(tree), args.baseline],
                           check=True, capture_output=True)
            # its own packages and its own config/ (boat files gained keys since), this venv
            kinds[f"baseline {args.baseline}"] = (
                {**base, "PYTHONPATH": os.pathsep.join(str(tree / "src" / p) for p in PACKAGES)}, tree)
        try:
            for kind in kinds.values():  # warm every numba cache (and the page cache)
                one_run(kind, 1.0, Path(tmp) / "warm.csv")
            best: dict[tuple[str, float], tuple[float, float]] = {}
            for _ in range(args.repeats):
                for duration in (1.0, 1500.0):
                    for name, kind in kinds.items():
                        w, c = one_run(kind, duration, Path(tmp) / "run.csv")
                        bw, bc = best.get((name, duration), (float("inf"), float("inf")))
                        best[(name, duration)] = (min(w, bw), min(c, bc))
        finally:
            if args.baseline:
                subprocess.run(["git", "-C", str(REPO), "worktree", "remove", "--force", str(Path(tmp) / "baseline")],
                               check=False, capture_output=True)
    for duration in (1.0, 1500.0):
        print(f"  --duration {duration:g}:")
        for name in kinds:
            w, c = best[(name, duration)]
            print(f"    {name:24} {w:6.2f} s wall, {c:6.2f} s CPU (best of {args.repeats})")
    w, c = best[("ahead-of-time", 1.0)]
    print(f"  start-up on the ahead-of-time kernels: {w:.2f} s wall, {c:.2f} s CPU (goal <= {STARTUP_GOAL_S} s: "
          f"{'met' if max(w, c) <= STARTUP_GOAL_S else 'NOT met'})")
    if args.baseline:
        bw, bc = best[(f"baseline {args.baseline}", 1500.0)]
        w, c = best[("ahead-of-time", 1500.0)]
        print(f"  --duration 1500 against {args.baseline}: {bw / w:.1f}x faster in wall time (goal >= "
              f"{SPEEDUP_GOAL:g}x: {'met' if bw / w >= SPEEDUP_GOAL else 'NOT met'}); {bc / c:.1f}x less CPU time "
              f"(the CSV formatted on a second core: {c / w:.2f} s of CPU per s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
