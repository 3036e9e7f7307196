"""Conversions between sailbot's domain values and the standard ROS messages of DESIGN section 4.

``*_msg(...)`` functions build rclpy messages (their message packages are
imported lazily, so importing this module does not import rclpy); the messages
that go out at every simulator step are written as CDR bytes by
:mod:`sail_msgs_py.wire`, and their ``*_msg`` builders deserialize those bytes. ``*_from_msg``
functions only read attributes, so they work on rclpy messages and on the
messages that ``rosbags`` deserialises alike (bag analysis uses them too).

Conventions (REP-103, REP-145, nmea_navsat_driver):

- ``/gps/fix`` NavSatFix: status FIX (0) when valid, NO_FIX (-1) otherwise; a
  diagonal position covariance from the reading's 1-sigma horizontal error.
- ``/gps/vel`` TwistStamped: ``linear.x`` east, ``linear.y`` north, m/s.
- ``/wind/apparent`` Vector3Stamped in ``base_link`` (FLU): the apparent air velocity.
- ``/imu/data`` Imu: orientation in ENU; an unknown angular velocity or linear
  acceleration has ``covariance[0] = -1``.
- ``/speed/water`` TwistStamped in ``base_link``: ``linear.x`` speed through water.
- ``/mission/waypoints`` Path in ``map``: one pose per mark (ENU metres).
- ``/sim/odom`` Odometry: :class:`OdomState` is what it carries, built by :func:`odom_state` and
  read back by :func:`odom_state_from_msg`; the in-process engine uses the same :func:`odom_state`,
  so both engines see the same floats (the yaw through the quaternion, the stamp through integer ns).
- ``/sim/accel`` AccelStamped in ``base_link`` (level FLU): the model's acceleration over ground.

Times: a stamp is integer nanoseconds; :func:`stamp_to_s` and :func:`quantize_s` turn them into
seconds the same way everywhere (a ROS clock, a message stamp, the in-process engine's grid).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.frames import body_to_world_enu, quaternion_from_rpy, rpy_from_quaternion
from sail_msgs_py.readings import GpsReading, ImuReading, WaterSpeedReading, WindReading
from sail_msgs_py.topics import FRAME_BASE_LINK, FRAME_MAP

NAVSAT_STATUS_NO_FIX = -1
NAVSAT_STATUS_FIX = 0
NAVSAT_SERVICE_GPS = 1
COVARIANCE_TYPE_DIAGONAL_KNOWN = 2


def ns_to_s(ns: int) -> float:
    """Integer nanoseconds to seconds (correctly rounded: the one conversion every host uses)."""
    return int(ns) / 1_000_000_000


def s_to_ns(t_s: float) -> int:
    return max(0, round(t_s * 1e9))


def quantize_s(t_s: float) -> float:
    """``t_s`` as it reads after a trip through a message stamp (or a ROS clock): ``ns_to_s(s_to_ns(t_s))``,
    in one call (the in-process engine's clock and event search make tens of thousands a run)."""
    ns = round(t_s * 1e9)
    return (ns if ns > 0 else 0) / 1_000_000_000


def stamp_to_s(stamp: Any) -> float:
    """A ``builtin_interfaces/Time`` to seconds (float)."""
    return ns_to_s(int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec))


def _set_stamp(header: Any, t_s: float, frame_id: str) -> None:
    ns = s_to_ns(t_s)
    header.stamp.sec = ns // 1_000_000_000
    header.stamp.nanosec = ns % 1_000_000_000
    header.frame_id = frame_id


def _from_cdr(data: bytes, cls: type[Any]) -> Any:
    """The rclpy message of class ``cls`` that the CDR ``data`` hold."""
    from rclpy.serialization import deserialize_message

    return deserialize_message(data, cls)


def time_msg(t_s: float) -> Any:
    """A ``builtin_interfaces/Time`` for ``t_s`` seconds."""
    from builtin_interfaces.msg import Time

    ns = s_to_ns(t_s)
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def gps_fix_msg(r: GpsReading, frame_id: str = "gps", altitude_m: float = 0.0) -> Any:
    from sensor_msgs.msg import NavSatFix, NavSatStatus

    m = NavSatFix()
    _set_stamp(m.header, r.stamp_s, frame_id)
    m.status = NavSatStatus(status=NAVSAT_STATUS_FIX if r.valid else NAVSAT_STATUS_NO_FIX,
                            service=NAVSAT_SERVICE_GPS)
    m.latitude, m.longitude, m.altitude = float(r.lat_deg), float(r.lon_deg), float(altitude_m)
    var_h = float(r.horizontal_sigma_m) ** 2
    m.position_covariance = [var_h, 0.0, 0.0, 0.0, var_h, 0.0, 0.0, 0.0, 4.0 * var_h]
    m.position_covariance_type = COVARIANCE_TYPE_DIAGONAL_KNOWN
    return m


def gps_vel_msg(r: GpsReading, frame_id: str = "gps") -> Any:
    from geometry_msgs.msg import TwistStamped

    m = TwistStamped()
    _set_stamp(m.header, r.stamp_s, frame_id)
    m.twist.linear.x, m.twist.linear.y = (float(v) for v in r.vel_enu_mps)
    return m


def gps_reading_from_msgs(fix: Any, vel: Any | None = None) -> GpsReading:
    """A :class:`GpsReading` from a NavSatFix and (optionally) the matching ``/gps/vel``."""
    ve = float(vel.twist.linear.x) if vel is not None else 0.0
    vn = float(vel.twist.linear.y) if vel is not None else 0.0
    cov = list(fix.position_covariance)
    return _gps_reading(stamp_to_s(fix.header.stamp), float(fix.latitude), float(fix.longitude), ve, vn,
                        float(cov[0]) if cov else 0.0, int(fix.status.status) >= NAVSAT_STATUS_FIX)


def _gps_reading(t_s: float, lat: float, lon: float, ve: float, vn: float, var_h: float, fix_ok: bool) -> GpsReading:
    return GpsReading(stamp_s=t_s, lat_deg=lat, lon_deg=lon, sog_mps=math.hypot(ve, vn), cog_enu_rad=math.atan2(vn, ve),
                      valid=fix_ok and math.isfinite(lat), horizontal_sigma_m=math.sqrt(var_h) if var_h > 0 else 2.5)


def wind_msg(r: WindReading, frame_id: str = FRAME_BASE_LINK) -> Any:
    """A ``geometry_msgs/Vector3Stamped``: the apparent air velocity in ``frame_id`` (FLU), m/s."""
    vx, vy = (float(v) for v in r.velocity_flu_mps)
    return vector3_stamped_msg(r.stamp_s, vx, vy, 0.0, frame_id)


def wind_reading_from_msg(m: Any) -> WindReading:
    return WindReading.from_velocity_flu(stamp_to_s(m.header.stamp), float(m.vector.x), float(m.vector.y))


def vector3_stamped_msg(t_s: float, x: float, y: float, z: float = 0.0, frame_id: str = FRAME_MAP) -> Any:
    """A ``geometry_msgs/Vector3Stamped`` (the bytes of :func:`sail_msgs_py.wire.vector3_stamped_cdr`)."""
    from geometry_msgs.msg import Vector3Stamped

    from sail_msgs_py import wire

    return _from_cdr(wire.vector3_stamped_cdr(t_s, x, y, z, frame_id), Vector3Stamped)


def imu_msg(r: ImuReading, frame_id: str = FRAME_BASE_LINK, roll_pitch_sigma_rad: float = math.radians(1.0)) -> Any:
    """A ``sensor_msgs/Imu`` of a reading (the bytes of :func:`sail_msgs_py.wire.imu_cdr`)."""
    from sensor_msgs.msg import Imu

    from sail_msgs_py import wire

    return _from_cdr(wire.imu_cdr(r, frame_id, roll_pitch_sigma_rad), Imu)


def imu_reading_from_msg(m: Any) -> ImuReading:
    """The reading in a ``sensor_msgs/Imu`` (rclpy or rosbags message)."""
    o, w, a = m.orientation, m.angular_velocity, m.linear_acceleration
    return imu_reading_from_values(stamp_to_s(m.header.stamp), (float(o.x), float(o.y), float(o.z), float(o.w)),
                                   float(m.orientation_covariance[8]),
                                   (float(w.x), float(w.y), float(w.z)), float(m.angular_velocity_covariance[0]),
                                   (float(a.x), float(a.y), float(a.z)), float(m.linear_acceleration_covariance[0]))


def imu_reading_from_values(t_s: float, quaternion: tuple[float, float, float, float], yaw_var: float,
                            gyro: tuple[float, float, float], gyro_cov0: float,
                            acc: tuple[float, float, float], acc_cov0: float) -> ImuReading:
    """The reading of an Imu message's fields (:func:`imu_reading_from_msg`, :func:`sail_msgs_py.wire.imu_from_cdr`):
    the attitude from the ENU quaternion, the yaw sigma from ``orientation_covariance[8]`` (rad^2), a gyro or
    accelerometer with ``covariance[0] = -1`` absent (REP-145)."""
    roll, pitch, yaw = rpy_from_quaternion(*quaternion)
    return _imu_reading(t_s, (float(roll), float(pitch), float(yaw)), None if gyro_cov0 == -1 else gyro,
                        None if acc_cov0 == -1 else acc, yaw_var)


def _imu_reading(t_s: float, rpy: tuple[float, float, float], gyro: tuple[float, float, float] | None,
                 acc: tuple[float, float, float] | None, yaw_var: float) -> ImuReading:
    return ImuReading(stamp_s=t_s, yaw_enu_rad=rpy[2], pitch_rad=rpy[1], roll_rad=rpy[0], gyro_flu_radps=gyro,
                      accel_flu_mps2=acc, yaw_sigma_rad=math.sqrt(yaw_var) if yaw_var > 0 else math.radians(2.0))


def water_speed_msg(r: WaterSpeedReading, frame_id: str = FRAME_BASE_LINK) -> Any:
    from geometry_msgs.msg import TwistStamped

    m = TwistStamped()
    _set_stamp(m.header, r.stamp_s, frame_id)
    m.twist.linear.x = float(r.speed_mps) if r.valid else float("nan")
    return m


def water_speed_from_msg(m: Any) -> WaterSpeedReading:
    return _water_reading(stamp_to_s(m.header.stamp), float(m.twist.linear.x))


def _water_reading(t_s: float, v: float) -> WaterSpeedReading:
    return WaterSpeedReading(stamp_s=t_s, speed_mps=v if math.isfinite(v) else 0.0, valid=math.isfinite(v))


def _floats(v: Sequence[float] | None) -> tuple[float, float, float] | None:
    return None if v is None else (float(v[0]), float(v[1]), float(v[2]))


def through_wire(r: GpsReading | WindReading | ImuReading | WaterSpeedReading) -> Any:
    """A reading as a subscriber reads it back from its contract message (``*_msg`` then ``*_from_msg``),
    computed without building the message: the in-process engine hands the pilot these, so that both
    engines' pilots see the same floats (stamps through integer ns, the attitude through its quaternion,
    SOG/COG from the ENU velocity, sigmas through their variances). A test checks it against the messages."""
    t = quantize_s(r.stamp_s)
    if isinstance(r, GpsReading):
        ve, vn = r.vel_enu_mps
        return _gps_reading(t, float(r.lat_deg), float(r.lon_deg), float(ve), float(vn),
                            float(r.horizontal_sigma_m) ** 2, r.valid)
    if isinstance(r, WindReading):
        vx, vy = r.velocity_flu_mps
        return WindReading.from_velocity_flu(t, float(vx), float(vy))
    if isinstance(r, ImuReading):
        q = quaternion_from_rpy(r.roll_rad, r.pitch_rad, r.yaw_enu_rad)
        roll, pitch, yaw = rpy_from_quaternion(*q)
        return _imu_reading(t, (float(roll), float(pitch), float(yaw)), _floats(r.gyro_flu_radps),
                            _floats(r.accel_flu_mps2), float(r.yaw_sigma_rad) ** 2)
    return _water_reading(t, float(r.speed_mps) if r.valid else math.nan)


def float_array_msg(labels: Sequence[str], values: Sequence[float]) -> Any:
    """A ``std_msgs/Float64MultiArray`` of named values: one ``layout.dim`` per entry, labelled."""
    from std_msgs.msg import Float64MultiArray, MultiArrayDimension

    if len(labels) != len(values):
        raise ValueError(f"float_array_msg: {len(values)} values for {len(labels)} labels")
    m = Float64MultiArray()
    m.layout.dim = [MultiArrayDimension(label=k, size=1, stride=1) for k in labels]
    m.data = [float(v) for v in values]
    return m


def float_array_from_msg(m: Any, labels: Sequence[str], topic: str) -> list[float]:
    """The values of a labelled ``Float64MultiArray``; ``ValueError`` naming ``topic`` when the labels differ."""
    got = [d.label for d in m.layout.dim]
    if got != list(labels) or len(m.data) != len(labels):
        raise ValueError(f"{topic}: entries {got} ({len(m.data)} values); expected {list(labels)}")
    return [float(v) for v in m.data]


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class OdomState:
    """What ``/sim/odom`` carries: the stamp (s), the position in ``map`` (ENU, m), the orientation
    quaternion (x, y, z, w; ENU), the velocity over ground in level ``base_link`` axes (m/s) and the
    angular rates (rad/s: ``twist.angular``)."""

    t_s: float
    east_m: float
    north_m: float
    quaternion: tuple[float, float, float, float]
    u_ground_mps: float
    v_ground_mps: float
    angular_radps: tuple[float, float, float]
    _rpy: tuple[float, float, float] | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def rpy_rad(self) -> tuple[float, float, float]:
        """(roll, pitch, yaw ENU), rad, from the quaternion (computed once: readers ask for it several times)."""
        rpy = self._rpy
        if rpy is None:
            r, p, y = rpy_from_quaternion(*self.quaternion)
            rpy = (float(r), float(p), float(y))
            object.__setattr__(self, "_rpy", rpy)
        return rpy

    @property
    def vel_ground_enu_mps(self) -> tuple[float, float]:
        """The velocity over ground (east, north), m/s."""
        ve, vn = body_to_world_enu(self.u_ground_mps, self.v_ground_mps, self.rpy_rad[2])
        return float(ve), float(vn)


def odom_state(t_s: float, east_m: float, north_m: float, roll_rad: float, yaw_enu_rad: float,
               u_ground_mps: float, v_ground_mps: float, roll_rate_radps: float, yaw_rate_radps: float) -> OdomState:
    """The :class:`OdomState` of a boat (pitch 0), exactly as a reader of its message will see it."""
    q = quaternion_from_rpy(float(roll_rad), 0.0, float(yaw_enu_rad))
    return OdomState(quantize_s(t_s), float(east_m), float(north_m), (float(q[0]), float(q[1]), float(q[2]),
                     float(q[3])), float(u_ground_mps), float(v_ground_mps),
                     (float(roll_rate_radps), 0.0, float(yaw_rate_radps)))


def odom_msg(s: OdomState) -> Any:
    """A ``nav_msgs/Odometry`` (frame ``map``, child ``base_link``) carrying ``s`` (the bytes of
    :func:`sail_msgs_py.wire.odometry_cdr`)."""
    from nav_msgs.msg import Odometry

    from sail_msgs_py import wire

    return _from_cdr(wire.odometry_cdr(s), Odometry)


def odom_state_from_msg(m: Any) -> OdomState:
    """The inverse of :func:`odom_msg` (rclpy and rosbags messages alike)."""
    p, o, tw = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
    return OdomState(stamp_to_s(m.header.stamp), float(p.x), float(p.y), (float(o.x), float(o.y), float(o.z),
                     float(o.w)), float(tw.linear.x), float(tw.linear.y),
                     (float(tw.angular.x), float(tw.angular.y), float(tw.angular.z)))


def accel_msg(t_s: float, ax_mps2: float, ay_mps2: float, frame_id: str = FRAME_BASE_LINK) -> Any:
    """A ``geometry_msgs/AccelStamped``: linear acceleration (m/s^2) in ``frame_id`` (the bytes of
    :func:`sail_msgs_py.wire.accel_stamped_cdr`)."""
    from geometry_msgs.msg import AccelStamped

    from sail_msgs_py import wire

    return _from_cdr(wire.accel_stamped_cdr(t_s, ax_mps2, ay_mps2, frame_id), AccelStamped)


def path_msg(t_s: float, marks_enu_m: Sequence[tuple[float, float]], frame_id: str = FRAME_MAP) -> Any:
    """A ``nav_msgs/Path`` of mission marks (east, north in metres); each pose faces the next mark."""
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path

    m = Path()
    _set_stamp(m.header, t_s, frame_id)
    for i, (e, n) in enumerate(marks_enu_m):
        p = PoseStamped()
        _set_stamp(p.header, t_s, frame_id)
        p.pose.position.x, p.pose.position.y = float(e), float(n)
        nxt = marks_enu_m[i + 1] if i + 1 < len(marks_enu_m) else None
        yaw = math.atan2(nxt[1] - n, nxt[0] - e) if nxt is not None else 0.0
        _, _, qz, qw = quaternion_from_rpy(0.0, 0.0, yaw)
        p.pose.orientation.z, p.pose.orientation.w = qz, qw
        m.poses.append(p)
    return m


def marks_from_path(m: Any) -> list[tuple[float, float]]:
    """Mission marks (east, north in metres) from a ``nav_msgs/Path``."""
    return [(float(p.pose.position.x), float(p.pose.position.y)) for p in m.poses]


def stopped_msg(t_s: float, reason: str, source: str = "sim_node") -> Any:
    """``/sim/stopped``: one ERROR ``DiagnosticStatus`` named ``source`` whose message is ``reason``,
    stamped with the simulated time ``t_s`` at which the simulation stopped."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

    m = DiagnosticArray()
    _set_stamp(m.header, t_s, FRAME_MAP)
    m.status.append(DiagnosticStatus(level=DiagnosticStatus.ERROR, name=source, message=reason,
                                     hardware_id="simulation"))
    return m


def stopped_from_msg(m: Any) -> tuple[float, str]:
    """``/sim/stopped``: (the simulated time the simulation stopped at, s; the reason)."""
    return stamp_to_s(m.header.stamp), "; ".join(str(s.message) for s in m.status)
