"""The CDR bytes of the messages that go out at every simulator publish, written and read without rclpy.

At 50x real time ``sim_node`` sends its ground truth 500 times a second
(``/sim/odom``, ``/sim/true_wind``, ``/sim/current``, ``/sim/accel``,
``/sim/joint_states``, ``/clock``) and ``imu_node`` its readings as often. Building
an rclpy message and converting it costs 50-300 us (an ``Odometry`` carries two
36-double covariances); packing the same bytes with :mod:`struct` costs a few
microseconds, and rclpy publishes bytes as they are (``Publisher.publish(bytes)``).
Readers on ``raw=True`` subscriptions decode them here too (the stamp, the
pose, the twist), instead of building the whole message.

These functions are the one definition of what the messages carry: the
``*_msg`` builders of :mod:`sail_msgs_py.msgconv` deserialize these bytes, and a
test checks every encoder and decoder against rclpy's and rosbags' CDR.

Layout (OMG XCDR1, as rmw_fastrtps writes it): a 4-byte encapsulation header
(``00 01 00 00``: little-endian; decoders accept ``00 00``, big-endian, and refuse
XCDR2, which aligns differently), then the fields in order, each aligned to its
size (up to 8) counted from the end of the header; a string is a ``uint32``
length (with the NUL) and its bytes; a sequence is a ``uint32`` count and its
items. Units and frames: as in :mod:`sail_msgs_py.msgconv`.
No rclpy import.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Sequence
from functools import lru_cache

from sail_msgs_py.cdr import byte_order
from sail_msgs_py.errors import CdrError
from sail_msgs_py.frames import quaternion_from_rpy
from sail_msgs_py.msgconv import OdomState, imu_reading_from_values, ns_to_s, s_to_ns
from sail_msgs_py.readings import ImuReading
from sail_msgs_py.topics import FRAME_BASE_LINK, FRAME_MAP

ENCAPSULATION_LE = b"\x00\x01\x00\x00"
_XCDR2 = (0x06, 0x07)
_COV36 = 36 * 8
UNKNOWN_COVARIANCE = (-1.0,) + (0.0,) * 8
"""REP-145: a field the sensor does not provide (``covariance[0] = -1``)."""


def _stamp(t_s: float) -> tuple[int, int]:
    ns = s_to_ns(t_s)
    return ns // 1_000_000_000, ns % 1_000_000_000


def _pad(offset: int, align: int) -> int:
    return (-offset) % align


@lru_cache(maxsize=64)
def _strings(offset: int, texts: tuple[str, ...], then_align: int) -> tuple[bytes, int]:
    """The serialized ``texts`` (strings in a row) starting at payload ``offset``, padded for a field of
    alignment ``then_align`` after them; returns the bytes and the offset after them."""
    out = bytearray()
    for t in texts:
        raw = t.encode() + b"\x00"
        p = _pad(offset, 4)
        out += b"\x00" * p + struct.pack("<I", len(raw)) + raw
        offset += p + 4 + len(raw)
    p = _pad(offset, then_align)
    out += b"\x00" * p
    return bytes(out), offset + p


@lru_cache(maxsize=64)
def _layout(frames: tuple[str, ...], body: str) -> struct.Struct:
    """``encapsulation, sec, nanosec, <frame strings>, <body>`` as one little-endian Struct."""
    strings, _ = _strings(8, frames, 8)
    return struct.Struct(f"<4siI{len(strings)}s{body}")


def _frames_bytes(frames: tuple[str, ...]) -> bytes:
    return _strings(8, frames, 8)[0]


# --- encoders ----------------------------------------------------------------------------------------

def clock_cdr(t_s: float) -> bytes:
    """``rosgraph_msgs/Clock`` at ``t_s`` seconds."""
    return ENCAPSULATION_LE + struct.pack("<iI", *_stamp(t_s))


def vector3_stamped_cdr(t_s: float, x: float, y: float, z: float = 0.0, frame_id: str = FRAME_MAP) -> bytes:
    """``geometry_msgs/Vector3Stamped``: ``(x, y, z)`` in ``frame_id``, stamped ``t_s``."""
    fr = (frame_id,)
    return _layout(fr, "3d").pack(ENCAPSULATION_LE, *_stamp(t_s), _frames_bytes(fr), float(x), float(y), float(z))


def accel_stamped_cdr(t_s: float, ax_mps2: float, ay_mps2: float, frame_id: str = FRAME_BASE_LINK) -> bytes:
    """``geometry_msgs/AccelStamped``: linear acceleration (m/s^2) in ``frame_id``; angular zero."""
    fr = (frame_id,)
    return _layout(fr, "6d").pack(ENCAPSULATION_LE, *_stamp(t_s), _frames_bytes(fr), float(ax_mps2),
                                  float(ay_mps2), 0.0, 0.0, 0.0, 0.0)


def odometry_cdr(s: OdomState, frame_id: str = FRAME_MAP, child_frame_id: str = FRAME_BASE_LINK) -> bytes:
    """``nav_msgs/Odometry`` carrying ``s`` (pose in ``frame_id``, twist in ``child_frame_id``; covariances
    zero)."""
    fr = (frame_id, child_frame_id)
    q = s.quaternion
    w = s.angular_radps
    return _layout(fr, f"7d{_COV36}x6d{_COV36}x").pack(
        ENCAPSULATION_LE, *_stamp(s.t_s), _frames_bytes(fr), s.east_m, s.north_m, 0.0, q[0], q[1], q[2], q[3],
        s.u_ground_mps, s.v_ground_mps, 0.0, w[0], w[1], w[2])


def imu_cdr(r: ImuReading, frame_id: str = FRAME_BASE_LINK, roll_pitch_sigma_rad: float = math.radians(1.0)) -> bytes:
    """``sensor_msgs/Imu`` of a reading: orientation in ENU with a diagonal covariance (roll/pitch
    ``roll_pitch_sigma_rad``, yaw the reading's sigma); an absent gyro or accelerometer has
    ``covariance[0] = -1`` (REP-145)."""
    fr = (frame_id,)
    q = quaternion_from_rpy(r.roll_rad, r.pitch_rad, r.yaw_enu_rad)
    rp = roll_pitch_sigma_rad ** 2
    gyro = (0.0, 0.0, 0.0) if r.gyro_flu_radps is None else tuple(float(v) for v in r.gyro_flu_radps)
    acc = (0.0, 0.0, 0.0) if r.accel_flu_mps2 is None else tuple(float(v) for v in r.accel_flu_mps2)
    zero9 = (0.0,) * 9
    return _layout(fr, "4d9d3d9d3d9d").pack(
        ENCAPSULATION_LE, *_stamp(r.stamp_s), _frames_bytes(fr), float(q[0]), float(q[1]), float(q[2]), float(q[3]),
        rp, 0.0, 0.0, 0.0, rp, 0.0, 0.0, 0.0, float(r.yaw_sigma_rad) ** 2,
        *gyro, *(UNKNOWN_COVARIANCE if r.gyro_flu_radps is None else zero9),
        *acc, *(UNKNOWN_COVARIANCE if r.accel_flu_mps2 is None else zero9))


def joint_state_cdr(t_s: float, names: Sequence[str], positions: Sequence[float], frame_id: str = "") -> bytes:
    """``sensor_msgs/JointState``: ``positions`` (rad) of the joints ``names``; no velocity, no effort."""
    if len(names) != len(positions):
        raise CdrError(f"joint_state_cdr: {len(names)} names for {len(positions)} positions; they must match")
    head, offset = _strings(8, (frame_id,), 4)
    body = bytearray(struct.pack("<I", len(names)))
    offset += 4
    names_bytes, offset = _strings(offset, tuple(names), 4)
    body += names_bytes
    body += struct.pack("<I", len(positions))
    offset += 4
    p = _pad(offset, 8) if positions else 0
    body += b"\x00" * p + struct.pack(f"<{len(positions)}d", *(float(v) for v in positions))
    offset += p + 8 * len(positions)
    p = _pad(offset, 4)
    body += b"\x00" * p + struct.pack("<II", 0, 0)  # velocity[], effort[]: empty
    return ENCAPSULATION_LE + struct.pack("<iI", *_stamp(t_s)) + head + bytes(body)


# --- decoders ----------------------------------------------------------------------------------------

def _skip_strings(data: bytes | bytearray | memoryview, order: str, offset: int, n: int) -> int:
    """The payload offset after ``n`` strings starting at payload ``offset``."""
    for _ in range(n):
        offset += _pad(offset, 4)
        if 4 + offset + 4 > len(data):
            raise CdrError(f"serialized message of {len(data)} bytes ends inside a string length")
        (length,) = struct.unpack_from(order + "I", data, 4 + offset)
        offset += 4 + length
    return offset


def _read(data: bytes | bytearray | memoryview, n_strings: int, body: str) -> tuple[float, tuple[float, ...]]:
    """The stamp (s) and the ``body`` values after a header's stamp and ``n_strings`` strings."""
    order = byte_order(data)
    if data[1] in _XCDR2:
        raise CdrError(f"CDR encapsulation {bytes(data[:2]).hex()} is XCDR2; allowed here: 0001 (CDR_LE), "
                       "0000 (CDR_BE), as rmw_fastrtps writes ROS messages")
    sec, nanosec = struct.unpack_from(order + "iI", data, 4)
    offset = _skip_strings(data, order, 8, n_strings)
    offset += _pad(offset, 8)
    fmt = struct.Struct(order + body)
    if 4 + offset + fmt.size > len(data):
        raise CdrError(f"serialized message of {len(data)} bytes is too short for its fields "
                       f"(needs {4 + offset + fmt.size})")
    return ns_to_s(int(sec) * 1_000_000_000 + int(nanosec)), fmt.unpack_from(data, 4 + offset)


def vector3_from_cdr(data: bytes | bytearray | memoryview) -> tuple[float, tuple[float, float, float]]:
    """The stamp (s) and ``(x, y, z)`` of a serialized ``geometry_msgs/Vector3Stamped``."""
    t_s, v = _read(data, 1, "3d")
    return t_s, (v[0], v[1], v[2])


def accel_from_cdr(data: bytes | bytearray | memoryview) -> tuple[float, tuple[float, float, float]]:
    """The stamp (s) and linear acceleration (m/s^2) of a serialized ``geometry_msgs/AccelStamped``."""
    t_s, v = _read(data, 1, "3d")
    return t_s, (v[0], v[1], v[2])


def odometry_from_cdr(data: bytes | bytearray | memoryview) -> OdomState:
    """The :class:`~sail_msgs_py.msgconv.OdomState` of a serialized ``nav_msgs/Odometry`` (the same
    floats as :func:`sail_msgs_py.msgconv.odom_state_from_msg` of the deserialized message)."""
    t_s, v = _read(data, 2, f"7d{_COV36}x6d")
    return OdomState(t_s, v[0], v[1], (v[3], v[4], v[5], v[6]), v[7], v[8], (v[10], v[11], v[12]))


def imu_from_cdr(data: bytes | bytearray | memoryview) -> ImuReading:
    """The reading of a serialized ``sensor_msgs/Imu`` (as :func:`sail_msgs_py.msgconv.imu_reading_from_msg`
    reads the deserialized message)."""
    t_s, v = _read(data, 1, "4d9d3d9d3d9d")
    return imu_reading_from_values(t_s, (v[0], v[1], v[2], v[3]), v[12], (v[13], v[14], v[15]), v[16],
                                   (v[25], v[26], v[27]), v[28])
