"""Frame conventions of sailbot (REP-103), angle helpers and unit conversions.

World frame ``map`` is ENU (x east, y north, z up); body frame ``base_link`` is
FLU (x forward, y left, z up). Yaw is counter-clockwise from east, in radians.
Compass headings are degrees clockwise from north, in [0, 360).

Wind and current are velocity vectors (where the air or water goes). The
meteorological "wind from D degrees" exists only at the user-facing edge and is
converted here.

Every function accepts Python floats or numpy arrays (element-wise) and never
imports rclpy.
"""

from __future__ import annotations

import math
from typing import TypeVar, cast

import numpy as np

Num = TypeVar("Num", float, np.ndarray)

KNOT_MPS = 1852.0 / 3600.0
"""One international knot in m/s (exact)."""

TWO_PI = 2.0 * math.pi


def wrap_pi(a: Num) -> Num:
    """Wrap an angle in radians into [-pi, pi)."""
    if type(a) is float or type(a) is int:  # the pilot's hot path: plain floats, no numpy round trip
        return (a + math.pi) % TWO_PI - math.pi
    w = (np.asarray(a, dtype=float) + math.pi) % TWO_PI - math.pi
    return cast(Num, float(w) if np.ndim(w) == 0 else w)


def wrap_2pi(a: Num) -> Num:
    """Wrap an angle in radians into [0, 2 pi)."""
    w = np.asarray(a, dtype=float) % TWO_PI
    return cast(Num, float(w) if np.ndim(w) == 0 else w)


def wrap_360(deg: Num) -> Num:
    """Wrap an angle in degrees into [0, 360)."""
    w = np.asarray(deg, dtype=float) % 360.0
    return cast(Num, float(w) if np.ndim(w) == 0 else w)


def _out(x: np.ndarray) -> float | np.ndarray:
    return float(x) if np.ndim(x) == 0 else x


def enu_to_ned(x: Num, y: Num, z: Num) -> tuple[Num, Num, Num]:
    """Convert a vector from ENU (east, north, up) to NED (north, east, down)."""
    return y, x, -z


def ned_to_enu(n: Num, e: Num, d: Num) -> tuple[Num, Num, Num]:
    """Convert a vector from NED (north, east, down) to ENU (east, north, up)."""
    return e, n, -d


def flu_to_frd(x: Num, y: Num, z: Num) -> tuple[Num, Num, Num]:
    """Convert a body vector from FLU (REP-103 base_link) to FRD (Fossen/SNAME body)."""
    return x, -y, -z


def frd_to_flu(x: Num, y: Num, z: Num) -> tuple[Num, Num, Num]:
    """Convert a body vector from FRD (Fossen/SNAME body) to FLU (REP-103 base_link)."""
    return x, -y, -z


def yaw_enu_to_yaw_ned(yaw_enu_rad: Num) -> Num:
    """ENU yaw (CCW from east, rad) to NED yaw psi (CW from north, rad), wrapped to [-pi, pi)."""
    return wrap_pi(math.pi / 2.0 - np.asarray(yaw_enu_rad, dtype=float))  # type: ignore[return-value]


def yaw_ned_to_yaw_enu(yaw_ned_rad: Num) -> Num:
    """NED yaw psi (CW from north, rad) to ENU yaw (CCW from east, rad), wrapped to [-pi, pi)."""
    return wrap_pi(math.pi / 2.0 - np.asarray(yaw_ned_rad, dtype=float))  # type: ignore[return-value]


def yaw_enu_to_heading_deg(yaw_enu_rad: Num) -> Num:
    """ENU yaw (rad, CCW from east) to compass heading (deg, CW from north) in [0, 360)."""
    return wrap_360(cast(Num, 90.0 - np.degrees(np.asarray(yaw_enu_rad, dtype=float))))


def heading_deg_to_yaw_enu(heading_deg: Num) -> Num:
    """Compass heading (deg, CW from north) to ENU yaw (rad, CCW from east) in [-pi, pi)."""
    return wrap_pi(np.radians(90.0 - np.asarray(heading_deg, dtype=float)))  # type: ignore[return-value]


def wind_from_deg_to_enu(from_deg: Num, speed_mps: Num) -> tuple[Num, Num]:
    """Meteorological wind (from direction, deg CW from north; speed m/s) to ENU velocity.

    Returns ``(ve_mps, vn_mps)``, the velocity the air moves with. A wind from
    the north (0 deg) blows towards the south: ``(0, -speed)``.
    """
    a = np.radians(np.asarray(from_deg, dtype=float))
    s = np.asarray(speed_mps, dtype=float)
    return _out(-s * np.sin(a)), _out(-s * np.cos(a))  # type: ignore[return-value]


def enu_to_wind_from_deg(ve_mps: Num, vn_mps: Num) -> tuple[Num, Num]:
    """ENU air velocity (m/s) to meteorological wind ``(from_deg in [0, 360), speed_mps)``.

    A calm (zero vector) gives from_deg 0.
    """
    ve = np.asarray(ve_mps, dtype=float)
    vn = np.asarray(vn_mps, dtype=float)
    speed = np.hypot(ve, vn)
    from_deg = wrap_360(np.degrees(np.arctan2(-ve, -vn)))
    return _out(np.asarray(from_deg)), _out(speed)  # type: ignore[return-value]


def quaternion_from_rpy(roll: Num, pitch: Num, yaw: Num) -> tuple[Num, Num, Num, Num]:
    """Quaternion ``(x, y, z, w)`` from roll, pitch, yaw (rad), REP-103 fixed-axis XYZ.

    The rotation is R = Rz(yaw) Ry(pitch) Rx(roll), as tf2's ``setRPY``.
    """
    if isinstance(roll, float) and isinstance(pitch, float) and isinstance(yaw, float):  # scalars: math, same bits
        r, p, y = roll / 2.0, pitch / 2.0, yaw / 2.0
        cr, sr = math.cos(r), math.sin(r)
        cp, sp = math.cos(p), math.sin(p)
        cy, sy = math.cos(y), math.sin(y)
        return (float(sr * cp * cy - cr * sp * sy), float(cr * sp * cy + sr * cp * sy),
                float(cr * cp * sy - sr * sp * cy), float(cr * cp * cy + sr * sp * sy))
    r = np.asarray(roll, dtype=float) / 2.0
    p = np.asarray(pitch, dtype=float) / 2.0
    y = np.asarray(yaw, dtype=float) / 2.0
    cr, sr = np.cos(r), np.sin(r)
    cp, sp = np.cos(p), np.sin(p)
    cy, sy = np.cos(y), np.sin(y)
    qx = sr * cp * cy - cr * sp * sy
    qy = cr * sp * cy + sr * cp * sy
    qz = cr * cp * sy - sr * sp * cy
    qw = cr * cp * cy + sr * sp * sy
    return _out(qx), _out(qy), _out(qz), _out(qw)  # type: ignore[return-value]


def rpy_from_quaternion(x: Num, y: Num, z: Num, w: Num) -> tuple[Num, Num, Num]:
    """Roll, pitch, yaw (rad) from a quaternion ``(x, y, z, w)``; inverse of :func:`quaternion_from_rpy`.

    The quaternion need not be normalised. Pitch is clamped to [-pi/2, pi/2].
    """
    if isinstance(x, float) and isinstance(y, float) and isinstance(z, float) and isinstance(w, float):
        return _rpy_scalar(float(x), float(y), float(z), float(w))
    qx, qy, qz, qw = (np.asarray(v, dtype=float) for v in (x, y, z, w))
    n = np.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
    roll = np.arctan2(2.0 * (qw * qx + qy * qz), 1.0 - 2.0 * (qx * qx + qy * qy))
    pitch = np.arcsin(np.clip(2.0 * (qw * qy - qz * qx), -1.0, 1.0))
    yaw = np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    return _out(roll), _out(pitch), _out(yaw)  # type: ignore[return-value]


def _rpy_scalar(qx: float, qy: float, qz: float, qw: float) -> tuple[float, float, float]:
    """:func:`rpy_from_quaternion` of Python floats with :mod:`math` (the same IEEE operations, ~10x cheaper)."""
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
    roll = math.atan2(2.0 * (qw * qx + qy * qz), 1.0 - 2.0 * (qx * qx + qy * qy))
    sp = 2.0 * (qw * qy - qz * qx)
    pitch = math.asin(-1.0 if sp < -1.0 else 1.0 if sp > 1.0 else sp) if sp == sp else math.nan
    yaw = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    return roll, pitch, yaw


def knots_to_mps(kn: Num) -> Num:
    """Knots to metres per second."""
    return kn * KNOT_MPS


def mps_to_knots(mps: Num) -> Num:
    """Metres per second to knots."""
    return mps / KNOT_MPS


def body_to_world_enu(u_fwd: Num, v_left: Num, yaw_enu_rad: Num) -> tuple[Num, Num]:
    """Rotate a planar FLU body vector into ENU by the yaw (rad): returns (east, north)."""
    if isinstance(u_fwd, float) and isinstance(v_left, float) and isinstance(yaw_enu_rad, float):  # math, same bits
        cf, sf = math.cos(yaw_enu_rad), math.sin(yaw_enu_rad)
        return float(cf * u_fwd - sf * v_left), float(sf * u_fwd + cf * v_left)
    c, s = np.cos(yaw_enu_rad), np.sin(yaw_enu_rad)
    return _out(c * u_fwd - s * v_left), _out(s * u_fwd + c * v_left)  # type: ignore[return-value]


def world_enu_to_body(east: Num, north: Num, yaw_enu_rad: Num) -> tuple[Num, Num]:
    """Rotate a planar ENU vector into FLU body axes by the yaw (rad): returns (forward, left)."""
    if isinstance(east, float) and isinstance(north, float) and isinstance(yaw_enu_rad, float):  # math, same bits
        cf, sf = math.cos(yaw_enu_rad), math.sin(yaw_enu_rad)
        return float(cf * east + sf * north), float(-sf * east + cf * north)
    c, s = np.cos(yaw_enu_rad), np.sin(yaw_enu_rad)
    return _out(c * east + s * north), _out(-s * east + c * north)  # type: ignore[return-value]
