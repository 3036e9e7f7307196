"""Driver outputs -> contract topics and ROS messages (message packages imported lazily, via msgconv).

Shared by ``nmea_driver_node`` (publishes them) and ``sailbot nmea replay --record`` (writes them to
a bag without DDS). ``/imu/data`` follows REP-145: angular velocity and linear acceleration are
unknown (``covariance[0] = -1``, from :func:`sail_msgs_py.msgconv.imu_msg`), and a roll or pitch
the instruments do not measure gets the variance :data:`UNMEASURED_ANGLE_VARIANCE_RAD2`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sail_drivers.driver.core import FixOut, ImuOut, Output, VelOut, WaterOut, WindOut
from sail_msgs_py import msgconv, topics

UNMEASURED_ANGLE_VARIANCE_RAD2 = 1.0e6
"""Orientation variance of an angle that no instrument measures (REP-145 has no flag for one axis)."""


@dataclass(frozen=True)
class Frames:
    gps: str = "gps"
    body: str = topics.FRAME_BASE_LINK


def to_messages(out: Output, frames: Frames = Frames()) -> list[tuple[topics.Topic, Any]]:
    """The (topic, message) pairs for one driver output."""
    if isinstance(out, FixOut):
        return [(topics.GPS_FIX, msgconv.gps_fix_msg(out.reading, frames.gps, out.altitude_m))]
    if isinstance(out, VelOut):
        return [(topics.GPS_VEL, msgconv.gps_vel_msg(out.reading, frames.gps))]
    if isinstance(out, WindOut):
        return [(topics.WIND_APPARENT, msgconv.wind_msg(out.reading, frames.body))]
    if isinstance(out, WaterOut):
        return [(topics.SPEED_WATER, msgconv.water_speed_msg(out.reading, frames.body))]
    if isinstance(out, ImuOut):
        m = msgconv.imu_msg(out.reading, frames.body)
        cov = list(m.orientation_covariance)
        if not out.roll_known:
            cov[0] = UNMEASURED_ANGLE_VARIANCE_RAD2
        if not out.pitch_known:
            cov[4] = UNMEASURED_ANGLE_VARIANCE_RAD2
        m.orientation_covariance = cov
        return [(topics.IMU_DATA, m)]
    raise TypeError(f"unknown driver output {out!r}")


PUBLISHED_TOPICS = (topics.GPS_FIX, topics.GPS_VEL, topics.WIND_APPARENT, topics.IMU_DATA, topics.SPEED_WATER)
