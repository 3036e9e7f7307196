"""sail_msgs_py.wire against the real CDR: rclpy's serializer and rosbags' (both endians).

Fast CDR leaves its alignment padding unset (and may add a few bytes after an empty sequence), so the
bytes are compared as messages: rosbags (which refuses a size mismatch) decodes ours, and the same
number of rclpy's bytes, to equal fields.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import Stores, get_typestore

from sail_msgs_py import msgconv as mc
from sail_msgs_py import wire
from sail_msgs_py.errors import CdrError
from sail_msgs_py.readings import ImuReading

TS = get_typestore(Stores.ROS2_JAZZY)
num = st.floats(-1e6, 1e6, allow_nan=False)
stamp = st.floats(0.0, 4.0e6)
frames = st.sampled_from(["", "map", "base_link", "boat_1/base_link", "éte"])


def _same(ours: bytes, theirs: bytes | memoryview, typename: str) -> None:
    """``ours`` and ``theirs`` are the same message (padding aside)."""
    assert len(theirs) >= len(ours)

    def eq(a: Any, b: Any, where: str) -> None:
        if dataclasses.is_dataclass(a):
            for f in dataclasses.fields(a):
                eq(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
        elif isinstance(a, np.ndarray):
            assert np.array_equal(a, b), where
        elif isinstance(a, list):
            assert len(a) == len(b), where
            for i, (x, y) in enumerate(zip(a, b, strict=True)):
                eq(x, y, f"{where}[{i}]")
        else:
            assert a == b, where

    eq(TS.deserialize_cdr(ours, typename), TS.deserialize_cdr(bytes(theirs)[:len(ours)], typename), typename)


def _stamp(header: object, t_s: float, frame_id: str) -> None:
    ns = mc.s_to_ns(t_s)
    header.stamp.sec, header.stamp.nanosec = ns // 1_000_000_000, ns % 1_000_000_000  # type: ignore[attr-defined]
    header.frame_id = frame_id  # type: ignore[attr-defined]


@settings(max_examples=60, deadline=None)
@given(stamp, num, num, num, frames)
def test_vector3_stamped_is_rclpys_bytes(t: float, x: float, y: float, z: float, frame: str) -> None:
    from geometry_msgs.msg import Vector3Stamped

    m = Vector3Stamped()
    _stamp(m.header, t, frame)
    m.vector.x, m.vector.y, m.vector.z = x, y, z
    data = wire.vector3_stamped_cdr(t, x, y, z, frame)
    _same(data, serialize_message(m), "geometry_msgs/msg/Vector3Stamped")
    assert wire.vector3_from_cdr(data) == (mc.stamp_to_s(m.header.stamp), (x, y, z))
    be = bytes(TS.serialize_cdr(TS.deserialize_cdr(data, "geometry_msgs/msg/Vector3Stamped"),
                                "geometry_msgs/msg/Vector3Stamped", little_endian=False))
    assert wire.vector3_from_cdr(be) == wire.vector3_from_cdr(data)


@settings(max_examples=60, deadline=None)
@given(stamp, num, num, frames)
def test_accel_stamped_is_rclpys_bytes(t: float, ax: float, ay: float, frame: str) -> None:
    data = wire.accel_stamped_cdr(t, ax, ay, frame)
    m = deserialize_message(data, type(mc.accel_msg(0.0, 0.0, 0.0)))
    assert (m.accel.linear.x, m.accel.linear.y, m.accel.linear.z) == (ax, ay, 0.0)
    assert (m.accel.angular.x, m.accel.angular.y, m.accel.angular.z) == (0.0, 0.0, 0.0)
    assert m.header.frame_id == frame
    _same(data, serialize_message(m), "geometry_msgs/msg/AccelStamped")
    assert wire.accel_from_cdr(data) == (mc.stamp_to_s(m.header.stamp), (ax, ay, 0.0))


odom_states = st.builds(mc.odom_state, stamp, num, num, st.floats(-1.5, 1.5), st.floats(-math.pi, math.pi),
                        st.floats(-30, 30), st.floats(-30, 30), st.floats(-5, 5), st.floats(-5, 5))


@settings(max_examples=60, deadline=None)
@given(odom_states, frames, frames)
def test_odometry_is_rclpys_bytes_and_reads_back(s: mc.OdomState, frame: str, child: str) -> None:
    from nav_msgs.msg import Odometry

    m = Odometry()
    _stamp(m.header, s.t_s, frame)
    m.child_frame_id = child
    p, o, tw = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
    p.x, p.y = s.east_m, s.north_m
    o.x, o.y, o.z, o.w = s.quaternion
    tw.linear.x, tw.linear.y = s.u_ground_mps, s.v_ground_mps
    tw.angular.x, tw.angular.y, tw.angular.z = s.angular_radps
    data = wire.odometry_cdr(s, frame, child)
    _same(data, serialize_message(m), "nav_msgs/msg/Odometry")
    assert wire.odometry_from_cdr(data) == s == mc.odom_state_from_msg(m)
    assert wire.odometry_from_cdr(serialize_message(m)) == s
    back = TS.deserialize_cdr(data, "nav_msgs/msg/Odometry")
    assert mc.odom_state_from_msg(back) == s and back.child_frame_id == child
    be = bytes(TS.serialize_cdr(back, "nav_msgs/msg/Odometry", little_endian=False))
    assert wire.odometry_from_cdr(be) == s


@settings(max_examples=60, deadline=None)
@given(stamp, st.floats(-0.7, 0.7), st.floats(-0.7, 0.7), st.floats(-math.pi, math.pi), st.floats(0.001, 1.0),
       st.one_of(st.none(), st.tuples(num, num, num)), st.one_of(st.none(), st.tuples(num, num, num)), frames)
def test_imu_decodes_as_the_reading(t: float, roll: float, pitch: float, yaw: float, sigma: float,
                                    gyro: tuple[float, float, float] | None,
                                    acc: tuple[float, float, float] | None, frame: str) -> None:
    r = ImuReading(t, yaw, pitch, roll, gyro_flu_radps=gyro, accel_flu_mps2=acc, yaw_sigma_rad=sigma)
    data = wire.imu_cdr(r, frame)
    m = mc.imu_msg(r, frame)
    _same(data, serialize_message(m), "sensor_msgs/msg/Imu")
    assert m.header.frame_id == frame
    assert mc.imu_reading_from_msg(m) == mc.through_wire(r)
    assert mc.imu_reading_from_msg(TS.deserialize_cdr(data, "sensor_msgs/msg/Imu")) == mc.through_wire(r)
    assert wire.imu_from_cdr(data) == wire.imu_from_cdr(serialize_message(m)) == mc.through_wire(r)
    assert (m.angular_velocity_covariance[0] == -1.0) == (gyro is None)
    assert (m.linear_acceleration_covariance[0] == -1.0) == (acc is None)


@pytest.mark.parametrize("names", [[], ["rudder"], ["rudder_joint", "sail_joint"], ["a", "bcdefgh", "ij"]])
def test_joint_state_is_rclpys_bytes(names: list[str]) -> None:
    from sensor_msgs.msg import JointState

    positions = [0.25 * (i + 1) for i in range(len(names))]
    m = JointState()
    _stamp(m.header, 12.3456789, "")
    m.name, m.position = names, positions
    data = wire.joint_state_cdr(12.3456789, names, positions)
    _same(data, serialize_message(m), "sensor_msgs/msg/JointState")
    back = deserialize_message(data, JointState)
    assert list(back.name) == names and list(back.position) == positions
    with pytest.raises(CdrError, match="2 names for 1 positions"):
        wire.joint_state_cdr(0.0, ["a", "b"], [0.0])


@settings(max_examples=40, deadline=None)
@given(stamp)
def test_clock(t: float) -> None:
    from rosgraph_msgs.msg import Clock

    data = wire.clock_cdr(t)
    _same(data, serialize_message(Clock(clock=mc.time_msg(t))), "rosgraph_msgs/msg/Clock")
    assert mc.stamp_to_s(deserialize_message(data, Clock).clock) == mc.quantize_s(t)


def test_truncated_and_foreign_bytes_are_refused() -> None:
    data = wire.odometry_cdr(mc.odom_state(1.0, 2.0, 3.0, 0.1, 0.2, 1.0, 0.0, 0.0, 0.0))
    with pytest.raises(CdrError, match="too short for its fields"):
        wire.odometry_from_cdr(data[:100])
    with pytest.raises(CdrError, match="ends inside a string length"):
        wire.odometry_from_cdr(data[:14])
    with pytest.raises(CdrError, match="0007 is XCDR2; allowed here: 0001"):
        wire.odometry_from_cdr(b"\x00\x07" + data[2:])
    with pytest.raises(CdrError, match="unknown CDR encapsulation 0102"):
        wire.vector3_from_cdr(b"\x01\x02" + data[2:])
