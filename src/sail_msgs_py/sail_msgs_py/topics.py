"""Topic names, message types and QoS profiles: DESIGN section 4, in code.

Other packages take every topic name, type and QoS from here and never retype
them. Names are relative (no leading slash in the resolved sense is needed by
users): a node started in a namespace ``/boat1`` publishes ``/boat1/sim/odom``.
The constants keep the leading slash of the contract; :attr:`Topic.relative`
gives the namespace-relative form that nodes should use.

Nothing here imports rclpy at import time: :meth:`QosSpec.to_rclpy` and
:meth:`Topic.msg_class` import lazily, so pure cores can use the names.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, Literal

Reliability = Literal["reliable", "best_effort"]
Durability = Literal["volatile", "transient_local"]


@dataclass(frozen=True)
class QosSpec:
    """A QoS profile described without rclpy (history is always keep-last)."""

    name: str
    reliability: Reliability
    durability: Durability
    depth: int

    def to_rclpy(self) -> Any:
        """The equivalent ``rclpy.qos.QoSProfile``."""
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

        return QoSProfile(  # type: ignore[no-untyped-call]
            history=HistoryPolicy.KEEP_LAST,
            depth=self.depth,
            reliability=(
                ReliabilityPolicy.RELIABLE if self.reliability == "reliable" else ReliabilityPolicy.BEST_EFFORT
            ),
            durability=(
                DurabilityPolicy.TRANSIENT_LOCAL
                if self.durability == "transient_local"
                else DurabilityPolicy.VOLATILE
            ),
        )


SENSOR_QOS = QosSpec("sensor_data", "best_effort", "volatile", 5)
"""Sensor topics: best effort, keep last 5 (as rclpy's qos_profile_sensor_data)."""
RELIABLE_QOS = QosSpec("reliable", "reliable", "volatile", 10)
"""Commands, pilot outputs and simulator ground truth: reliable, keep last 10."""
LATCHED_QOS = QosSpec("latched", "reliable", "transient_local", 1)
"""Mission: reliable, transient local (latched), keep last 1."""
CLOCK_QOS = QosSpec("clock", "best_effort", "volatile", 1)
"""/clock, as rclpy's time source subscribes to it (best effort, depth 1)."""


@dataclass(frozen=True)
class Topic:
    """One topic of the contract: its name, its ROS 2 type (``pkg/msg/Name``) and its QoS."""

    name: str
    type_name: str
    qos: QosSpec
    description: str

    @property
    def relative(self) -> str:
        """The name without its leading slash, so that namespaces and remapping apply."""
        return self.name.lstrip("/")

    def msg_class(self) -> type:
        """Import and return the rclpy message class (e.g. ``nav_msgs.msg.Odometry``)."""
        pkg, kind, cls = self.type_name.split("/")
        msg_type: type = getattr(importlib.import_module(f"{pkg}.{kind}"), cls)
        return msg_type


CLOCK = Topic("/clock", "rosgraph_msgs/msg/Clock", CLOCK_QOS, "simulation clock (sim_node only)")
SIM_ODOM = Topic(
    "/sim/odom", "nav_msgs/msg/Odometry", RELIABLE_QOS,
    "ground truth; frame map (ENU), child base_link (FLU); twist in base_link",
)
SIM_TRUE_WIND = Topic(
    "/sim/true_wind", "geometry_msgs/msg/Vector3Stamped", RELIABLE_QOS, "true wind at the boat, ENU velocity, m/s"
)
SIM_CURRENT = Topic(
    "/sim/current", "geometry_msgs/msg/Vector3Stamped", RELIABLE_QOS, "current at the boat, ENU velocity, m/s"
)
SIM_ACCEL = Topic(
    "/sim/accel", "geometry_msgs/msg/AccelStamped", RELIABLE_QOS,
    "ground truth: the model's acceleration over ground in level base_link (FLU), m/s^2, no gravity",
)
SIM_JOINT_STATES = Topic(
    "/sim/joint_states", "sensor_msgs/msg/JointState", RELIABLE_QOS,
    "actual rudder_joint and sail_joint angles, rad",
)
SIM_STOPPED = Topic(
    "/sim/stopped", "diagnostic_msgs/msg/DiagnosticArray", LATCHED_QOS,
    "why the simulation stopped before the mission's end (a boat left a field file's area): one ERROR status "
    "named sim_node, its message the reason, header.stamp the simulated time it stopped at; latched, sent once",
)
SIM_STEP = Topic(
    "/sim/step", "rosgraph_msgs/msg/Clock", RELIABLE_QOS,
    "lock-step: the sensors have handled the truth of this step; the pilot nodes run it (sail_msgs_py.lockstep)",
)
SIM_STEP_ACK = Topic(
    "/sim/step_ack", "sensor_msgs/msg/TimeReference", QosSpec("lockstep_ack", "reliable", "volatile", 50),
    "lock-step: a node handled the step header.stamp and needs step time_ref next; source = its name",
)
GPS_FIX = Topic("/gps/fix", "sensor_msgs/msg/NavSatFix", SENSOR_QOS, "GPS fix, WGS-84, covariance filled")
GPS_VEL = Topic("/gps/vel", "geometry_msgs/msg/TwistStamped", SENSOR_QOS, "velocity over ground, ENU, m/s")
WIND_APPARENT = Topic(
    "/wind/apparent", "geometry_msgs/msg/Vector3Stamped", SENSOR_QOS, "apparent wind velocity in base_link (FLU), m/s"
)
IMU_DATA = Topic("/imu/data", "sensor_msgs/msg/Imu", SENSOR_QOS, "orientation ENU; unknown fields per REP-145")
SPEED_WATER = Topic(
    "/speed/water", "geometry_msgs/msg/TwistStamped", SENSOR_QOS, "speed through water, linear.x in base_link, m/s"
)
MISSION_WAYPOINTS = Topic(
    "/mission/waypoints", "nav_msgs/msg/Path", LATCHED_QOS, "mission marks as poses in map (ENU), latched"
)
PILOT_DESIRED_HEADING = Topic(
    "/pilot/desired_heading", "std_msgs/msg/Float64", RELIABLE_QOS,
    "guidance -> heading stage, one per rudder run: the ENU yaw to steer, rad (NaN: none yet)",
)
PILOT_MODE = Topic("/pilot/mode", "std_msgs/msg/String", RELIABLE_QOS, "sailing mode (upwind, direct, ...)")
PILOT_STATUS = Topic(
    "/pilot/status", "diagnostic_msgs/msg/DiagnosticArray", RELIABLE_QOS,
    "active waypoint, validations, faults",
)
PILOT_SAIL_REQUEST = Topic(
    "/pilot/sail_request", "std_msgs/msg/Float64MultiArray", RELIABLE_QOS,
    "guidance -> sail stage, one per rudder run: the wind for the sheet law and any sheet override "
    "(labelled entries, SAIL_REQUEST_FIELDS; NaN = none)",
)
SAIL_REQUEST_FIELDS: tuple[str, ...] = (
    "tws_mps", "twa_rad", "awa_rad", "desired_twa_rad", "assist", "sheet_override_rad", "sheet_override_source",
    "stamp_s",
)
"""The entries of ``/pilot/sail_request``, in order (the ``layout.dim`` labels): true wind speed m/s;
true and apparent wind angle at the heading now, rad (from, CCW from the bow); true wind angle at the
desired heading, rad; bear-away assist allowed (1/0); the sheet override, rad; its source (the index
of ``sail_pilot.modes.SheetSource``); the guidance rudder run's time, s (the sail-set decision's clock)."""
PILOT_EVENT_STATUS = "event"
"""``/pilot/status``: the ``DiagnosticStatus.name`` of one pilot event (values ``stamp_s``, ``kind``, ``index``,
``detail``: a row of events.csv). For the launcher's summary and logs; no stage reads it."""
CMD_RUDDER = Topic("/cmd/rudder", "std_msgs/msg/Float64", RELIABLE_QOS, "rudder angle, rad, positive turns to port")
CMD_SAIL = Topic("/cmd/sail", "std_msgs/msg/Float64", RELIABLE_QOS, "sheet limit, rad in [0, pi/2]")
CMD_SAIL_SET = Topic(
    "/cmd/sail_set", "std_msgs/msg/UInt8", RELIABLE_QOS,
    "sail set: 0 main + headsail, 1 main + spinnaker (a boat without a spinnaker ignores it); pilot sail stage "
    "-> sim_node. Not on the HIL wire",
)
SAIL_SET_UPWIND = 0
"""``/cmd/sail_set`` value: main and headsail (sail_sim.sailplan.SET_UPWIND)."""
SAIL_SET_SPINNAKER = 1
"""``/cmd/sail_set`` value: main and spinnaker (sail_sim.sailplan.SET_SPINNAKER)."""
CMD_REEF = Topic(
    "/cmd/reef", "std_msgs/msg/Float32", RELIABLE_QOS,
    "reef: fraction of full hoist in [0, 1] (1 = full sail; the boat saturates it to its sail_plan.reef_min "
    "and reaches it as a ramp; a boat that cannot reef ignores it); pilot sail stage -> sim_node. Not on the "
    "HIL wire",
)
VIZ_SCENE = Topic(
    "/viz/scene", "visualization_msgs/msg/MarkerArray", RELIABLE_QOS,
    "the scene in frame map: hull, boom and rudder at their actual angles, wind and current arrows, marks, "
    "laylines, track, desired heading",
)
VIZ_SOG = Topic("/viz/sog", "std_msgs/msg/Float64", RELIABLE_QOS,
                "live view: ground-truth speed over ground, m/s (at the scene's rate)")
VIZ_VMG = Topic("/viz/vmg", "std_msgs/msg/Float64", RELIABLE_QOS,
                "live view: ground-truth velocity made good towards the active mark, m/s (at the scene's rate)")
VIZ_HEADING = Topic("/viz/heading", "std_msgs/msg/Float64", RELIABLE_QOS,
                    "live view: ground-truth heading, ENU yaw, rad (to plot against /pilot/desired_heading)")

ALL_TOPICS: tuple[Topic, ...] = (
    CLOCK, SIM_ODOM, SIM_TRUE_WIND, SIM_CURRENT, SIM_ACCEL, SIM_JOINT_STATES, SIM_STOPPED, SIM_STEP, SIM_STEP_ACK,
    GPS_FIX, GPS_VEL, WIND_APPARENT, IMU_DATA, SPEED_WATER, MISSION_WAYPOINTS, PILOT_DESIRED_HEADING, PILOT_MODE,
    PILOT_STATUS, PILOT_SAIL_REQUEST, CMD_RUDDER, CMD_SAIL, VIZ_SCENE, VIZ_SOG, VIZ_VMG, VIZ_HEADING,
)
"""Every topic of the contract, in DESIGN order."""

CONTROL_TOPICS: tuple[Topic, ...] = (CMD_SAIL_SET, CMD_REEF)
"""Typed control topics between the pilot stages and the simulator, beyond DESIGN's table (section 4)."""

BY_NAME: dict[str, Topic] = {t.name: t for t in (*ALL_TOPICS, *CONTROL_TOPICS)}

SIM_PAUSE_SERVICE = "/sim/pause"
"""std_srvs/SetBool on sim_node: ``data=True`` pauses the simulation, ``False`` runs it."""

FRAME_MAP = "map"
"""World frame id: ENU, origin at the mission origin."""
FRAME_BASE_LINK = "base_link"
"""Body frame id: FLU at the centre of mass."""
JOINT_RUDDER = "rudder_joint"
JOINT_SAIL = "sail_joint"
