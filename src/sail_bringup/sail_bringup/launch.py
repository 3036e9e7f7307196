"""Launch a ROS graph as separate processes: what ``ros2 launch`` would do, for the venv.

A :class:`GraphLaunch` takes :class:`NodeSpec` values, writes one ROS parameter
file per node into the run folder (so every run can be reproduced with
``ros2 run <pkg> <exe> --ros-args --params-file <file>``), starts each node as
its own process with DDS kept on loopback, watches them, and stops them in a
given order. A node that dies raises :class:`NodeDiedError`, which names it and
carries its last log lines.

No rclpy import: processes only.
"""

from __future__ import annotations

import re
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sail_bringup.errors import BringupError
from sail_msgs_py.params import params_yaml
from sail_msgs_py.procs import NodeProcess, ProcessGroup, ros_env
from sail_msgs_py.rosutil import READY_PATTERN

OBSERVER_NICE = 10
"""The nice value of the nodes that only watch (the bag recorder, the live view): under CPU contention the
simulator, the sensors and the pilot run first (a missed pilot period costs the run; an observer that runs
a few milliseconds later only takes a larger batch from its queues). 10 weighs a process at about a tenth
of a nice-0 one in Linux's scheduler."""


class NodeDiedError(BringupError):
    """A node process of the graph exited while the graph was running."""

    def __init__(self, name: str, code: int | None, tail: Sequence[str], log_path: Path) -> None:
        self.name, self.code, self.tail, self.log_path = name, code, list(tail), log_path
        lines = "\n".join(f"    {line}" for line in self.tail) or "    (no output)"
        super().__init__(f"node '{name}' exited with code {code}; last log lines ({log_path}):\n{lines}")


@dataclass
class NodeSpec:
    """One node of a graph: its name, the Python module whose ``main()`` runs it, and its parameters."""

    name: str
    module: str
    params: Mapping[str, Any] = field(default_factory=dict)
    package: str = ""
    """The ament package (for the ``ros2 run`` line in the run folder's README)."""
    executable: str = ""
    namespace: str = ""
    remaps: Mapping[str, str] = field(default_factory=dict)
    extra_args: Sequence[str] = ()
    ros: bool = True
    """A ROS node (gets ``--ros-args`` and a parameter file); False for a plain process (the virtual MCU)."""
    ready_pattern: str = READY_PATTERN
    """Regex of the log line that says the process is ready."""
    sim_time: bool = True
    """The node reads the ROS clock (timers, stamps from ``now()``): it gets the launch's ``use_sim_time``.
    False for a node that never reads it (the sensor emulators stamp from the odometry they get), which then
    runs without sim time and so without a ``/clock`` subscription (one reader fewer at every clock tick)."""

    nice: int = 0
    """CPU priority below the others' (0-19): the observers that may fall behind (the recorder, the live
    view) run at :data:`OBSERVER_NICE`, so that they never delay the simulator, the sensors or the pilot."""
    realtime: bool = False
    """The run's timing is this node's (the simulator, the sensor emulators, the pilot, the HIL bridge and the
    virtual microcontroller): with a launch's ``realtime_priority`` it runs at that real-time priority."""

    def ros_args(self, params_file: Path) -> list[str]:
        if not self.ros:
            return list(self.extra_args)
        args = ["--ros-args", "--params-file", str(params_file), "-r", f"__node:={self.name}"]
        if self.namespace:
            args += ["-r", f"__ns:={self.namespace}"]
        for src, dst in self.remaps.items():
            args += ["-r", f"{src}:={dst}"]
        return [*self.extra_args, *args]


class GraphLaunch:
    """Start, watch and stop a set of node processes; see the module docstring."""

    def __init__(
        self,
        run_dir: Path,
        specs: Sequence[NodeSpec],
        use_sim_time: bool = True,
        domain_id: int | None = None,
        env: Mapping[str, str] | None = None,
        realtime_priority: int = 0,
    ) -> None:
        """``realtime_priority`` (1-99) > 0 runs the nodes marked ``realtime`` under ``SCHED_FIFO`` at that
        priority where the machine permits it (:func:`sail_msgs_py.lifeline.raise_to_realtime`; each
        refusal is noted in the node's log, and :meth:`realtime_report` says what each node got)."""
        self.run_dir = Path(run_dir)
        self.specs = list(specs)
        names = [s.name for s in self.specs]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise BringupError(f"graph has duplicate node names: {', '.join(dup)}")
        self.use_sim_time = use_sim_time
        self.realtime_priority = realtime_priority
        self.env = ros_env(domain_id=domain_id, base=env)
        self.group = ProcessGroup(log_dir=self.run_dir / "logs")
        self.procs: dict[str, NodeProcess] = {}

    def params_dir(self) -> Path:
        return self.run_dir / "params"

    def write_param_files(self) -> dict[str, Path]:
        """One ``<node>.yaml`` per node in ``run_dir/params``; returns their paths by node name."""
        out: dict[str, Path] = {}
        self.params_dir().mkdir(parents=True, exist_ok=True)
        for s in self.specs:
            if not s.ros:
                continue
            values = dict(s.params)
            values["use_sim_time"] = self.use_sim_time and s.sim_time
            path = self.params_dir() / f"{s.name}.yaml"
            run = f"ros2 run {s.package} {s.executable or s.name}" if s.package else f"python -m {s.module}"
            path.write_text(params_yaml(s.name, values, header=[
                f"Parameters of {s.name}, written by sailbot for this run.",
                f"Reproduce: {run} --ros-args --params-file {path.name}",
            ]))
            out[s.name] = path
        return out

    def start(self, names: Sequence[str] | None = None) -> None:
        """Start the nodes (all, or those named, in spec order) with their parameter files."""
        files = self.write_param_files()
        for s in self.specs:
            if (names is not None and s.name not in names) or s.name in self.procs:
                continue
            args = s.ros_args(files[s.name]) if s.ros else list(s.extra_args)
            rt = self.realtime_priority if s.realtime else 0
            self.procs[s.name] = self.group.start_python(s.name, s.module, args, env=self.env, nice=s.nice,
                                                         realtime_priority=rt)

    def realtime_report(self) -> dict[str, Any] | None:
        """What the ``realtime`` nodes got, once they run: ``{"priority": P, "granted": [...], "refused":
        [...]}`` (node names); None without ``realtime_priority``."""
        if not self.realtime_priority:
            return None
        granted, refused = [], []
        for s in self.specs:
            if s.realtime and s.name in self.procs:
                got = self.procs[s.name].scheduling()
                ok = got is not None and got[0] == "SCHED_FIFO" and got[1] == self.realtime_priority
                (granted if ok else refused).append(s.name)
        return {"priority": self.realtime_priority, "granted": granted, "refused": refused}

    def realtime_dropped(self) -> list[str]:
        """The ``realtime`` nodes whose guard dropped them to normal priority (they hogged a core; see
        :mod:`sail_msgs_py.rtguard`), from their logs."""
        from sail_msgs_py.rtguard import DROPPED_MARK

        return [s.name for s in self.specs
                if s.realtime and s.name in self.procs and DROPPED_MARK in self.procs[s.name].log_text()]

    def check_alive(self) -> None:
        """Raise :class:`NodeDiedError` for the first node that has exited."""
        for name, p in self.procs.items():
            code = p.poll()
            if code is not None:
                raise NodeDiedError(name, code, p.tail(15), p.log_path)

    def wait_for_logs(self, patterns: Mapping[str, str], timeout_s: float) -> None:
        """Wait until each named node has logged its pattern (regex); a death raises NodeDiedError."""
        deadline = time.monotonic() + timeout_s
        pending = dict(patterns)
        while pending:
            self.check_alive()
            for name in list(pending):
                if re.search(pending[name], self.procs[name].log_text()):
                    del pending[name]
            if pending and time.monotonic() > deadline:
                raise BringupError(
                    f"nodes not ready after {timeout_s:.0f} s: "
                    + ", ".join(f"{n} (last: {' | '.join(self.procs[n].tail(3))})" for n in pending)
                )
            time.sleep(0.05)

    def stop(self, order: Sequence[str] | None = None, timeout_s: float = 5.0) -> dict[str, int | None]:
        """Stop the nodes: those in ``order`` first, in that order, then the rest in reverse start order."""
        first = [self.procs[n] for n in (order or ()) if n in self.procs]
        return self.group.stop_all(order=first, timeout_s=timeout_s)

    def alive(self) -> list[str]:
        return [n for n, p in self.procs.items() if p.alive]

    def __enter__(self) -> GraphLaunch:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
