"""GPS receiver emulator: WGS-84 fixes with correlated position error, velocity noise, latency, dropouts.

A fix is *stamped* at the instant it is measured (``GpsReading.stamp_s`` = truth time) and becomes
*available* ``latency_s`` later: :meth:`GpsEmulator.sample` returns it on the first call whose truth
time is at or past ``stamp_s + latency_s``. Position error is a first-order Gauss-Markov process per
horizontal axis (stationary 1-sigma ``position_sigma_m``, correlation time ``position_tau_s``; 0 gives
white noise), as real receivers wander rather than jump. Speed and course over ground come from the
true velocity over ground plus white noise of ``velocity_sigma_mps`` per axis (so the course is noisy
at low speed, as on a real receiver). Inside a dropout window no fix is produced (``"silent"``), or a
fix flagged ``valid=False`` with NaN position and velocity is produced (``"invalid"``, like an RMC
sentence with status V). No rclpy import.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any, ClassVar, Literal

import numpy as np

from sail_msgs_py.geo import MODELS, Model, enu_to_latlon
from sail_msgs_py.readings import GpsReading
from sail_msgs_py.validation import Validated, ValidationError, choice, free, param
from sail_sim.sensors.base import EPS_S, SampleClock
from sail_sim.sensors.errors import SensorConfigError
from sail_sim.sensors.noise import NormalStream
from sail_sim.sensors.truth import TruthSample

DROPOUT_MODES = ("silent", "invalid")


@dataclass(frozen=True)
class GpsConfig(Validated):
    """GPS emulation settings (SI). Each field's range is declared once here; the gps_node's ROS
    parameters derive from it (:mod:`sail_sim.nodes.sensor_params`)."""

    error: ClassVar[type[ValidationError]] = SensorConfigError

    rate_hz: float = param(1.0, lo=0.0, hi=50.0, lo_open=True, unit="Hz", doc="fix rate")
    latency_s: float = param(0.0, lo=0.0, hi=10.0, unit="s", doc="delay from measurement to publication")
    position_sigma_m: float = param(2.5, lo=0.0, hi=1000.0, unit="m",
                                    doc="stationary 1-sigma position error per horizontal axis")
    position_tau_s: float = param(60.0, lo=0.0, hi=86400.0, unit="s",
                                  doc="correlation time of the position error (0 = white)")
    velocity_sigma_mps: float = param(0.05, lo=0.0, hi=10.0, unit="m/s", doc="1-sigma noise per velocity component")
    dropouts: tuple[tuple[float, float], ...] = free(
        (), doc="a list of [start_s, end_s] windows (finite, start_s < end_s): fixes measured inside are lost")
    dropout_mode: Literal["silent", "invalid"] = choice("silent", DROPOUT_MODES,
                               doc="what a dropout does: silent (no reading) or invalid (valid=False, NaN values)")
    geo_model: Model = choice("wgs84", MODELS, doc="lat/lon conversion (sail_msgs_py.geo)")

    def check(self) -> None:
        windows = []
        wins: Any = self.dropouts
        if isinstance(wins, str) or not isinstance(wins, list | tuple):
            raise self.fail("dropouts", wins, "a list of [start_s, end_s] windows")
        for i, win in enumerate(wins):
            try:
                start_s, end_s = (float(x) for x in win)
            except (TypeError, ValueError):
                raise self.fail(f"dropouts[{i}]", win, "a [start_s, end_s] pair of numbers") from None
            if not (math.isfinite(start_s) and math.isfinite(end_s)) or end_s <= start_s:
                raise self.fail(f"dropouts[{i}]", win, "a [start_s, end_s] pair with finite start_s < end_s")
            windows.append((start_s, end_s))
        object.__setattr__(self, "dropouts", tuple(sorted(windows)))

    def in_dropout(self, t_s: float) -> bool:
        """True when a fix measured at ``t_s`` is lost."""
        return bool(self.dropouts) and any(a <= t_s < b for a, b in self.dropouts)


class GpsEmulator:
    """A seeded GPS receiver at the mission origin (``origin_lat_deg``, ``origin_lon_deg``)."""

    def __init__(
        self, config: GpsConfig, origin_lat_deg: float, origin_lon_deg: float, rng: np.random.Generator
    ) -> None:
        self.config = config
        self.origin_lat_deg = float(origin_lat_deg)
        self.origin_lon_deg = float(origin_lon_deg)
        self._noise = NormalStream(rng)
        self._clock = SampleClock(config.rate_hz)
        self._pending: deque[GpsReading] = deque()
        self._err_m: tuple[float, float] | None = None
        self._err_t_s = 0.0
        self.fixes_measured = 0
        self.fixes_lost = 0

    def next_event_s(self) -> float:
        """The earliest truth time at which :meth:`sample` may return something, s."""
        nxt = self._clock.next_due_s()
        if self._pending:
            nxt = min(nxt, self._pending[0].stamp_s + self.config.latency_s)
        return nxt

    def _position_error(self, t_s: float) -> tuple[float, float]:
        sigma = self.config.position_sigma_m
        if sigma == 0.0:
            return 0.0, 0.0
        tau = self.config.position_tau_s
        w0, w1 = self._noise.take(2)
        if self._err_m is None or tau == 0.0:
            err = (sigma * w0, sigma * w1)
        else:
            a = math.exp(-max(t_s - self._err_t_s, 0.0) / tau)
            b = sigma * math.sqrt(max(1.0 - a * a, 0.0))
            err = (a * self._err_m[0] + b * w0, a * self._err_m[1] + b * w1)
        self._err_m, self._err_t_s = err, t_s
        return err

    def _measure(self, truth: TruthSample) -> GpsReading | None:
        cfg = self.config
        t = truth.t_s
        self.fixes_measured += 1
        # the error process keeps running through dropouts, as the receiver's does
        de, dn = self._position_error(t)
        if cfg.in_dropout(t):
            self.fixes_lost += 1
            if cfg.dropout_mode == "silent":
                return None
            nan = math.nan
            return GpsReading(t, nan, nan, nan, nan, valid=False, horizontal_sigma_m=cfg.position_sigma_m)
        lat, lon = enu_to_latlon(
            truth.east_m + de, truth.north_m + dn, self.origin_lat_deg, self.origin_lon_deg, cfg.geo_model
        )
        ve, vn = truth.vel_ground_enu_mps
        if cfg.velocity_sigma_mps > 0.0:
            n0, n1 = self._noise.take(2)  # sigma * n as numpy does on the draws
            ve, vn = ve + n0 * cfg.velocity_sigma_mps, vn + n1 * cfg.velocity_sigma_mps
        sog = math.hypot(ve, vn)
        cog = math.atan2(vn, ve) if sog > 0.0 else truth.yaw_enu_rad
        cog = (cog + math.pi) % (2.0 * math.pi) - math.pi
        return GpsReading(t, float(lat), float(lon), sog, cog, valid=True, horizontal_sigma_m=cfg.position_sigma_m)

    def sample(self, truth: TruthSample) -> GpsReading | None:
        """The newest fix that became available by ``truth.t_s``, or None.

        Takes a measurement when one is due. With latency, fixes are released in stamp order;
        if several become available in one call (caller steps coarser than the rate) the newest
        is returned and the older ones are dropped.
        """
        if self._clock.take(truth.t_s):
            reading = self._measure(truth)
            if reading is not None:
                self._pending.append(reading)
        out = None
        ready_s = truth.t_s + EPS_S - self.config.latency_s
        while self._pending and self._pending[0].stamp_s <= ready_s:
            out = self._pending.popleft()
        return out
