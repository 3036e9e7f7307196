"""Masthead wind vane and anemometer emulator: apparent wind in the (heeled) body frame.

The vane sits at ``(masthead_x_m, 0, masthead_z_m)`` from the centre of mass, in FLU body axes.
The air velocity relative to the vane is

    v_rel = R_level->body (W_true - V_cm_over_ground) - omega x r_mast

with the true wind W and the boat's velocity over ground in level axes (after the yaw rotation),
omega = (p, q, r) the body angular velocity (:meth:`TruthSample.body_rates_flu`: the yaw-rate term
r x_mast, the rolling term -p z_mast and, heeled, the yaw rate swinging the tilted mast fore and aft
are what a masthead sensor adds to the classic "true minus boat velocity" triangle), and R the
roll/pitch rotation (heel tilts the vane, whose plane then sees ``cos(heel)`` of the cross flow). The vane
reports the horizontal (x, y) body components as ``WindReading`` (AWA counter-clockwise from the bow,
where the wind comes FROM; AWS m/s), with white noise on the angle and the speed and a fixed mounting
offset. No rclpy import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from sail_msgs_py.readings import WindReading
from sail_msgs_py.validation import Validated, ValidationError, flag, param
from sail_sim.sensors.base import SampleClock
from sail_sim.sensors.errors import SensorConfigError
from sail_sim.sensors.noise import NormalStream
from sail_sim.sensors.truth import TruthSample


@dataclass(frozen=True)
class WindVaneConfig(Validated):
    """Wind vane emulation settings (SI); the wind_vane_node's ROS parameters derive from these fields."""

    error: ClassVar[type[ValidationError]] = SensorConfigError

    rate_hz: float = param(1.0, lo=0.0, hi=50.0, lo_open=True, unit="Hz", doc="output rate")
    angle_sigma_rad: float = param(math.radians(3.0), lo=0.0, hi=math.pi / 4, unit="rad",
                                   doc="1-sigma noise on the apparent wind angle")
    speed_sigma_mps: float = param(0.1, lo=0.0, hi=5.0, unit="m/s", doc="1-sigma noise on the apparent wind speed")
    speed_sigma_frac: float = param(0.0, lo=0.0, hi=0.5,
                                    doc="extra 1-sigma noise proportional to the speed (0.02 = 2 %)")
    angle_offset_rad: float = param(0.0, lo=-math.pi / 4, hi=math.pi / 4, unit="rad",
                                    doc="mounting misalignment added to the angle")
    masthead_x_m: float = param(0.0, lo=-30.0, hi=30.0, unit="m", doc="vane position forward of the centre of mass")
    masthead_z_m: float = param(0.0, lo=0.0, hi=60.0, unit="m", doc="vane height above the centre of mass")
    heel: bool = flag(True, doc="tilt the vane with roll and pitch")


def apparent_wind_flu(truth: TruthSample, masthead_x_m: float, masthead_z_m: float,
                      heel: bool = True) -> tuple[float, float, float]:
    """Noise-free air velocity relative to the masthead in body FLU axes (where the air goes), m/s.

    Returns ``(vx, vy, vz)``; see the module docstring for the formula.
    """
    ve, vn = truth.vel_ground_enu_mps
    we, wn = truth.true_wind_enu_mps
    ae, an = we - ve, wn - vn
    c, s = math.cos(truth.yaw_enu_rad), math.sin(truth.yaw_enu_rad)
    lx, ly, lz = c * ae + s * an, -s * ae + c * an, 0.0
    if heel and (truth.roll_rad or truth.pitch_rad):
        cp, sp = math.cos(truth.pitch_rad), math.sin(truth.pitch_rad)
        lx, lz = cp * lx - sp * lz, sp * lx + cp * lz  # Ry(pitch)^T
        cr, sr = math.cos(truth.roll_rad), math.sin(truth.roll_rad)
        ly, lz = cr * ly + sr * lz, -sr * ly + cr * lz  # Rx(roll)^T
    p, q, r = truth.body_rates_flu() if heel else (truth.roll_rate_radps, 0.0, truth.yaw_rate_radps)
    # masthead velocity from rotation: omega x (x_m, 0, z_m), omega in body axes
    mx, my, mz = q * masthead_z_m, r * masthead_x_m - p * masthead_z_m, -q * masthead_x_m
    return lx - mx, ly - my, lz - mz


class WindVaneEmulator:
    """A seeded masthead wind vane and anemometer."""

    def __init__(self, config: WindVaneConfig, rng: np.random.Generator) -> None:
        self.config = config
        self._noise = NormalStream(rng)
        self._clock = SampleClock(config.rate_hz)

    def next_event_s(self) -> float:
        """The truth time of the next reading, s."""
        return self._clock.next_due_s()

    def sample(self, truth: TruthSample) -> WindReading | None:
        """A new apparent-wind reading when one is due at ``truth.t_s``, else None."""
        if not self._clock.take(truth.t_s):
            return None
        cfg = self.config
        vx, vy, _ = apparent_wind_flu(truth, cfg.masthead_x_m, cfg.masthead_z_m, cfg.heel)
        clean = WindReading.from_velocity_flu(truth.t_s, vx, vy)
        n0, n1 = self._noise.take(2)
        awa = clean.awa_rad + cfg.angle_offset_rad + cfg.angle_sigma_rad * n0
        sigma_v = math.hypot(cfg.speed_sigma_mps, cfg.speed_sigma_frac * clean.aws_mps)
        aws = max(0.0, clean.aws_mps + sigma_v * n1)
        return WindReading(truth.t_s, (awa + math.pi) % (2.0 * math.pi) - math.pi, aws)
