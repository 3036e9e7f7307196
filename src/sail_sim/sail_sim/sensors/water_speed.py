"""Paddle-wheel log emulator: speed through the water along the keel, with stall at low speed.

The wheel measures the forward component of the velocity through the water (body x, level FLU),
times a calibration ``scale_factor``, plus white noise. Below ``stall_speed_mps`` friction stops the
wheel and it reads exactly 0; once stalled it starts turning again only above
``restart_speed_mps`` (hysteresis; defaults to the stall speed). Most wheels cannot tell ahead from
astern: unless ``signed``, the reading is the magnitude. No rclpy import.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sail_msgs_py.readings import WaterSpeedReading
from sail_sim.sensors.base import SampleClock, check_positive, check_range
from sail_sim.sensors.errors import SensorConfigError
from sail_sim.sensors.truth import TruthSample


@dataclass(frozen=True)
class WaterSpeedConfig:
    """Paddle-wheel emulation settings (SI)."""

    rate_hz: float = 1.0
    """Output rate, Hz, in (0, 50]."""
    speed_sigma_mps: float = 0.02
    """1-sigma white noise while the wheel turns, m/s, in [0, 2]."""
    scale_factor: float = 1.0
    """Calibration factor (1.05 reads 5 % high), in [0.5, 1.5]."""
    stall_speed_mps: float = 0.25
    """Below this speed through the water the wheel stops and reads 0, m/s, in [0, 2]."""
    restart_speed_mps: float | None = None
    """A stalled wheel restarts above this speed, m/s, in [stall_speed_mps, 3]; None = stall speed."""
    signed: bool = False
    """Report astern motion as negative (a wheel with a direction sensor)."""

    def __post_init__(self) -> None:
        w = "water_speed"
        check_positive(w, "rate_hz", self.rate_hz, 50.0, "Hz")
        check_range(w, "speed_sigma_mps", self.speed_sigma_mps, 0.0, 2.0, "m/s")
        check_range(w, "scale_factor", self.scale_factor, 0.5, 1.5)
        check_range(w, "stall_speed_mps", self.stall_speed_mps, 0.0, 2.0, "m/s")
        if self.restart_speed_mps is not None:
            check_range(w, "restart_speed_mps", self.restart_speed_mps, 0.0, 3.0, "m/s")
            if self.restart_speed_mps < self.stall_speed_mps:
                raise SensorConfigError(
                    f"water_speed.restart_speed_mps: {self.restart_speed_mps!r} m/s is below stall_speed_mps "
                    f"{self.stall_speed_mps!r}; allowed: [stall_speed_mps, 3] m/s"
                )

    @property
    def restart_mps(self) -> float:
        return self.stall_speed_mps if self.restart_speed_mps is None else self.restart_speed_mps


class WaterSpeedEmulator:
    """A seeded paddle wheel."""

    def __init__(self, config: WaterSpeedConfig, rng: np.random.Generator) -> None:
        self.config = config
        self._rng = rng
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
        noise = float(self._rng.standard_normal())  # drawn every sample: the stream does not depend on speed
        if self.stalled:
            return WaterSpeedReading(truth.t_s, 0.0, valid=True)
        value = max(0.0, cfg.scale_factor * speed + cfg.speed_sigma_mps * noise)
        if cfg.signed and u < 0.0:
            value = -value
        return WaterSpeedReading(truth.t_s, value, valid=True)
