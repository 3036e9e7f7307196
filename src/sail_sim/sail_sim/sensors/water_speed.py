"""Paddle-wheel log emulator: speed through the water along the keel, with stall at low speed.

The wheel measures the forward component of the velocity through the water (body x, level FLU),
times a calibration ``scale_factor``, plus white noise. Below ``stall_speed_mps`` friction stops the
wheel and it reads exactly 0; once stalled it starts turning again only above
``restart_speed_mps`` (hysteresis; defaults to the stall speed). Most wheels cannot tell ahead from
astern: unless ``signed``, the reading is the magnitude. No rclpy import.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from sail_msgs_py.readings import WaterSpeedReading
from sail_msgs_py.validation import Validated, ValidationError, flag, param
from sail_sim.sensors.base import SampleClock
from sail_sim.sensors.errors import SensorConfigError
from sail_sim.sensors.noise import NormalStream
from sail_sim.sensors.truth import TruthSample


@dataclass(frozen=True)
class WaterSpeedConfig(Validated):
    """Paddle-wheel emulation settings (SI); the water_speed_node's ROS parameters derive from these fields."""

    error: ClassVar[type[ValidationError]] = SensorConfigError

    rate_hz: float = param(1.0, lo=0.0, hi=50.0, lo_open=True, unit="Hz", doc="output rate")
    speed_sigma_mps: float = param(0.02, lo=0.0, hi=2.0, unit="m/s", doc="1-sigma noise while the wheel turns")
    scale_factor: float = param(1.0, lo=0.5, hi=1.5, doc="calibration factor (1.05 reads 5 % high)")
    stall_speed_mps: float = param(0.25, lo=0.0, hi=2.0, unit="m/s",
                                   doc="below this speed the wheel stops and reads 0")
    restart_speed_mps: float | None = param(None, lo=0.0, hi=3.0, unit="m/s", optional=True,
                                            doc="a stalled wheel restarts above this speed (at least the stall "
                                                "speed); not set = the stall speed")
    signed: bool = flag(False, doc="report astern motion as negative")

    def check(self) -> None:
        if self.restart_speed_mps is not None and self.restart_speed_mps < self.stall_speed_mps:
            raise self.fail("restart_speed_mps", self.restart_speed_mps,
                            f"a number in [stall_speed_mps = {self.stall_speed_mps:g}, 3] m/s")

    @property
    def restart_mps(self) -> float:
        return self.stall_speed_mps if self.restart_speed_mps is None else self.restart_speed_mps


class WaterSpeedEmulator:
    """A seeded paddle wheel."""

    def __init__(self, config: WaterSpeedConfig, rng: np.random.Generator) -> None:
        self.config = config
        self._noise = NormalStream(rng)
        self._clock = SampleClock(config.rate_hz)
        self.stalled = True

    def next_event_s(self) -> float:
        """The truth time of the next reading, s."""
        return self._clock.next_due_s()

    def sample(self, truth: TruthSample) -> WaterSpeedReading | None:
        """A new reading when one is due at ``truth.t_s``, else None."""
        if not self._clock.take(truth.t_s):
            return None
        cfg = self.config
        u = truth.u_water_mps
        speed = abs(u)
        threshold = cfg.restart_mps if self.stalled else cfg.stall_speed_mps
        self.stalled = speed < threshold
        noise = self._noise.one()  # drawn every sample: the stream does not depend on speed
        if self.stalled:
            return WaterSpeedReading(truth.t_s, 0.0, valid=True)
        value = max(0.0, cfg.scale_factor * speed + cfg.speed_sigma_mps * noise)
        if cfg.signed and u < 0.0:
            value = -value
        return WaterSpeedReading(truth.t_s, value, valid=True)
