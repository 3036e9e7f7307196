#!/usr/bin/env python3
"""How fast can the whole ROS graph run? Highest real-time factor with zero missed task periods.

Runs the default mission (first ``--sim-s`` seconds, noise as in the mission) through
``sailbot run --engine graph`` at increasing real-time factors, recorder included. A
factor passes when the simulator reports no overrun and no pilot node reports a watchdog
overrun (a task found late by more than its period). For every factor it prints the
overruns, and for the highest passing one the CPU use and peak memory of every node.
Figures, not assertions: the result depends on the machine and its load (printed).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import tempfile
import threading
import time
from pathlib import Path

import psutil

from sail_bringup.engine.registry import RunOptions
from sail_bringup.graph.run import GraphOptions, run_graph
from sail_bringup.mission import load_mission

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", "83")


class Sampler(threading.Thread):
    """Samples CPU time and RSS of every node process of a run (by its parameter file)."""

    def __init__(self, run_dir: Path) -> None:
        super().__init__(daemon=True)
        self.run_dir, self.stop_flag = run_dir, threading.Event()
        self.cpu_s: dict[str, float] = {}
        self.rss_peak: dict[str, int] = {}
        self.first: dict[str, float] = {}
        self.last: dict[str, float] = {}

    def run(self) -> None:
        me = psutil.Process()
        rx = re.compile(re.escape(str(self.run_dir / "params")) + r"/(\w+)\.yaml")
        while not self.stop_flag.is_set():
            for p in me.children(recursive=True):
                try:
                    m = rx.search(" ".join(p.cmdline()))
                    if not m:
                        continue
                    name = m.group(1)
                    t = p.cpu_times()
                    self.cpu_s[name] = t.user + t.system
                    self.rss_peak[name] = max(self.rss_peak.get(name, 0), p.memory_info().rss)
                    now = time.monotonic()
                    self.first.setdefault(name, now)
                    self.last[name] = now
                except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
                    continue
            time.sleep(0.2)


def overruns(run_dir: Path) -> dict[str, int]:
    out: dict[str, int] = {}
    for log in (run_dir / "logs").glob("*.log"):
        text = log.read_text(errors="replace")
        m = re.search(r"sim_node: \d+ steps, .*?, (\d+) overruns", text)
        if m:
            out[log.stem] = int(m.group(1))
        m = re.search(r"task statistics: (\d+) overruns in all", text)
        if m:
            out[log.stem] = int(m.group(1))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rtf", default="10,20,30,50,75,100", help="real-time factors to try, ascending")
    ap.add_argument("--sim-s", type=float, default=600.0, help="simulated seconds per trial")
    ap.add_argument("--mission", default="default")
    args = ap.parse_args()
    base = Path(tempfile.mkdtemp(prefix="sailbot-bench-graph-"))
    mission = load_mission(args.mission, [f"duration_s={args.sim_s}"])
    print(f"machine: {psutil.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start")
    print(f"{'rtf':>6} {'wall s':>8} {'achieved':>9} {'sim overruns':>13} {'pilot overruns':>15}  verdict")
    best: tuple[float, Sampler, float] | None = None
    for rtf in [float(x) for x in args.rtf.split(",")]:
        run_dir = base / f"rtf{rtf:g}"
        sampler = Sampler(run_dir)
        sampler.start()
        t0 = time.monotonic()
        res = run_graph(mission, run_dir, RunOptions(progress=False, plots=False, stop_when_done=False),
                        GraphOptions(real_time_factor=rtf))
        wall = time.monotonic() - t0
        sampler.stop_flag.set()
        sampler.join()
        ov = overruns(run_dir)
        sim_ov = ov.get("sim_node", -1)
        pilot_ov = sum(v for k, v in ov.items() if k != "sim_node")
        ok = sim_ov == 0 and pilot_ov == 0
        span = max(sampler.last.get("sim_node", t0) - sampler.first.get("sim_node", t0), 1e-9)
        print(f"{rtf:6g} {wall:8.1f} {res.sim_time_s / span:9.1f} {sim_ov:13d} {pilot_ov:15d}  "
              f"{'pass' if ok else 'FAIL'}", flush=True)
        if ok:
            best = (rtf, sampler, span)
    if best is None:
        print("no real-time factor passed")
        return 0
    rtf, s, span = best
    print(f"\nhighest real-time factor with zero overruns: {rtf:g}x")
    print(f"per node at {rtf:g}x (CPU % of one core over the run, peak RSS):")
    total = 0
    for name in sorted(s.rss_peak):
        total += s.rss_peak[name]
        print(f"  {name:24} {100 * s.cpu_s.get(name, 0.0) / span:6.1f} %  {s.rss_peak[name] / 2**20:7.1f} MB")
    print(f"  {'whole graph':24} {'':8} {total / 2**20:7.1f} MB (goal: under 1536 MB)")
    shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
