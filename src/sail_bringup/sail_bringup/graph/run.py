"""``sailbot run --engine graph``: sail a mission through the ROS graph, one process per node.

Steps: validate and resolve the mission (as the in-process engine does), write
every node's parameter file into the run folder, start the nodes (the bag
recorder included) with ``use_sim_time``, wait until the graph is connected,
unpause the simulator, follow the mission with a progress bar, and stop at the
mission's end or on Ctrl-C: pause the simulator, then stop pilot nodes first,
then sensors, the simulator, and the recorder last so that the bag is finalised
with everything in it.
Then ``summary.json`` and the plots (from the bag, through ``sailbot bag plot``).
A node that dies stops everything; the error names it and shows its last log lines.
"""

from __future__ import annotations

import contextlib
import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from sail_bringup.engine.outputs import EventWriter, write_summary
from sail_bringup.engine.registry import RunOptions, RunResult
from sail_bringup.engine.summary import RunSummary
from sail_bringup.engine.world import build_world
from sail_bringup.errors import BringupError, UsageError
from sail_bringup.graph.hil import MCU, HilSetup, hil_links, hil_specs
from sail_bringup.graph.monitor import GraphMonitor, LockstepRows
from sail_bringup.graph.overruns import node_overruns
from sail_bringup.graph.registry import expected_links, stop_order
from sail_bringup.graph.specs import (
    MONITOR_NODE,
    PILOT_NODES,
    RECORDER,
    SENSOR_NODES,
    graph_specs,
    recorder_spec,
    with_start_readers,
)
from sail_bringup.launch import GraphLaunch, NodeDiedError, NodeSpec
from sail_bringup.mission import Mission
from sail_bringup.progress import sim_seconds_bar
from sail_msgs_py import topics
from sail_msgs_py.lifeline import MAX_RT_PRIORITY
from sail_msgs_py.lockstep import step_time_s
from sail_msgs_py.rosutil import CLOCK_MATCHED_PATTERN, READY_PATTERN, ros_session

POLL_S = 0.05
PAUSE_TIMEOUT_S = 2.0
"""How long the launcher waits for the simulator to pause at the end before it stops the nodes anyway."""


@dataclass(frozen=True)
class GraphOptions:
    """How the graph runs (the mission says what it sails)."""

    real_time_factor: float = 50.0
    record: bool = True
    bag_dir: Path | None = None
    """Where the bag goes (default: ``<out>/bag``)."""
    startup_timeout_s: float = 90.0
    extra_nodes: tuple[NodeSpec, ...] = field(default_factory=tuple)
    """More nodes (the HIL bridge) started with the graph."""
    pilot_nodes: bool = True
    """Start the pilot nodes (False when a microcontroller is the pilot)."""
    wall_timeout_s: float | None = None
    """Give up (error) when the run takes longer than this in wall time (None: duration / rtf * 3 + 120)."""
    hil: HilSetup | None = None
    """A microcontroller in the loop (through serial_bridge_node) instead of the pilot nodes."""
    lockstep: bool = False
    """Lock-step (:mod:`sail_msgs_py.lockstep`): deterministic, as fast as the nodes acknowledge the steps;
    the summary then equals the in-process engine's in every shared field. Not with a microcontroller."""
    realtime_priority: int = 0
    """> 0 (1-99): the simulator, the sensors, the pilot and the HIL nodes run under ``SCHED_FIFO`` at this
    priority where the machine permits it (``sailbot run --realtime``): a node is then served the moment its
    ``/clock`` tick arrives, whatever else the machine runs. Not with ``lockstep`` (its nodes run flat out)."""
    live_port: int | None = None
    """Also start the live view (``foxglove_node``) on this port; None: no live view."""
    observer: Callable[[str, float], None] | None = None
    """Told ``("running", sim_s)`` once the simulator is unpaused and ``("stopping", sim_s)`` before the nodes
    are stopped (``bench/graph.py`` measures CPU between the two)."""


def _expected_links(record: bool, pilot: bool, extra: Sequence[NodeSpec],
                    lockstep: bool = False) -> list[tuple[Any, list[str], list[str]]]:
    """What the launcher waits for before it starts the clock, from the node registry's topics; in lock-step
    also every acknowledgement path (an acknowledgement sent before its link is up would be lost)."""
    running = ["sim_node", *SENSOR_NODES.values(), *(PILOT_NODES if pilot else ()), *[s.name for s in extra if s.ros]]
    links = expected_links(running, RECORDER if record else None)
    if lockstep:
        steppers = [*PILOT_NODES, MONITOR_NODE]
        links.append((topics.SIM_STEP, ["sim_node"], steppers))
        links.append((topics.SIM_STEP_ACK, [*SENSOR_NODES.values(), *steppers],
                      ["sim_node", *[n for n in steppers if n != "guidance_node"]]))
    return links


def run_graph(mission: Mission, out_dir: str | Path, options: RunOptions | None = None,
              graph: GraphOptions | None = None) -> RunResult:
    """Run ``mission`` through the ROS graph; see the module docstring. The graph's own options come as
    ``graph`` or as ``options.engine_options`` (a :class:`GraphOptions`)."""
    options = options or RunOptions()
    extra = options.engine_options
    if extra is not None and not isinstance(extra, GraphOptions):
        raise UsageError(f"the graph engine takes GraphOptions, not {type(extra).__name__}")
    graph = graph or extra or GraphOptions()
    if graph.lockstep and graph.hil is not None:
        raise UsageError(lockstep_hil_error(graph.hil))
    if graph.lockstep and graph.realtime_priority:
        raise UsageError("--realtime with --lockstep: in lock-step every node runs as fast as the others "
                         "acknowledge, flat out, and at real-time priority they would take the machine from "
                         "everything else; --realtime is for free-running runs (--rtf)")
    if not 0 <= graph.realtime_priority <= MAX_RT_PRIORITY:
        raise UsageError(f"real-time priority {graph.realtime_priority}: allowed 1-{MAX_RT_PRIORITY}")
    if graph.hil is not None:
        graph = replace(graph, pilot_nodes=False)
    out = Path(out_dir)
    world = build_world(mission)  # every input checked before anything starts
    bag_dir = graph.bag_dir or out / "bag"
    if graph.record and bag_dir.exists() and any(bag_dir.iterdir()):
        raise BringupError(f"bag folder {bag_dir} exists and is not empty; choose another --record folder")
    specs = graph_specs(world, out, graph.real_time_factor, pilot_nodes=graph.pilot_nodes,
                        lockstep_row_period_s=options.trajectory_period_s if graph.lockstep else None)
    (out / "mission.yaml").write_text(yaml.safe_dump(mission.portable_raw(), sort_keys=False))
    with contextlib.ExitStack() as stack:
        extra = list(graph.extra_nodes)
        referee = None
        if graph.hil is not None:
            bridge_ports, mcu_ports = stack.enter_context(hil_links(graph.hil, out))
            extra += hil_specs(graph.hil, bridge_ports, mcu_ports, out / "mission.yaml",
                               (mission.origin_lat_deg, mission.origin_lon_deg), graph.real_time_factor, out)
            referee = _referee(world)
        specs += extra
        specs += _live_specs(graph, world)
        if graph.record:
            specs.append(recorder_spec(bag_dir))
        specs = with_start_readers(specs, _expected_links(graph.record, graph.pilot_nodes, extra, graph.lockstep))
        return _run(world, out, specs, extra, options, graph, bag_dir, referee)


def lockstep_hil_error(hil: HilSetup) -> str:
    """Why ``--lockstep`` cannot run with this microcontroller."""
    if hil.virtual:
        return ("--lockstep with --hil virtual: the virtual MCU runs on its own (scaled wall) clock and does not "
                "acknowledge clock steps; run --hil virtual free-running, or --lockstep without --hil")
    return ("--lockstep with a physical microcontroller: it runs in real time on its own clock and cannot wait for "
            "clock steps; run --hil free-running (--rtf 1)")


def _live_specs(graph: GraphOptions, world: Any) -> list[NodeSpec]:
    """The live view's node (``--live``), stopped first at the end."""
    if graph.live_port is None:
        return []
    from sail_bringup.graph.live import live_spec

    return [live_spec(graph.live_port, world=world)]


def _referee(world: Any) -> tuple[Any, Any]:
    from sail_pilot.waypoints import Mark, WaypointManager

    m = world.mission
    marks = [Mark(w.east_m, w.north_m, w.radius_m, w.name) for w in m.waypoints]
    return WaypointManager(marks, world.pilot.config.waypoints), world.pilot.origin


def _run(world: Any, out: Path, specs: list[NodeSpec], extra: list[NodeSpec], options: RunOptions,
         graph: GraphOptions, bag_dir: Path, referee: tuple[Any, Any] | None) -> RunResult:
    mission = world.mission
    launch = GraphLaunch(out, specs, use_sim_time=True, realtime_priority=graph.realtime_priority)
    events = EventWriter(out / "events.csv")
    stop = stop_order([s.name for s in specs], first=("foxglove_node", MCU), last=(RECORDER,))
    t_wall0 = time.monotonic()
    died: NodeDiedError | None = None
    interrupted = False
    monitor: GraphMonitor | None = None
    sim_end_s, codes = 0.0, {}
    realtime: dict[str, Any] | None = None
    try:
        with ros_session([]):
            rows = None
            if graph.lockstep:
                dt = world.sim.dt_s
                end = step_time_s(math.ceil(mission.duration_s / dt - 1e-9), dt)
                rows = LockstepRows(options.trajectory_period_s, end, options.stop_when_done)
            monitor = GraphMonitor(_builder(world), referee=referee[0] if referee else None,
                                   origin=referee[1] if referee else None, events=events, lockstep=rows)
            try:
                launch.start()
                launch.wait_for_logs({s.name: s.ready_pattern for s in specs}, graph.startup_timeout_s)
                realtime = launch.realtime_report()
                _warn_realtime(realtime)
                monitor.wait_connected(_expected_links(graph.record, graph.pilot_nodes, extra, graph.lockstep),
                                       graph.startup_timeout_s)
                # every node on sim time has matched /clock from its side (sim_node checks its side on start)
                launch.wait_for_logs({s.name: CLOCK_MATCHED_PATTERN for s in specs
                                      if s.ros and s.sim_time and s.ready_pattern == READY_PATTERN},
                                     graph.startup_timeout_s)
                monitor.publish_marks()
                monitor.set_paused(False)
                _tell(graph, "running", monitor.sim_time_s)
                _follow(monitor, launch, mission, options, graph)
            except NodeDiedError as exc:
                died = exc
            except KeyboardInterrupt:
                interrupted = True
            finally:
                if graph.lockstep:
                    monitor.spin(0.2)  # the events and truth of the last step (nothing moves until acknowledged)
                    monitor.flush_row()
                sim_end_s = (monitor.stop_s if monitor.stop_s is not None else
                             monitor.sim_time_s if monitor.done_s is None else monitor.done_s)
                _tell(graph, "stopping", sim_end_s)
                if died is None and monitor.ros_ok:  # freeze the simulation: nothing happens while nodes stop
                    # RuntimeError: rclpy.RCLError when a signal shuts the context down under the call
                    with contextlib.suppress(BringupError, KeyboardInterrupt, RuntimeError):
                        monitor.set_paused(True, timeout_s=PAUSE_TIMEOUT_S)
                codes = launch.stop(order=stop)
                monitor.close()
    finally:
        launch.stop()  # whatever happened above (rclpy failing to start included), no process is left behind
        events.close()
    wall = time.monotonic() - t_wall0
    summary = _summary(world, monitor, sim_end_s, graph, codes, bag_dir, died, interrupted)
    if realtime is not None:
        realtime["dropped"] = launch.realtime_dropped()  # the guard's verdicts, written as the nodes ran
    summary["engine_details"]["realtime"] = realtime
    summary["engine_details"]["overruns"] = node_overruns(launch.run_dir / "logs")  # written as the nodes stopped
    write_summary(out / "summary.json", summary)
    files = {"summary": out / "summary.json", "mission": out / "mission.yaml", "params": launch.params_dir(),
             "events": out / "events.csv"}
    if graph.record and options.plots and (bag_dir / "metadata.yaml").is_file():
        from sail_bringup.bag.plot import plot_bag

        for p in plot_bag(bag_dir, out / "plots", origin_latlon=(mission.origin_lat_deg, mission.origin_lon_deg)):
            files[p.stem] = p
    if graph.record:
        files["bag"] = bag_dir
    if died is not None:
        raise died
    if interrupted:
        raise KeyboardInterrupt
    return RunResult(out, summary, bool(summary["success"]), wall, sim_end_s, files)


def _warn_realtime(report: dict[str, Any] | None) -> None:
    """One line on stderr when ``--realtime`` was refused for some node (the nodes' logs say why)."""
    if report is None or not report["refused"]:
        return
    print(f"warning: --realtime: SCHED_FIFO {report['priority']} was not permitted for "
          f"{', '.join(report['refused'])}; they run at normal priority (it needs root, CAP_SYS_NICE or "
          f"`ulimit -r` >= {report['priority']}; the reason is in each node's log)", file=sys.stderr)


def _tell(graph: GraphOptions, event: str, sim_s: float) -> None:
    if graph.observer is not None:
        graph.observer(event, sim_s)


def _follow(monitor: GraphMonitor, launch: GraphLaunch, mission: Mission, options: RunOptions,
            graph: GraphOptions) -> None:
    rtf = min(graph.real_time_factor, 10.0) if graph.lockstep else graph.real_time_factor
    limit = graph.wall_timeout_s or mission.duration_s / rtf * 3.0 + 120.0
    t0 = time.monotonic()
    bar = sim_seconds_bar(options.progress, mission.duration_s, f"{mission.name} (graph)", postfix=True)
    shown = 0.0
    try:
        while monitor.sim_time_s < mission.duration_s:
            monitor.spin(POLL_S)
            launch.check_alive()
            if (monitor.done and options.stop_when_done) or monitor.stop_reason is not None:
                break
            if time.monotonic() - t0 > limit:
                raise BringupError(f"the graph ran {limit:.0f} s of wall time without reaching the mission's "
                                   f"end (simulated {monitor.sim_time_s:.0f} of {mission.duration_s:.0f} s)")
            if bar is not None and monitor.sim_time_s - shown >= 1.0:
                active = monitor.active_index
                mark = f"mark {active + 1}/{len(mission.waypoints)}" if active is not None else "all marks"
                bar.set_postfix_str(f"{mark}, {monitor.distance_to_active_m:.0f} m to go, {monitor.mode}",
                                    refresh=False)
                step = int(monitor.sim_time_s - shown)
                bar.update(step)
                shown += step
    finally:
        if bar is not None:
            bar.close()


def _summary(world: Any, monitor: GraphMonitor | None, sim_end_s: float, graph: GraphOptions,
             codes: dict[str, int | None], bag_dir: Path, died: NodeDiedError | None,
             interrupted: bool) -> dict[str, Any]:
    summary = monitor.summary if monitor is not None else _builder(world)
    validated = summary.validated
    details = {
        "hil": (None if graph.hil is None
                else "virtual" if graph.hil.virtual else dict(graph.hil.physical_ports or {})),
        "real_time_factor": None if graph.lockstep else graph.real_time_factor, "lockstep": graph.lockstep,
        "stopped_by": ("node died: " + died.name) if died else "interrupt" if interrupted else
                      "simulation stopped" if monitor is not None and monitor.stop_reason else "mission end",
        "node_exit_codes": dict(sorted(codes.items())),
        "bag": bag_dir.name if graph.record else None,
    }
    return summary.build("graph", sim_end_s, completed=all(v is not None for v in validated) and bool(validated),
                         ok=died is None and not interrupted, details=details,
                         stop_reason=monitor.stop_reason if monitor is not None else None)


def _builder(world: Any) -> RunSummary:
    return RunSummary(world.mission, world.boat.name, world.pilot.config, world.polar_path, world.sim.dt_s)
