"""A real-time process's guard: it drops the process back to normal priority when it hogs a core.

A ``SCHED_FIFO`` thread that spins (a busy loop waiting for another thread to act) never lets an ordinary
process, nor another real-time one of the same priority, run on its core. Linux's real-time throttling
(``/proc/sys/kernel/sched_rt_runtime_us``) leaves ordinary processes 5 % of each second, and nothing to the
real-time ones: two such spinners on a two-core machine stop every other node of the graph. Seen here with
Fast DDS's asynchronous writer thread while another graph on the machine started and stopped.

:func:`start_guard` starts a daemon thread one priority above the process's threads. Every
:data:`CHECK_PERIOD_S` of wall time it reads the CPU time of the whole process; after :data:`STRIKES`
checks in a row above :data:`CPU_SHARE_LIMIT` of one core it sets every thread of the process to
``SCHED_OTHER`` (which needs no privilege), prints why (:data:`DROPPED_MARK`) and ends: the process goes on
as it would have without real-time priority. A running node of the graph uses a few tens of percent of a core
at the highest real-time factor it keeps up with, and starting takes it a few seconds of a whole core, so a
legitimate node does not reach the limit.
No rclpy import.
"""

from __future__ import annotations

import os
import sys
import threading
import time

CHECK_PERIOD_S = 1.0
"""Wall seconds between two looks at the process's CPU time."""
CPU_SHARE_LIMIT = 0.9
"""CPU seconds per wall second (one core = 1.0) above which a check counts against the process."""
STRIKES = 10
"""Checks in a row above the limit before the process is dropped to normal priority: longer than a node's
start-up (its imports and compiled kernels take up to a few seconds of a whole core)."""
DROPPED_MARK = "real-time priority dropped"
"""What the guard's message starts with (the launcher looks for it in the nodes' logs)."""


def start_guard(priority: int, *, period_s: float = CHECK_PERIOD_S, limit: float = CPU_SHARE_LIMIT,
                strikes: int = STRIKES) -> threading.Thread:
    """Guard this process, whose threads run under ``SCHED_FIFO`` at ``priority`` (see the module docstring)."""
    t = threading.Thread(target=_watch, args=(min(priority + 1, 99), period_s, limit, strikes),
                         name="rt-guard", daemon=True)
    t.start()
    return t


def _watch(own_priority: int, period_s: float, limit: float, strikes: int) -> None:
    # above the threads it watches, so that a spinning one cannot keep it from running
    os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(own_priority))
    seen, cpu0, wall0 = 0, time.process_time(), time.monotonic()
    while True:
        time.sleep(period_s)
        cpu1, wall1 = time.process_time(), time.monotonic()
        share = (cpu1 - cpu0) / max(wall1 - wall0, 1e-9)
        cpu0, wall0 = cpu1, wall1
        seen = seen + 1 if share > limit else 0
        if seen >= strikes:
            demote_all_threads()
            print(f"lifeline: {DROPPED_MARK}: the process used {share:.0%} of a core for {seen} checks in a row "
                  f"({seen * period_s:.0f} s; the limit is {limit:.0%}), which would starve the machine; it "
                  "runs at normal priority from now on", file=sys.stderr, flush=True)
            return


def demote_all_threads() -> int:
    """Set every thread of this process to ``SCHED_OTHER``; returns how many were changed."""
    n = 0
    for name in os.listdir("/proc/self/task"):
        try:
            os.sched_setscheduler(int(name), os.SCHED_OTHER, os.sched_param(0))
            n += 1
        except OSError:  # a thread that has just ended
            continue
    return n
