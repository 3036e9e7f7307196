"""Every node of the sailbot graph: its package, executable, Python module and parameter specs.

``config/nodes/<node>.yaml`` holds each node's defaults (``sailbot params NODE``
prints them; a test keeps the files and the specs in step). The launcher and
the ``ros2 run`` contract test both read this table: adding a node is one entry
here (its parameter file and console script are checked against it; the
launcher's link check, start set and stop order derive from it).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from sail_msgs_py import topics
from sail_msgs_py.params import ParamSpec


@dataclass(frozen=True)
class NodeInfo:
    """One node: where it lives, its parameter specs, its place in the graph and its topics.

    ``role`` says when the launcher starts it: ``sim`` and ``sensor`` in every simulated run, ``pilot``
    unless a microcontroller is the pilot, ``bridge`` with one (HIL), ``live`` with ``--live``, ``driver``
    never (a real boat's instruments). A ``live`` node subscribes to whatever is there: its inputs are not
    listed (nor checked). ``stage`` is the pilot stage or core it hosts. ``inputs``/``outputs`` are the contract
    topics it subscribes to and publishes (the lock-step protocol topics aside): the launcher's link
    check derives from them. ``stop_rank``: nodes stop in ascending rank (the pilot before the sensors,
    the sensors before the simulator, and the bag recorder last).
    """

    name: str
    package: str
    module: str
    specs_ref: str
    """``module:ATTRIBUTE`` of a list of :class:`ParamSpec` (or a zero-argument function returning one)."""
    description: str
    role: str = "driver"
    stage: str = ""
    inputs: tuple[topics.Topic, ...] = ()
    outputs: tuple[topics.Topic, ...] = ()
    stop_rank: int = 1
    sensor_key: str = ""
    """A sensor emulator: its key in the mission's ``sensors`` section."""

    @property
    def executable(self) -> str:
        """The console script (``ros2 run PACKAGE EXECUTABLE``): the node's name."""
        return self.name

    def specs(self) -> list[ParamSpec]:
        mod, attr = self.specs_ref.split(":")
        obj = getattr(importlib.import_module(mod), attr)
        return list(obj() if callable(obj) else obj)


T = topics
GPS = (T.GPS_FIX, T.GPS_VEL)
NODES: dict[str, NodeInfo] = {n.name: n for n in (
    NodeInfo("sim_node", "sail_sim", "sail_sim.nodes.sim_node", "sail_sim.nodes.sim_params:SPECS",
             "physics and environment: /clock, /sim/odom, /sim/true_wind, /sim/current, /sim/accel, /sim/joint_states, "
             "/sim/stopped",
             "sim", "physics", (T.CMD_RUDDER, T.CMD_SAIL, T.CMD_SAIL_SET, T.CMD_REEF),
             (T.CLOCK, T.SIM_ODOM, T.SIM_TRUE_WIND, T.SIM_CURRENT, T.SIM_ACCEL, T.SIM_JOINT_STATES, T.SIM_STOPPED), 3),
    NodeInfo("gps_node", "sail_sim", "sail_sim.nodes.gps_node", "sail_sim.nodes.sensor_params:gps_specs",
             "GPS emulator: /gps/fix and /gps/vel from the simulator's ground truth", "sensor", "gps",
             (T.SIM_ODOM,), GPS, 2, "gps"),
    NodeInfo("wind_vane_node", "sail_sim", "sail_sim.nodes.wind_vane_node",
             "sail_sim.nodes.sensor_params:wind_vane_specs", "wind vane emulator: /wind/apparent", "sensor",
             "wind vane", (T.SIM_ODOM, T.SIM_TRUE_WIND), (T.WIND_APPARENT,), 2, "wind_vane"),
    NodeInfo("imu_node", "sail_sim", "sail_sim.nodes.imu_node", "sail_sim.nodes.sensor_params:imu_specs",
             "IMU/compass emulator: /imu/data", "sensor", "imu", (T.SIM_ODOM, T.SIM_ACCEL), (T.IMU_DATA,), 2, "imu"),
    NodeInfo("water_speed_node", "sail_sim", "sail_sim.nodes.water_speed_node",
             "sail_sim.nodes.sensor_params:water_speed_specs", "paddle-wheel emulator: /speed/water", "sensor",
             "water speed", (T.SIM_ODOM, T.SIM_CURRENT), (T.SPEED_WATER,), 2, "water_speed"),
    NodeInfo("guidance_node", "sail_pilot", "sail_pilot.nodes.guidance_node", "sail_pilot.nodes.guidance_node:SPECS",
             "guidance stage (waypoints, wind estimate, strategy): /pilot/desired_heading, /pilot/sail_request, "
             "/pilot/mode, /pilot/status", "pilot", "guidance",
             (*GPS, T.WIND_APPARENT, T.IMU_DATA, T.MISSION_WAYPOINTS),
             (T.PILOT_DESIRED_HEADING, T.PILOT_SAIL_REQUEST, T.PILOT_MODE, T.PILOT_STATUS), 1),
    NodeInfo("sail_controller_node", "sail_pilot", "sail_pilot.nodes.sail_controller_node",
             "sail_pilot.nodes.sail_controller_node:SPECS",
             "sail stage: /pilot/sail_request -> /cmd/sail, /cmd/sail_set, /cmd/reef", "pilot",
             "sail", (T.PILOT_SAIL_REQUEST,), (T.CMD_SAIL, T.CMD_SAIL_SET, T.CMD_REEF), 1),
    NodeInfo("heading_controller_node", "sail_pilot", "sail_pilot.nodes.heading_controller_node",
             "sail_pilot.nodes.heading_controller_node:SPECS", "heading stage (PID): /pilot/desired_heading -> "
             "/cmd/rudder", "pilot", "heading", (T.PILOT_DESIRED_HEADING, T.IMU_DATA, *GPS), (T.CMD_RUDDER,), 1),
    NodeInfo("serial_bridge_node", "sail_drivers", "sail_drivers.bridge.node",
             "sail_drivers.bridge.params:bridge_specs",
             "serial bridge to the MCU: sensors out as NMEA/HMC6343, RSA/XDR in as /cmd/rudder and /cmd/sail",
             "bridge", "microcontroller", (*GPS, T.WIND_APPARENT, T.IMU_DATA, T.MISSION_WAYPOINTS),
             (T.CMD_RUDDER, T.CMD_SAIL, T.PILOT_DESIRED_HEADING, T.PILOT_STATUS), 1),
    NodeInfo("nmea_driver_node", "sail_drivers", "sail_drivers.driver.node",
             "sail_drivers.driver.params:driver_specs",
             "NMEA 0183 instruments (serial or capture replay): /gps/fix, /gps/vel, /wind/apparent, /imu/data, "
             "/speed/water", "driver", "instruments", (), (*GPS, T.WIND_APPARENT, T.IMU_DATA, T.SPEED_WATER), 1),
    NodeInfo("foxglove_node", "sail_bringup", "sail_bringup.live.node", "sail_bringup.live.node:SPECS",
             "live view: a Foxglove WebSocket server forwarding every topic, the simulated time, and /viz/scene",
             "live", "live view", (), (), 0),
    NodeInfo("viz_node", "sail_bringup", "sail_bringup.viz.node", "sail_bringup.viz.node:SCENE_SPECS",
             "the scene alone (for RViz2): /viz/scene", "live", "scene", (), (T.VIZ_SCENE,), 0),
)}


def nodes_with_role(role: str) -> tuple[NodeInfo, ...]:
    return tuple(n for n in NODES.values() if n.role == role)


def expected_links(running: list[str], recorder: str | None) -> list[tuple[topics.Topic, list[str], list[str]]]:
    """``(topic, publishers, subscribers)`` the launcher waits for: every output of a running node, with
    every running node that takes it as an input (and the recorder, but for /clock)."""
    infos = [NODES[n] for n in running if n in NODES]
    out = []
    for n in infos:
        for t in n.outputs:
            subs = [m.name for m in infos if t in m.inputs]
            if recorder is not None and t is not topics.CLOCK:
                subs.append(recorder)
            out.append((t, [n.name], subs))
    return out


def stop_order(running: list[str], first: tuple[str, ...] = (), last: tuple[str, ...] = ()) -> list[str]:
    """The running nodes in stop order (``first`` before them, ``last`` after: non-node processes)."""
    return [*first, *sorted((n for n in running if n in NODES), key=lambda n: NODES[n].stop_rank), *last]
