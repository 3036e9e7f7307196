"""IMU / compass emulator (an HMC6343-class tilt-compensated compass with rate gyro and accelerometer).

- Heading: true ENU yaw + a bias (fixed ``heading_bias_rad`` plus an optional random walk of
  ``heading_bias_walk_radps`` per sqrt(s), as soft-iron drift) + white noise ``heading_sigma_rad``.
- Roll and pitch: truth + white noise ``attitude_sigma_rad``.
- Gyro: body angular velocity (p, q, r) (:meth:`TruthSample.body_rates_flu`) + a fixed bias + white
  noise, rad/s, FLU.
- Accelerometer: the specific force f = R_level->body (a + g z_up), m/s^2, FLU, + white noise.
  At rest and level it reads (0, 0, +g).

Returns :class:`sail_msgs_py.readings.ImuReading`. No rclpy import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from sail_msgs_py.readings import ImuReading
from sail_msgs_py.validation import Validated, ValidationError, param, vector
from sail_sim.sensors.base import SampleClock
from sail_sim.sensors.errors import SensorConfigError
from sail_sim.sensors.noise import NormalStream
from sail_sim.sensors.truth import TruthSample

STANDARD_GRAVITY_MPS2 = 9.80665
"""Standard gravity, m/s^2."""


@dataclass(frozen=True)
class ImuConfig(Validated):
    """IMU/compass emulation settings (SI); the imu_node's ROS parameters derive from these fields."""

    error: ClassVar[type[ValidationError]] = SensorConfigError

    rate_hz: float = param(10.0, lo=0.0, hi=400.0, lo_open=True, unit="Hz", doc="output rate")
    heading_sigma_rad: float = param(math.radians(1.0), lo=0.0, hi=math.pi / 4, unit="rad", doc="1-sigma heading noise")
    heading_bias_rad: float = param(0.0, lo=-math.pi / 2, hi=math.pi / 2, unit="rad",
                                    doc="fixed heading bias (deviation)")
    heading_bias_walk_radps: float = param(0.0, lo=0.0, hi=0.1, unit="rad/sqrt(s)",
                                           doc="random-walk intensity of the heading bias")
    attitude_sigma_rad: float = param(math.radians(0.5), lo=0.0, hi=math.pi / 8, unit="rad",
                                      doc="1-sigma noise on roll and pitch")
    gyro_sigma_radps: float = param(0.005, lo=0.0, hi=1.0, unit="rad/s", doc="1-sigma gyro noise per axis")
    gyro_bias_flu_radps: tuple[float, float, float] = vector((0.0, 0.0, 0.0), lo=-0.5, hi=0.5, unit="rad/s",
                                                             doc="fixed gyro bias x, y, z")
    accel_sigma_mps2: float = param(0.05, lo=0.0, hi=5.0, unit="m/s^2", doc="1-sigma accelerometer noise per axis")
    gravity_mps2: float = param(STANDARD_GRAVITY_MPS2, lo=9.7, hi=9.9, unit="m/s^2", doc="gravity")


def specific_force_flu(truth: TruthSample, gravity_mps2: float = STANDARD_GRAVITY_MPS2) -> tuple[float, float, float]:
    """Noise-free accelerometer reading (x, y, z) in the heeled body frame FLU, m/s^2."""
    ax, ay, az = truth.accel_flu_mps2
    fx, fy, fz = ax, ay, az + gravity_mps2
    cp, sp = math.cos(truth.pitch_rad), math.sin(truth.pitch_rad)
    fx, fz = cp * fx - sp * fz, sp * fx + cp * fz  # Ry(pitch)^T
    cr, sr = math.cos(truth.roll_rad), math.sin(truth.roll_rad)
    fy, fz = cr * fy + sr * fz, -sr * fy + cr * fz  # Rx(roll)^T
    return fx, fy, fz


class ImuEmulator:
    """A seeded IMU/compass."""

    def __init__(self, config: ImuConfig, rng: np.random.Generator) -> None:
        self.config = config
        self._noise = NormalStream(rng)
        self._clock = SampleClock(config.rate_hz)
        self._bias_walk_rad = 0.0
        self._last_t_s: float | None = None

    @property
    def heading_bias_rad(self) -> float:
        """The current total heading bias (fixed plus random walk), rad."""
        return self.config.heading_bias_rad + self._bias_walk_rad

    def next_event_s(self) -> float:
        """The truth time of the next reading, s."""
        return self._clock.next_due_s()

    def sample(self, truth: TruthSample) -> ImuReading | None:
        """A new reading when one is due at ``truth.t_s``, else None."""
        if not self._clock.take(truth.t_s):
            return None
        cfg = self.config
        n = self._noise.take(10)
        if cfg.heading_bias_walk_radps > 0.0 and self._last_t_s is not None:
            dt = max(truth.t_s - self._last_t_s, 0.0)
            self._bias_walk_rad += cfg.heading_bias_walk_radps * math.sqrt(dt) * n[9]
        self._last_t_s = truth.t_s
        yaw = truth.yaw_enu_rad + self.heading_bias_rad + cfg.heading_sigma_rad * n[0]
        yaw = (yaw + math.pi) % (2.0 * math.pi) - math.pi
        roll = truth.roll_rad + cfg.attitude_sigma_rad * n[1]
        pitch = truth.pitch_rad + cfg.attitude_sigma_rad * n[2]
        bx, by, bz = cfg.gyro_bias_flu_radps
        gs = cfg.gyro_sigma_radps
        wp, wq, wr = truth.body_rates_flu()
        gyro = (wp + bx + gs * n[3], wq + by + gs * n[4], wr + bz + gs * n[5])
        fx, fy, fz = specific_force_flu(truth, cfg.gravity_mps2)
        a_s = cfg.accel_sigma_mps2
        accel = (fx + a_s * n[6], fy + a_s * n[7], fz + a_s * n[8])
        return ImuReading(
            truth.t_s, yaw, pitch_rad=pitch, roll_rad=roll, gyro_flu_radps=gyro, accel_flu_mps2=accel,
            yaw_sigma_rad=max(cfg.heading_sigma_rad, 1e-6),
        )
