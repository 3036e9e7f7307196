"""A synthetic simulator-like bag for the plot and info tests (no rclpy: rosbags serialises).

A boat starts at the mission origin, sails at ``speed_mps`` towards each mark
in turn (turning on reaching it) and records every contract topic the plots
use, at ``rate_hz``, with receive stamps from ``t0_ns``. The truth is returned
so tests can compare the extracted series with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rosbags.typesys import Stores, get_typestore

from sail_bringup.bag.qos import qos_from_spec
from sail_bringup.bag.writer import BagWriter
from sail_msgs_py import geo, topics
from sail_msgs_py.frames import quaternion_from_rpy, world_enu_to_body

ORIGIN = (48.0, -4.5)
MARKS = [(100.0, 50.0), (150.0, -50.0)]
TRUE_WIND_ENU = (0.0, -5.0)  # wind from the north, m/s
MARK_RADIUS_M = 10.0


@dataclass
class Truth:
    t_s: np.ndarray
    east_m: np.ndarray
    north_m: np.ndarray
    yaw_enu_rad: np.ndarray
    speed_mps: float


def make_sim_bag(path: Path, duration_s: float = 60.0, rate_hz: float = 10.0, speed_mps: float = 2.0,
                 skip: tuple[str, ...] = (), t0_ns: int = 1_700_000_000_000_000_000) -> Truth:
    ts = get_typestore(Stores.ROS2_JAZZY)
    T = ts.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    V3, Q, P = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"], T["geometry_msgs/msg/Point"]
    chosen = [t for t in (topics.GPS_FIX, topics.GPS_VEL, topics.SIM_ODOM, topics.IMU_DATA,
                          topics.PILOT_DESIRED_HEADING, topics.CMD_RUDDER, topics.CMD_SAIL, topics.SIM_JOINT_STATES,
                          topics.WIND_APPARENT, topics.SIM_TRUE_WIND, topics.MISSION_WAYPOINTS) if t.name not in skip]
    e = n = 0.0
    k = 0
    rows = []
    with BagWriter(path) as w:
        for t in chosen:
            w.add_topic(t.name, t.type_name, [qos_from_spec(t.qos)])

        def put(topic: topics.Topic, t_ns: int, msg: object) -> None:
            if topic in chosen:
                w.write(topic.name, t_ns, ts.serialize_cdr(msg, topic.type_name))

        def hdr(t_s: float, frame: str):
            sec = int(t_s)
            return Header(Time(sec, int((t_s - sec) * 1e9)), frame)

        if topics.MISSION_WAYPOINTS in chosen:
            poses = [T["geometry_msgs/msg/PoseStamped"](hdr(0, "map"), T["geometry_msgs/msg/Pose"](
                P(mx, my, 0.0), Q(0.0, 0.0, 0.0, 1.0))) for mx, my in MARKS]
            put(topics.MISSION_WAYPOINTS, t0_ns, T["nav_msgs/msg/Path"](hdr(0, "map"), poses))
        steps = int(duration_s * rate_hz)
        for i in range(steps):
            t_s = i / rate_hz
            t_ns = t0_ns + 1_000_000 + int(t_s * 1e9)
            mx, my = MARKS[k]
            if math.hypot(mx - e, my - n) < MARK_RADIUS_M and k < len(MARKS) - 1:
                k += 1
                mx, my = MARKS[k]
            desired = math.atan2(my - n, mx - e)
            yaw = desired + 0.05 * math.sin(0.5 * t_s)
            ve, vn = speed_mps * math.cos(yaw), speed_mps * math.sin(yaw)
            rows.append((t_s, e, n, yaw))
            h = hdr(t_s, "map")
            qx, qy, qz, qw = quaternion_from_rpy(0.0, 0.0, yaw)
            odom = T["nav_msgs/msg/Odometry"](
                h, "base_link",
                T["geometry_msgs/msg/PoseWithCovariance"](T["geometry_msgs/msg/Pose"](P(e, n, 0.0), Q(qx, qy, qz, qw)),
                                                           np.zeros(36)),
                T["geometry_msgs/msg/TwistWithCovariance"](T["geometry_msgs/msg/Twist"](V3(speed_mps, 0, 0),
                                                                                         V3(0, 0, 0)), np.zeros(36)))
            put(topics.SIM_ODOM, t_ns, odom)
            lat, lon = geo.enu_to_latlon(e, n, *ORIGIN)
            status = T["sensor_msgs/msg/NavSatStatus"](0, 1)
            put(topics.GPS_FIX, t_ns, T["sensor_msgs/msg/NavSatFix"](hdr(t_s, "gps"), status, lat, lon, 0.0,
                                                                     np.eye(3).ravel() * 6.25, 2))
            put(topics.GPS_VEL, t_ns, T["geometry_msgs/msg/TwistStamped"](
                hdr(t_s, "gps"), T["geometry_msgs/msg/Twist"](V3(ve, vn, 0.0), V3(0, 0, 0))))
            cov = np.zeros(9)
            unknown = np.array([-1.0] + [0.0] * 8)
            put(topics.IMU_DATA, t_ns, T["sensor_msgs/msg/Imu"](hdr(t_s, "base_link"), Q(qx, qy, qz, qw), cov,
                                                                V3(0, 0, 0), unknown, V3(0, 0, 0), unknown))
            F64 = T["std_msgs/msg/Float64"]
            put(topics.PILOT_DESIRED_HEADING, t_ns, F64(desired))
            put(topics.CMD_RUDDER, t_ns, F64(0.5 * (desired - yaw)))
            put(topics.CMD_SAIL, t_ns, F64(0.6))
            put(topics.SIM_JOINT_STATES, t_ns, T["sensor_msgs/msg/JointState"](
                hdr(t_s, "base_link"), [topics.JOINT_RUDDER, topics.JOINT_SAIL],
                np.array([0.5 * (desired - yaw), 0.55]), np.zeros(2), np.zeros(2)))
            ax, ay = TRUE_WIND_ENU[0] - ve, TRUE_WIND_ENU[1] - vn
            bx, by = world_enu_to_body(ax, ay, yaw)
            put(topics.WIND_APPARENT, t_ns, T["geometry_msgs/msg/Vector3Stamped"](hdr(t_s, "base_link"),
                                                                                  V3(bx, by, 0.0)))
            put(topics.SIM_TRUE_WIND, t_ns, T["geometry_msgs/msg/Vector3Stamped"](h, V3(*TRUE_WIND_ENU, 0.0)))
            e += ve / rate_hz
            n += vn / rate_hz
    arr = np.asarray(rows)
    return Truth(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], speed_mps)
