"""Turn a mission into the nodes of a ROS graph: one :class:`~sail_bringup.launch.NodeSpec` each.

The mission is validated and resolved exactly as the in-process engine does it
(:func:`sail_bringup.engine.world.build_world`), so both engines sail the same
boat, environment, sensors (same seeds: each emulator node spawns the same
noise stream as the in-process suite) and pilot configuration. The values are
written as ROS parameter files into the run folder; the environment goes into
``environment.yaml`` there. No rclpy import.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from sail_bringup.engine.world import World
from sail_bringup.graph.registry import NODES, nodes_with_role
from sail_bringup.launch import OBSERVER_NICE, NodeSpec
from sail_msgs_py import topics
from sail_msgs_py.params import validate

PILOT_NODES = tuple(n.name for n in nodes_with_role("pilot"))
"""The pilot stages' nodes, guidance first (it hosts the mission: its parameters differ)."""
SENSOR_NODES = {n.sensor_key: n.name for n in nodes_with_role("sensor")}
"""Sensor key (the mission's ``sensors`` section) -> emulator node."""
RECORDER = "bag_recorder"
MONITOR_NODE = "sailbot_run_monitor"
"""The launcher's monitor node (:mod:`sail_bringup.graph.monitor`); a lock-step participant."""


def _sensor_values(cfg: Any, kind: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for f in dataclasses.fields(cfg):
        v = getattr(cfg, f.name)
        if kind == "gps" and f.name == "dropouts":
            v = [float(x) for w in v for x in w] or [0.0]
        elif kind == "water_speed" and f.name == "restart_speed_mps" and v is None:
            v = 0.0
        elif isinstance(v, tuple):
            v = [float(x) for x in v]
        out[f.name] = v
    return out


TRUTH_PERIOD_S = 0.1
"""sim_node's ground-truth and /clock period at low real-time factors (its parameters' defaults), simulated s."""
TRUTH_PER_WALL_S = 100.0
"""Free-running: at most this many truth messages per wall second once the readers' grids allow it."""
CLOCK_PER_WALL_S = 100.0
"""Free-running: at most this many /clock messages per wall second once the pilot's task grid allows it."""
CLOCK_PERIOD_MAX_S = 0.5
"""The longest /clock period, simulated s: the time resolution of the nodes on sim time (a task off the
clock's grid, e.g. one triggered by an event, runs up to one clock period after it is due)."""


def _common_period_s(grids: list[float], dt_s: float, cap_s: float) -> float:
    """The longest multiple of ``dt_s`` up to ``cap_s`` that divides every one of ``grids`` (s), else
    :data:`TRUTH_PERIOD_S`."""
    for n in range(int(cap_s / dt_s + 1e-9), 0, -1):
        period = n * dt_s
        if period <= TRUTH_PERIOD_S + 1e-9:
            break
        if all(abs(g / period - round(g / period)) < 1e-9 for g in grids):
            return period
    return TRUTH_PERIOD_S


def truth_period_s(world: World, rtf: float, row_period_s: float = 1.0) -> float:
    """The simulated time between ground-truth messages in a free-running graph.

    Every truth message goes to six readers (the four emulators, the monitor, the recorder): at 50x real
    time, 10 Hz of truth is 500 messages a second each, most of the graph's CPU. The emulators only sample
    on their own grids (``k / rate_hz`` from t = 0, a GPS fix released ``latency_s`` later) and the monitor
    takes a trajectory row every ``row_period_s``: any period that divides all of these, on the physics
    step, gives every reader the very instants it uses. So the period is the longest such one up to
    ``max(TRUTH_PERIOD_S, rtf / TRUTH_PER_WALL_S)`` (0.1 s up to 10x, 0.5 s at 50x: a live view still
    gets 100 poses a wall second), and :data:`TRUTH_PERIOD_S` when none longer fits.
    """
    cfg = world.sensors.config
    grids = [1.0 / float(getattr(cfg, k).rate_hz) for k in SENSOR_NODES] + [row_period_s]
    if cfg.gps.latency_s > 0.0:
        grids.append(float(cfg.gps.latency_s))
    return _common_period_s(grids, float(world.sim.dt_s), max(TRUTH_PERIOD_S, rtf / TRUTH_PER_WALL_S))


def clock_period_s(world: World, rtf: float) -> float:
    """The simulated time between ``/clock`` messages in a free-running graph: the pilot nodes' time
    resolution (a task due at t runs at the first clock tick at or after t + ``input_delay_s``).

    Each tick wakes every node on simulated time twice (the clock, then its task timer): at 50x, 10 Hz of
    clock is 500 wake-ups a second in each. The period is the longest one on the physics step that divides
    every pilot task period, up to ``max(TRUTH_PERIOD_S, min(CLOCK_PERIOD_MAX_S, rtf / CLOCK_PER_WALL_S))``
    (0.1 s up to 20x, 0.25 s at 30x, 0.5 s from 50x on the default mission's 0.5 s compass task: 100 ticks
    a wall second). On the grid shifted by the input delay (:func:`clock_phase_s`) a task due on the grid
    still runs on time; one off the grid (triggered by an event) runs up to one period late, the price of
    the speed. A longer period costs no tolerance: a node stalled for a compass period of wall time misses
    that period whatever the clock period (it finds the next period's tick as its newest clock), and one
    stalled for less finds the tick it was waiting for. Lock-step has no such trade: there the pilot runs at
    its exact instants.
    """
    grids = list(world.pilot.config.periods.as_dict().values())
    cap = max(TRUTH_PERIOD_S, min(CLOCK_PERIOD_MAX_S, rtf / CLOCK_PER_WALL_S))
    return _common_period_s(grids, float(world.sim.dt_s), cap)


def clock_phase_s(world: World, rtf: float) -> float:
    """Where the free-running ``/clock`` grid sits: the pilot's ``input_delay_s`` past each multiple of the
    clock period (on the physics step), so that a pilot task due at t (a multiple of the period) runs at the
    tick t + ``input_delay_s``, exactly its due time plus the delay, rather than at the next multiple.

    At 50x on the default mission the clock period is 0.5 s and the delay 0.1 s: on the plain grid a compass
    task due at 16.0 runs at the tick 16.5, 0.4 s after its earliest instant (the pilot acts on readings
    that much older); on the shifted grid it runs at the tick 16.1, on time. (A pilot node stalled for
    10 ms of wall time, a 0.5 s period, still misses it on either grid.)"""
    delay = next(float(p.default) for p in NODES["guidance_node"].specs() if p.name == "input_delay_s")
    period, dt = clock_period_s(world, rtf), float(world.sim.dt_s)
    return round(math.fmod(delay, period) / dt) * dt


def _spec(name: str, values: dict[str, Any], **kw: Any) -> NodeSpec:
    info = NODES[name]
    checked = validate(info.specs(), values, where=name)  # a bad value fails here, before anything starts
    return NodeSpec(name, info.module, checked, package=info.package, executable=info.name, **kw)


def graph_specs(world: World, run_dir: Path, rtf: float, pilot_nodes: bool = True,
                namespace: str = "", lockstep_row_period_s: float | None = None) -> list[NodeSpec]:
    """The simulator, the four sensor emulators and (unless ``pilot_nodes`` is False: HIL) the pilot nodes.

    ``lockstep_row_period_s`` set: every node in lock-step (:mod:`sail_msgs_py.lockstep`), the simulator
    stopping at least every that much simulated time (the launcher's trajectory rows)."""
    from sail_pilot.nodes.pilot_params import pilot_values

    m = world.mission
    run_dir.mkdir(parents=True, exist_ok=True)
    from sail_sim.environment import with_absolute_paths

    env_file = run_dir / "environment.yaml"
    env = with_absolute_paths(m.environment, m.base_dir)
    env_file.write_text(yaml.safe_dump({"environment": env}, sort_keys=False))
    s = m.start
    files = {f"{kind}_file": str(env[kind]["file"]) for kind in ("wind", "current", "waves")
             if isinstance(env.get(kind), dict) and "file" in env[kind]}
    sim = {
        "boat": str(Path(m.boat).resolve()) if Path(m.boat).is_file() else m.boat,
        "environment_file": str(env_file), "seed": int(m.seed), "dt_s": float(world.sim.dt_s),
        "real_time_factor": float(rtf), "paused": True,
        "start_east_m": float(s.east_m), "start_north_m": float(s.north_m),
        "start_yaw_enu_rad": float(math.remainder(s.yaw_enu_rad, 2 * math.pi)),
        "start_speed_mps": float(s.speed_mps),
        # the field files and what they are loaded for: the same site as the in-process engine's
        **files, "start_time": str(env.get("start_time") or ""),
        "origin_lat_deg": float(m.origin_lat_deg), "origin_lon_deg": float(m.origin_lon_deg),
        "geo_model": m.geo_model, "field_duration_s": float(m.duration_s),
        "track_enu_m": [float(x) for p in m.field_site().track_enu_m for x in p],
        # free-running message rates (lock-step publishes every step that a node needs instead)
        "publish_period_s": truth_period_s(world, rtf), "clock_period_s": clock_period_s(world, rtf),
        "clock_phase_s": clock_phase_s(world, rtf) if pilot_nodes else 0.0,
    }
    dt = float(world.sim.dt_s)
    lock: dict[str, Any] = {}
    if lockstep_row_period_s is not None:
        lock = {"lockstep": True, "lockstep_dt_s": dt}
        sim.update(lockstep=True, clock_phase_s=0.0, lockstep_sensors=list(SENSOR_NODES.values()),
                   lockstep_pilots=[*PILOT_NODES, MONITOR_NODE],
                   lockstep_row_period_s=float(lockstep_row_period_s), lockstep_end_s=float(m.duration_s))
    specs = [_spec("sim_node", sim, namespace=namespace, realtime=True)]
    for kind, node in SENSOR_NODES.items():
        values = _sensor_values(getattr(world.sensors.config, kind), kind)
        values["seed"] = int(m.seed)
        values.update(lock)
        if kind == "gps":
            values["origin_lat_deg"], values["origin_lon_deg"] = m.origin_lat_deg, m.origin_lon_deg
        specs.append(_spec(node, values, namespace=namespace, sim_time=False, realtime=True))  # stamps: /sim/odom
    if pilot_nodes:
        pv = pilot_values(world.pilot.config)
        polar = str(world.polar_path) if world.polar_path is not None else ""
        marks = [x for w in m.waypoints for x in (float(w.east_m), float(w.north_m))]
        guidance = dict(pv, **lock, polar=polar, origin_lat_deg=m.origin_lat_deg, origin_lon_deg=m.origin_lon_deg,
                        geo_model=m.geo_model, waypoints_enu_m=marks,
                        waypoint_radii_m=[float(w.radius_m) for w in m.waypoints])
        specs.append(_spec("guidance_node", guidance, namespace=namespace, realtime=True))
        for name in PILOT_NODES[1:]:
            known = {p.name for p in NODES[name].specs()}
            specs.append(_spec(name, {k: v for k, v in dict(pv, **lock, polar=polar).items() if k in known},
                               namespace=namespace, realtime=True))
    return specs


def with_start_readers(specs: list[NodeSpec],
                       links: Sequence[tuple[topics.Topic, Sequence[str], Sequence[str]]]) -> list[NodeSpec]:
    """``specs`` with sim_node's ``start_readers`` set: the simulation leaves its pause only once its
    ``/clock`` has matched a reader in every other node on sim time, and each ground-truth topic one in
    every node that ``links`` (the launcher's expected links, from the node registry) names for it; and the
    pilot nodes' ``start_inputs``: each pilot node logs that its clock matched only once each of its input
    links has matched its writers among these node processes (a sensor's reading, guidance's commands and,
    in lock-step, the acknowledgements it waits for, all lost if sent before the link is up).
    (Lock-step's ``/sim/step`` is not one: a step without its acknowledgements is sent again.)

    The launcher's own view of the graph shows that both ends exist, not that they have matched each
    other; a pilot node whose ``/clock`` reader matched late would start with its first tasks overdue."""
    counts = {topics.CLOCK.relative: sum(1 for s in specs if s.ros and s.sim_time and s.name != "sim_node")}
    for topic, pubs, subs in links:
        if "sim_node" in pubs and topic is not topics.CLOCK and topic in NODES["sim_node"].outputs:
            counts[topic.relative] = len(set(subs))
    entries = [f"{t}={n}" for t, n in counts.items() if n > 0]
    started = {s.name for s in specs}
    inputs: dict[str, list[str]] = {}
    for topic, pubs, subs in links:
        writers = len({p for p in pubs if p in started})  # node processes only: the launcher's own come later
        for name in set(subs):
            if name in PILOT_NODES and topic is not topics.CLOCK and writers:
                inputs.setdefault(name, []).append(f"{topic.relative}={writers}")

    def with_entries(s: NodeSpec) -> NodeSpec:
        if s.name == "sim_node":
            return dataclasses.replace(s, params={**s.params, "start_readers": entries})
        if s.name in inputs:
            return dataclasses.replace(s, params={**s.params, "start_inputs": inputs[s.name]})
        return s

    return [with_entries(s) for s in specs]


def recorder_spec(bag_dir: Path, namespace: str = "") -> NodeSpec:
    """The bag recorder, recording every topic (``-a``) but ``/clock``, finalised last at shutdown.

    ``/clock`` is the costliest topic and carries nothing the bag's own time lacks:
    ``sailbot bag play --clock`` publishes it again from the bag's time. It runs at a lower CPU priority
    (:data:`~sail_bringup.launch.OBSERVER_NICE`): its queues absorb the delay.
    """
    return NodeSpec(RECORDER, "sail_bringup.bag.recorder_node", {}, package="sail_bringup", executable=RECORDER,
                    namespace=namespace, extra_args=["-o", str(bag_dir), "-a", "-x", "^/clock$", "--overwrite"],
                    nice=OBSERVER_NICE)
