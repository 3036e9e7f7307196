"""Missed periods in a free-running graph run, read from the reports the nodes print when they stop.

At a real-time factor the machine cannot keep up with, the graph still sails, but late: a pilot task found
late by more than its period (a missed period, counted by the pilot's watchdog,
:mod:`sail_pilot.scheduler`) or a simulator that fell so far behind its wall-clock target that it dropped
the backlog (:mod:`sail_sim.pacing`). Each node prints its count as it stops, into its log
(``<run>/logs/<node>.log``):

- the pilot nodes with tasks: ``<node>: task statistics: N overruns in all; ...``
  (:func:`sail_pilot.nodes.host.task_report`);
- the simulator: ``sim_node: S steps, t = T s, N overruns at real-time factor X; ...``
  (:func:`sail_sim.nodes.sim_node.stop_report`).

``sailbot run`` puts the counts in ``summary.json`` (``engine_details.overruns``) and warns when one is not
zero; ``bench/graph.py`` passes a real-time factor only when all are zero.
"""

from __future__ import annotations

import re
from pathlib import Path

TASK_REPORT_RE = re.compile(r"task statistics: (\d+) overruns in all")
"""A pilot node's stop report (:func:`sail_pilot.nodes.host.task_report`): its watchdog overruns."""
SIM_REPORT_RE = re.compile(r"sim_node: \d+ steps, .*?, (\d+) overruns")
"""The simulator's stop report: its pacing overruns (backlog dropped)."""


def node_overruns(logs_dir: Path) -> dict[str, int]:
    """The overruns each node reported in ``logs_dir/<node>.log`` as it stopped, by node (log) name, sorted.

    A node that prints no such report (a sensor, the recorder; or a node killed before it could report)
    is absent, not counted as zero."""
    out: dict[str, int] = {}
    for log in sorted(Path(logs_dir).glob("*.log")):
        text = log.read_text(errors="replace")
        for pattern in (SIM_REPORT_RE, TASK_REPORT_RE):
            m = pattern.search(text)
            if m:
                out[log.stem] = int(m.group(1))
    return out


def overrun_warning(overruns: dict[str, int], real_time_factor: float | None,
                    realtime: bool = False) -> str | None:
    """A one-line warning naming the nodes that missed periods, or None when every count is zero;
    ``realtime``: the nodes already ran at real-time priority (so it is not advised)."""
    late = {k: v for k, v in overruns.items() if v}
    if not late:
        return None
    at = f" at --rtf {real_time_factor:g}" if real_time_factor is not None else ""
    who = ", ".join(f"{k} {v}" for k, v in late.items())
    cures = "a lower --rtf, or --lockstep" if realtime else "--realtime, a lower --rtf, or --lockstep"
    return (f"warning: missed periods{at} ({who}): the machine did not keep up, so the pilot acted late; "
            f"{cures} sails on time")
