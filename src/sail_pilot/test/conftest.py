"""A toy kinematic boat for the pilot's closed-loop tests (not the physics core: just enough to sail).

Speed relaxes (5 s) towards the toy polar's speed at the true wind angle, is
zero inside 30 deg of the wind and falls when the sheet is eased far past the
best trim (half the wind angle), so tacks cost speed and a boat can stall head to
wind. Yaw rate relaxes (1 s) towards ``K * speed * rudder`` (positive rudder
turns to port). Sensors and actuators implement the pilot's ports.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from sail_msgs_py.frames import world_enu_to_body, wrap_pi
from sail_msgs_py.geo import enu_to_latlon
from sail_msgs_py.readings import GpsReading, ImuReading, WindReading
from sail_pilot.config import PilotConfig
from sail_pilot.pilot import Pilot
from sail_pilot.polar import Polar
from sail_pilot.waypoints import Mark, Origin

TWA_DEG = [0, 30, 40, 60, 90, 120, 150, 180]
SHAPE = [0.0, 0.0, 0.55, 0.8, 1.0, 0.95, 0.75, 0.6]


def toy_polar() -> Polar:
    tws = [1.0, 5.0, 10.0]
    speed = [[None if s == 0 else 0.5 * w * s for s in SHAPE] for w in tws]
    sheet = [[None if s == 0 else math.radians(a) / 2 for a, s in zip(TWA_DEG, SHAPE, strict=True)] for _ in tws]
    return Polar(tws, np.radians(TWA_DEG), speed, sheet_rad=sheet, boat="toy")


@dataclass
class ToyBoat:
    """State in ENU metres/radians; ``wind_from_rad`` is where the wind comes from (ENU yaw)."""

    origin: Origin
    wind_from_rad: float
    tws_mps: float
    east_m: float = 0.0
    north_m: float = 0.0
    yaw_rad: float = 0.0
    speed_mps: float = 0.0
    yaw_rate_radps: float = 0.0
    t_s: float = 0.0
    rudder_rad: float = 0.0
    sheet_rad: float = 0.0
    k_turn: float = 0.5
    seed: int = 0
    noise: bool = False
    gust_sigma_rad: float = 0.0
    track: list = field(default_factory=list)

    def __post_init__(self) -> None:
        self.rng = np.random.default_rng(self.seed)
        self.shift_rad = 0.0

    # physics
    def wind(self) -> tuple[float, float, float]:
        d = self.wind_from_rad + self.shift_rad
        return d, -self.tws_mps * math.cos(d), -self.tws_mps * math.sin(d)

    def step(self, dt: float) -> None:
        if self.gust_sigma_rad:  # a slow random walk of the direction (a gusty, shifty wind)
            self.shift_rad += -0.01 * self.shift_rad * dt + self.gust_sigma_rad * math.sqrt(dt) * self.rng.normal()
        d, _, _ = self.wind()
        twa = abs(wrap_pi(d - self.yaw_rad))
        target = 0.5 * self.tws_mps * float(np.interp(math.degrees(twa), TWA_DEG, SHAPE))
        # a sheet eased well past the best trim (half the wind angle) luffs the sail: less drive
        target *= max(0.0, 1.0 - max(0.0, self.sheet_rad - twa / 2.0 - 0.2) / 0.5)
        self.speed_mps += (target - self.speed_mps) * dt / 5.0
        r_target = self.k_turn * max(self.speed_mps, 0.2) * self.rudder_rad
        self.yaw_rate_radps += (r_target - self.yaw_rate_radps) * dt / 1.0
        self.yaw_rad = wrap_pi(self.yaw_rad + self.yaw_rate_radps * dt)
        self.east_m += self.speed_mps * math.cos(self.yaw_rad) * dt
        self.north_m += self.speed_mps * math.sin(self.yaw_rad) * dt
        self.t_s += dt

    # SensorPort
    def read_gps(self) -> GpsReading:
        e, n = self.east_m, self.north_m
        if self.noise:
            e, n = e + self.rng.normal(0, 2.0), n + self.rng.normal(0, 2.0)
        lat, lon = enu_to_latlon(e, n, self.origin.lat_deg, self.origin.lon_deg)
        return GpsReading(self.t_s, float(lat), float(lon), self.speed_mps, self.yaw_rad)

    def read_wind(self) -> WindReading:
        _, we, wn = self.wind()
        ae = we - self.speed_mps * math.cos(self.yaw_rad)
        an = wn - self.speed_mps * math.sin(self.yaw_rad)
        bx, by = world_enu_to_body(ae, an, self.yaw_rad)
        w = WindReading.from_velocity_flu(self.t_s, float(bx), float(by))
        if self.noise:
            w = WindReading(w.stamp_s, wrap_pi(w.awa_rad + self.rng.normal(0, math.radians(5))), w.aws_mps)
        return w

    def read_compass(self) -> ImuReading:
        yaw = self.yaw_rad + (self.rng.normal(0, math.radians(2)) if self.noise else 0.0)
        return ImuReading(self.t_s, wrap_pi(yaw))

    # ActuatorPort
    def set_rudder(self, rudder_rad: float) -> None:
        self.rudder_rad = rudder_rad

    def set_sheet(self, sheet_rad: float) -> None:
        self.sheet_rad = sheet_rad

    def set_sail_set(self, sail_set: int) -> None:
        self.sail_set = sail_set

    def set_reef(self, reef: float) -> None:
        self.reef = reef


@dataclass
class Run:
    pilot: Pilot
    boat: ToyBoat
    events: list
    logs: list

    def times(self, kind: str) -> list[float]:
        return [e.stamp_s for e in self.events if e.as_row()["kind"] == kind]


def sail(config: PilotConfig, marks: list[Mark], *, yaw_deg: float = 0.0, wind_from_deg_enu: float = 90.0,
         tws_mps: float = 5.0, duration_s: float = 3000.0, dt_s: float = 0.1, polar: Polar | None = None,
         start=(0.0, 0.0), **boat_kw) -> Run:
    origin = Origin(43.0, 5.0)
    boat = ToyBoat(origin, math.radians(wind_from_deg_enu), tws_mps, east_m=start[0], north_m=start[1],
                   yaw_rad=math.radians(yaw_deg), **boat_kw)
    pilot = Pilot(config, marks, origin, boat, boat, polar)
    events, logs = [], []
    for k in range(int(duration_s / dt_s) + 1):
        pilot.run_due(k * dt_s)
        events += pilot.drain_events()
        if k % 10 == 0:
            boat.track.append((boat.t_s, boat.east_m, boat.north_m))
        if pilot.done:
            break
        boat.step(dt_s)
    logs += pilot.drain_log()
    return Run(pilot, boat, events, logs)


@pytest.fixture
def toy():
    """The toy-boat helpers: ``toy.sail(config, marks, ...)`` and ``toy.polar()``."""

    class _Toy:
        polar = staticmethod(toy_polar)
        Boat = ToyBoat

    _Toy.sail = staticmethod(sail)
    return _Toy
