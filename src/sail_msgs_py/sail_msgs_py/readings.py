"""Sensor readings as plain domain values, shared by the emulators, the pilot and the drivers.

These are what a pilot sees, whatever produced them: the sensor-emulation cores
(sail_sim), the NMEA codecs and serial links (sail_drivers), or ROS messages
(the nodes). All times are seconds on the clock of the producer (simulation or
wall time); all angles radians; all speeds m/s.

Angle conventions (REP-103):

- ``yaw_enu_rad`` and ``cog_enu_rad``: counter-clockwise from east, in [-pi, pi).
- ``awa_rad`` (apparent wind angle): the direction the wind comes FROM, in the
  body frame FLU, counter-clockwise from the bow, in [-pi, pi). Positive means
  the wind comes over the port side; 0 is head to wind; +-pi is dead astern.
  (NMEA MWV uses clockwise degrees from the bow: ``mwv_deg = (-deg(awa)) mod 360``.)

No rclpy import.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from typing import Generic, TypeVar

from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.frames import wrap_pi


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class GpsReading:
    """A GPS fix: WGS-84 position and velocity over ground."""

    stamp_s: float
    lat_deg: float
    lon_deg: float
    sog_mps: float
    """Speed over ground, m/s."""
    cog_enu_rad: float
    """Course over ground, ENU yaw convention (CCW from east), rad."""
    valid: bool = True
    horizontal_sigma_m: float = 2.5
    """1-sigma horizontal position error, m (for NavSatFix covariance)."""

    @property
    def vel_enu_mps(self) -> tuple[float, float]:
        """Velocity over ground (east, north), m/s."""
        return self.sog_mps * math.cos(self.cog_enu_rad), self.sog_mps * math.sin(self.cog_enu_rad)


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class WindReading:
    """Apparent wind as a masthead vane measures it (see the module docstring for the angle)."""

    stamp_s: float
    awa_rad: float
    aws_mps: float

    @property
    def velocity_flu_mps(self) -> tuple[float, float]:
        """The apparent air velocity (where the air goes) in FLU body axes, m/s."""
        return -self.aws_mps * math.cos(self.awa_rad), -self.aws_mps * math.sin(self.awa_rad)

    @classmethod
    def from_velocity_flu(cls, stamp_s: float, vx_mps: float, vy_mps: float) -> WindReading:
        """From the apparent air velocity (where the air goes) in FLU body axes, m/s."""
        return cls(stamp_s, wrap_pi(math.atan2(-vy_mps, -vx_mps)), math.hypot(vx_mps, vy_mps))


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class ImuReading:
    """Attitude (a compass such as the HMC6343, or an IMU) and, when known, rates and accelerations.

    ``roll_rad`` and ``pitch_rad`` follow REP-103 (roll positive = starboard side down in FLU,
    i.e. a right-handed rotation about x forward). Unknown vectors are None.
    """

    stamp_s: float
    yaw_enu_rad: float
    pitch_rad: float = 0.0
    roll_rad: float = 0.0
    gyro_flu_radps: tuple[float, float, float] | None = None
    accel_flu_mps2: tuple[float, float, float] | None = None
    yaw_sigma_rad: float = math.radians(2.0)


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class WaterSpeedReading:
    """Speed through the water from a paddle wheel or log (forward, body x), m/s."""

    stamp_s: float
    speed_mps: float
    valid: bool = True


R = TypeVar("R")


class ReadOnce(Generic[R]):
    """One sensor's slot in a pilot's sensor port: the *read-once* contract of ``SensorPort``.

    :meth:`put` stores the newest reading (a newer one replaces an unread older one); :meth:`take`
    returns it once and then None until the next :meth:`put`. Thread-safe (the virtual MCU fills its
    slots from serial reader threads). The in-process engine, the ROS nodes' inbox and the MCU's
    serial ports all use it, so the three hosts read the same values from the same message stream.
    """

    __slots__ = ("_lock", "_value")

    def __init__(self) -> None:
        self._value: R | None = None
        self._lock = threading.Lock()

    def put(self, reading: R) -> None:
        with self._lock:
            self._value = reading

    def take(self) -> R | None:
        with self._lock:
            r, self._value = self._value, None
        return r

    def peek(self) -> R | None:
        """The unread reading, left in place (for status reports, never for the pilot)."""
        return self._value
