#!/usr/bin/env python3
"""How fast can the whole ROS graph run? Highest real-time factor with zero missed task periods.

Runs the default mission (first ``--sim-s`` seconds, noise as in the mission) through
``sailbot run --engine graph`` at increasing real-time factors, recorder included. A
factor passes when the simulator reports no overrun and no pilot node reports a watchdog
overrun (a task found late by more than its period, i.e. a missed period). For every
factor it prints the achieved factor and the overruns; for the highest passing one, the
CPU use (over the simulated part of the run, start-up excluded) and the peak memory of
every node, and of the launcher's monitor (this process). Then the lock-step real-time factor:
the whole ``--mission`` in ``--lockstep`` (every node acknowledges every step), simulated seconds
per wall second between the simulator's start and stop, and whether its summary equals the
in-process engine's in every shared field (zero divergence).
With ``--live`` the live view runs too (``foxglove_node``, as ``sailbot run --live``) with two
Foxglove clients subscribed to every topic: one reads everything, one never reads after
subscribing (the slow client the server must drop for), in a process of their own at the default
priority. It prints the node's CPU, the bytes per second it forwarded, what the reading client
received, the clients' CPU and the outbox-full reports.
The free-running trials run as ``sailbot run --realtime`` does (the simulator, the sensors and the
pilot at real-time priority ``SCHED_FIFO`` where the machine permits it; printed per trial);
``--no-realtime`` measures them at normal priority.
Figures, not assertions: the result depends on the machine and its load (printed).
"""

from __future__ import annotations

import argparse
import asyncio
import os
import re
import shutil
import socket
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import psutil

from sail_bringup.engine.registry import RunOptions
from sail_bringup.graph.overruns import node_overruns
from sail_bringup.graph.run import GraphOptions, run_graph
from sail_bringup.mission import load_mission
from sail_msgs_py.lifeline import DEFAULT_RT_PRIORITY

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("ROS_DOMAIN_ID", "83")
MONITOR = "sailbot run (monitor)"


CLIENTS = "live clients (bench)"


class LiveClients:
    """Two Foxglove protocol clients (tests/foxglove_client.py) subscribed to every advertised topic, in a
    process of their own (as a Foxglove app would be; its CPU is shown apart): one reads all the time, the
    other stops reading once subscribed."""

    def __init__(self, port: int) -> None:
        import multiprocessing as mp

        ctx = mp.get_context("spawn")
        self.stop_flag = ctx.Event()
        self._result = ctx.Queue()
        self._proc = ctx.Process(target=_clients_main, args=(f"ws://127.0.0.1:{port}", self.stop_flag, self._result),
                                 daemon=True)
        self.received = 0
        self.received_bytes = 0
        self.error: str | None = None

    def start(self) -> None:
        self._proc.start()

    @property
    def process(self) -> psutil.Process:
        return psutil.Process(self._proc.pid)

    def join(self, timeout_s: float) -> None:
        import queue

        try:
            self.received, self.received_bytes, self.error = self._result.get(timeout=timeout_s)
        except queue.Empty:
            self.error = f"the client process sent no result in {timeout_s:.0f} s"
        self._proc.join(5.0)
        if self._proc.is_alive():
            self._proc.kill()


def _clients_main(url: str, stop_flag: Any, result: Any) -> None:
    """The client process: run both clients until ``stop_flag``; put (messages, bytes, error) on ``result``."""
    import websockets

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
    counts = [0, 0]
    error: str | None = None
    try:
        asyncio.run(_clients(url, stop_flag, counts))
    except websockets.ConnectionClosed:
        pass  # the graph (and its server) stopped first: the end of the trial
    except Exception as exc:  # reported, never raised into the bench
        error = f"{type(exc).__name__}: {exc}"
    result.put((counts[0], counts[1], error))


async def _clients(url: str, stop_flag: Any, counts: list[int]) -> None:
    from foxglove_client import FoxgloveClient

    reader, idle = FoxgloveClient(url), FoxgloveClient(url)
    await reader.connect(180.0)
    await idle.connect(30.0)
    subscribed: set[str] = set()
    idle_done = False
    while not stop_flag.is_set():
        await reader.pump_until(stop_flag.is_set, 0.5)
        new = [t for t in reader.channels if t not in subscribed]
        if new:
            await reader.subscribe(*new)
            subscribed.update(new)
        if not idle_done and len(subscribed) >= 15:  # the whole graph is up: subscribe, then never read
            await idle.pump_until(lambda: len(idle.channels) >= len(subscribed), 5.0)
            await idle.subscribe(*idle.channels)
            idle_done = True
        counts[0] += len(reader.messages)
        counts[1] += sum(len(m.data) for m in reader.messages)
        reader.messages.clear()
    await reader.close()
    await idle.close()


def realtime_line(report: dict[str, Any] | None) -> str:
    """What the trial's nodes ran at (``summary.json``'s ``engine_details.realtime``)."""
    if report is None:
        return "priority: normal (--no-realtime)"
    n = len(report["granted"]) + len(report["refused"])
    line = f"priority: SCHED_FIFO {report['priority']} for {len(report['granted'])} of {n} nodes"
    line += f" (refused: {', '.join(report['refused'])})" if report["refused"] else ""
    return line + (f"; dropped by the guard: {', '.join(report['dropped'])}" if report.get("dropped") else "")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def live_report(run_dir: Path) -> str:
    """The live node's closing line (forwarded messages, bytes, B/s, outbox-full reports)."""
    log = run_dir / "logs" / "foxglove_node.log"
    lines = [x for x in log.read_text(errors="replace").splitlines() if "forwarded" in x] if log.is_file() else []
    return lines[-1] if lines else "(no report from foxglove_node)"


def node_processes(run_dir: Path) -> dict[str, psutil.Process]:
    """The node processes of a run, by node name (found by their parameter file)."""
    rx = re.compile(re.escape(str(run_dir / "params")) + r"/(\w+)\.yaml")
    out: dict[str, psutil.Process] = {}
    for p in psutil.Process().children(recursive=True):
        try:
            m = rx.search(" ".join(p.cmdline()))
        except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
            continue
        if m:
            out[m.group(1)] = p
    return out


def cpu_s(p: psutil.Process) -> float | None:
    try:
        t = p.cpu_times()
    except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
        return None
    return t.user + t.system


@dataclass
class Trial:
    """CPU and memory of one run: CPU between the simulator's start and the stop, peak RSS throughout."""

    run_dir: Path
    rss_peak: dict[str, int] = field(default_factory=dict)
    cpu0: dict[str, float] = field(default_factory=dict)
    cpu1: dict[str, float] = field(default_factory=dict)
    wall0: float = 0.0
    wall1: float = 0.0
    sim0: float = 0.0
    sim1: float = 0.0
    extra: dict[str, psutil.Process] = field(default_factory=dict)
    """Processes measured besides the nodes and this one (the live clients)."""

    def snapshot(self) -> dict[str, float]:
        procs = {**node_processes(self.run_dir), MONITOR: psutil.Process(), **self.extra}
        return {k: v for k, v in ((k, cpu_s(p)) for k, p in procs.items()) if v is not None}

    def observe(self, event: str, sim_s: float) -> None:
        """The run's observer: CPU snapshots when the simulator starts and before the nodes stop."""
        if event == "running":
            self.cpu0, self.wall0, self.sim0 = self.snapshot(), time.monotonic(), sim_s
        elif event == "stopping":
            self.cpu1, self.wall1, self.sim1 = self.snapshot(), time.monotonic(), sim_s

    @property
    def span_s(self) -> float:
        return max(self.wall1 - self.wall0, 1e-9)

    def cpu_percent(self, name: str) -> float:
        return 100.0 * (self.cpu1.get(name, 0.0) - self.cpu0.get(name, 0.0)) / self.span_s


class MemorySampler(threading.Thread):
    """Samples the RSS of every node process (and of this process) every 0.2 s."""

    def __init__(self, trial: Trial) -> None:
        super().__init__(daemon=True)
        self.trial, self.stop_flag = trial, threading.Event()

    def run(self) -> None:
        while not self.stop_flag.is_set():
            for name, p in {**node_processes(self.trial.run_dir), MONITOR: psutil.Process(),
                            **self.trial.extra}.items():
                try:
                    rss = p.memory_info().rss
                except (psutil.NoSuchProcess, psutil.AccessDenied, psutil.ZombieProcess):
                    continue
                self.trial.rss_peak[name] = max(self.trial.rss_peak.get(name, 0), rss)
            time.sleep(0.2)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rtf", default="10,20,30,50,75,100", help="real-time factors to try, ascending")
    ap.add_argument("--sim-s", type=float, default=600.0, help="simulated seconds per trial")
    ap.add_argument("--mission", default="default")
    ap.add_argument("--verbose", action="store_true", help="print every trial's CPU use per node")
    ap.add_argument("--keep", action="store_true", help="keep the run folders (logs, bags) and print where")
    ap.add_argument("--lockstep-only", action="store_true", help="only the lock-step measurement")
    ap.add_argument("--skip-lockstep", action="store_true", help="no lock-step measurement")
    ap.add_argument("--live", action="store_true",
                    help="run the live view too, with a reading and a never-reading client on every topic")
    ap.add_argument("--no-realtime", action="store_true",
                    help="run the nodes at normal priority (default: as sailbot run --realtime)")
    args = ap.parse_args()
    rt_priority = 0 if args.no_realtime else DEFAULT_RT_PRIORITY
    base = Path(tempfile.mkdtemp(prefix="sailbot-bench-graph-"))
    mission = load_mission(args.mission, [f"duration_s={args.sim_s}"])
    print(f"machine: {psutil.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start; "
          f"executor {os.environ.get('SAILBOT_EXECUTOR', 'events')}")
    print(f"{'rtf':>6} {'wall s':>8} {'achieved':>9} {'sim overruns':>13} {'pilot overruns':>15} {'CPU %':>7}  verdict")
    best: tuple[float, Trial] | None = None
    for rtf in [] if args.lockstep_only else [float(x) for x in args.rtf.split(",")]:
        trial = Trial(base / f"rtf{rtf:g}")
        sampler = MemorySampler(trial)
        sampler.start()
        port = free_port() if args.live else None
        clients = LiveClients(port) if port is not None else None
        if clients is not None:
            clients.start()
            trial.extra[CLIENTS] = clients.process
        t0 = time.monotonic()
        try:
            res = run_graph(mission, trial.run_dir, RunOptions(progress=False, plots=False, stop_when_done=False),
                            GraphOptions(real_time_factor=rtf, observer=trial.observe, live_port=port,
                                         realtime_priority=rt_priority))
        finally:
            if clients is not None:
                clients.stop_flag.set()
                clients.join(30.0)
        wall = time.monotonic() - t0
        sampler.stop_flag.set()
        sampler.join()
        ov = node_overruns(trial.run_dir / "logs")
        sim_ov = ov.get("sim_node", -1)
        pilot_ov = sum(v for k, v in ov.items() if k != "sim_node")
        ok = sim_ov == 0 and pilot_ov == 0
        total_cpu = sum(trial.cpu_percent(k) for k in trial.cpu1)
        print(f"{rtf:6g} {wall:8.1f} {(trial.sim1 - trial.sim0) / trial.span_s:9.1f} {sim_ov:13d} {pilot_ov:15d} "
              f"{total_cpu:7.0f}  {'pass' if ok else 'FAIL'}", flush=True)
        print(f"    {realtime_line(res.summary['engine_details'].get('realtime'))}")
        if clients is not None:
            cpu = trial.cpu_percent("foxglove_node")
            print(f"    live: foxglove_node CPU {cpu:.1f} %; {live_report(trial.run_dir)}")
            print(f"    live: the reading client received {clients.received} messages, {clients.received_bytes} "
                  f"bytes ({clients.received_bytes / max(trial.span_s, 1e-9):.0f} B/s over the simulated span); "
                  f"the clients' process used {trial.cpu_percent(CLIENTS):.1f} % CPU"
                  + (f"; client error: {clients.error}" if clients.error else ""))
        if args.verbose:
            print("    CPU: " + ", ".join(f"{k} {trial.cpu_percent(k):.0f}%" for k in sorted(trial.cpu1)))
            if not ok:
                print("    overruns: " + ", ".join(f"{k} {v}" for k, v in sorted(ov.items()) if v))
        if ok:
            best = (rtf, trial)
    if not args.skip_lockstep:
        lockstep(base, args.mission)
    if args.keep:
        print(f"run folders kept in {base}")
    if best is None:
        print("no free-running real-time factor passed" if not args.lockstep_only else "")
        return 0
    rtf, trial = best
    print(f"\nhighest real-time factor with zero overruns: {rtf:g}x")
    print(f"per process at {rtf:g}x (CPU % of one core while simulating, peak RSS):")
    total = 0
    for name in sorted(trial.rss_peak):
        total += trial.rss_peak[name]
        print(f"  {name:24} {trial.cpu_percent(name):6.1f} %  {trial.rss_peak[name] / 2**20:7.1f} MB")
    cpu_all = sum(trial.cpu_percent(k) for k in trial.cpu1)
    print(f"  {'whole graph':24} {cpu_all:6.1f} %  {total / 2**20:7.1f} MB (goal: under 1536 MB)")
    if not args.keep:
        shutil.rmtree(base, ignore_errors=True)
    return 0


def lockstep(base: Path, mission_name: str) -> None:
    """The lock-step real-time factor on the whole mission, and its divergence from the in-process engine."""
    from sail_bringup.engine.inprocess import run_inprocess
    from sail_bringup.engine.summary import shared_fields

    mission = load_mission(mission_name)
    trial = Trial(base / "lockstep")
    t0 = time.monotonic()
    got = run_graph(mission, trial.run_dir, RunOptions(progress=False, plots=False),
                    GraphOptions(lockstep=True, observer=trial.observe))
    wall = time.monotonic() - t0
    ref = run_inprocess(mission, base / "lockstep_inprocess", RunOptions(progress=False, plots=False))
    a, b = shared_fields(got.summary), shared_fields(ref.summary)
    diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    rtf = (trial.sim1 - trial.sim0) / trial.span_s
    print(f"\nlock-step, mission {mission.name} ({trial.sim1 - trial.sim0:.0f} s simulated, to the last mark): "
          f"real-time factor {rtf:.1f}x (goal >= 50x: {'met' if rtf >= 50 else 'NOT met'}), {wall:.1f} s wall "
          f"with start-up; load average {os.getloadavg()[0]:.2f}; summary vs in-process: "
          + ("equal in every shared field (zero divergence)" if not diff else f"DIFFERS in {', '.join(diff)}"),
          flush=True)


if __name__ == "__main__":
    raise SystemExit(main())
