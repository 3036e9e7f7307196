"""The virtual MCU: clock, watchdog, CSV log, and the whole MCU over real ptys against a toy boat.

The toy boat on the test side of the ptys (:class:`ToyBoat`) is a kinematic model: constant
speed through the water, yaw rate proportional to the rudder (positive rudder raises the ENU
yaw), a steady wind from 150 deg. It sends RMC/GGA and MWV as a GPS and a vane would, answers
the compass polls with an HMC6343 responder, and reads RSA/XDR. No ROS.
"""

from __future__ import annotations

import datetime as dt
import math
import threading
import time
from pathlib import Path

import pytest

from sail_drivers.bridge.ptylink import PtyEnd
from sail_drivers.errors import SailDriversError
from sail_drivers.hmc6343 import Hmc6343Responder, hmc6343_from_imu_reading
from sail_drivers.mcu.clock import McuClock
from sail_drivers.mcu.core import McuOptions, McuPorts, VirtualMcu
from sail_drivers.mcu.csvlog import COLUMNS
from sail_drivers.mcu.watchdog import Watchdog
from sail_drivers.nmea import Hsc, NmeaStream, Rsa, Wpl, Xdr, emit
from sail_drivers.nmea import convert as cv
from sail_msgs_py.frames import wind_from_deg_to_enu, wrap_pi
from sail_msgs_py.geo import enu_to_latlon
from sail_msgs_py.readings import GpsReading, ImuReading, WindReading
from sail_pilot.config import PilotConfig
from sail_pilot.waypoints import Mark, Origin

ORIGIN = Origin(48.36, -4.55)


def test_clock_runs_time_scale_times_faster_and_refuses_bad_scales() -> None:
    wall = [100.0]
    c = McuClock(10.0, wall=lambda: wall[0])
    wall[0] += 0.25
    assert c.now_s() == pytest.approx(2.5) and c.wall_for(5.0) == pytest.approx(0.5)
    for bad in (0.0, -1.0, math.nan, math.inf, 5000.0):
        with pytest.raises(SailDriversError, match="time scale"):
            McuClock(bad)


def test_watchdog_fires_once_per_stall() -> None:
    fired: list[float] = []
    w = Watchdog(0.1, fired.append).start()
    try:
        for _ in range(10):
            w.kick()
            time.sleep(0.02)
        assert fired == []
        time.sleep(0.3)
        assert len(fired) == 1 and fired[0] > 0.1
        w.kick()
        time.sleep(0.3)
        assert w.expirations == 2
    finally:
        w.stop()


class ToyBoat:
    """See the module docstring. Runs in a thread on MCU time (wall x scale)."""

    def __init__(self, ends: dict[str, PtyEnd], scale: float, speed_mps: float = 2.0, yaw_gain: float = 0.3) -> None:
        self.ends, self.scale, self.speed, self.gain = ends, scale, speed_mps, yaw_gain
        self.e = self.n = self.yaw = 0.0
        self.rudder = self.sheet = 0.0
        self.rsa_deg: list[float] = []
        self.xdr_deg: list[float] = []
        self.hsc_yaw: list[float] = []
        self.polls = 0
        self.stream = NmeaStream()
        self.compass = Hmc6343Responder()
        self.stop = threading.Event()
        self.extra_gps = b""
        self.thread = threading.Thread(target=self.run, daemon=True)

    def run(self) -> None:
        t0 = time.monotonic()
        last = 0.0
        while not self.stop.is_set():
            t = (time.monotonic() - t0) * self.scale
            data = self.ends["compass"].read(0.002)
            if data:
                self.polls += data.count(0x50)
                self.compass.attitude = hmc6343_from_imu_reading(ImuReading(t, self.yaw))
                self.ends["compass"].write(self.compass.feed(data)[0])
            for s in self.stream.feed(self.ends["gps"].read(0.0)):
                if isinstance(s, Rsa):
                    self.rudder = cv.rudder_cmd_from_rsa(s)
                    self.rsa_deg.append(math.degrees(s.starboard_rad))
                elif isinstance(s, Xdr) and cv.sail_cmd_from_xdr(s) is not None:
                    self.xdr_deg.append(math.degrees(cv.sail_cmd_from_xdr(s)))
                elif isinstance(s, Hsc):
                    self.hsc_yaw.append(cv.desired_yaw_from_hsc(s))
            if t - last >= 1.0:  # 1 Hz GPS and vane
                step, last = t - last, t
                self.yaw = wrap_pi(self.yaw + self.gain * self.rudder * step)
                self.e += self.speed * math.cos(self.yaw) * step
                self.n += self.speed * math.sin(self.yaw) * step
                lat, lon = enu_to_latlon(self.e, self.n, ORIGIN.lat_deg, ORIGIN.lon_deg)
                fix = GpsReading(t, float(lat), float(lon), self.speed, self.yaw)
                utc = dt.datetime(2024, 6, 1, tzinfo=dt.UTC) + dt.timedelta(seconds=t)
                self.ends["gps"].write((emit(cv.rmc_from_gps_reading(fix, utc))
                                        + emit(cv.gga_from_gps_reading(fix, utc))).encode() + self.extra_gps)
                self.extra_gps = b""
                # apparent wind: true wind from 150 deg plus the boat's own motion
                tw_e, tw_n = wind_from_deg_to_enu(150.0, 5.0)
                aw_e, aw_n = tw_e - self.speed * math.cos(self.yaw), tw_n - self.speed * math.sin(self.yaw)
                c, s_ = math.cos(self.yaw), math.sin(self.yaw)
                w = WindReading.from_velocity_flu(t, c * aw_e + s_ * aw_n, -s_ * aw_e + c * aw_n)
                self.ends["wind"].write(emit(cv.mwv_from_wind_reading(w)).encode())


def test_mcu_sails_the_toy_boat_over_ptys_with_csv_log_and_right_rudder_sense(ptys, tmp_path: Path) -> None:
    scale = 20.0
    boat = ToyBoat(ptys, scale)
    marks = [Mark(300.0, -520.0, 25.0, "WP1")]  # upwind (wind from 150 deg): the boat must beat
    log: list[str] = []
    mcu = VirtualMcu(PilotConfig.from_dict({"strategy": "layline"}), marks, ORIGIN,
                     McuPorts(*(ptys[p].path for p in ("gps", "wind", "compass"))),
                     McuOptions(time_scale=scale, log_path=tmp_path / "mcu.csv", duration_s=120.0),
                     log=log.append)
    boat.thread.start()
    try:
        assert mcu.run() == 0  # its wall time against the MCU clock is measured by bench/hil.py
    finally:
        boat.stop.set()
        boat.thread.join(2.0)
    assert log[0].startswith("mcu ready") and "mcu: stopped" in log[-1]
    # compass polled every 0.5 s of MCU time, answered; RSA/XDR every rudder period (1 s)
    st = mcu.sensors.stats()
    assert 200 <= st["compass_requests"] <= 245 and st["compass_answers"] >= 0.95 * st["compass_requests"]
    assert 100 <= len(boat.rsa_deg) <= 125 and len(boat.xdr_deg) == len(boat.rsa_deg)
    assert all(0.0 <= x <= 90.0 for x in boat.xdr_deg)
    assert st["gps_bad"] == 0 and st["wind_bad"] == 0 and st["gps_good"] >= 2 * 110
    # the wire sense: RSA positive to starboard = the MCU's rudder (positive to port) negated
    assert boat.rsa_deg[-1] == pytest.approx(-math.degrees(mcu.actuators.rudder_rad), abs=0.06)
    # the pilot's intent on the wire: HSC (true degrees) of the heading it steers for, as ENU yaw here
    assert boat.hsc_yaw and mcu.actuators.written["HSC"] == len(boat.hsc_yaw)
    # the last one sent, to the wire's 0.1 deg; and nothing more than 0.05 deg away from it was left unsent
    assert wrap_pi(boat.hsc_yaw[-1] - mcu.actuators.desired_yaw_rad) == pytest.approx(0.0, abs=math.radians(0.051))
    assert wrap_pi(mcu.actuators.desired_yaw_rad - mcu.pilot.steer_yaw_enu_rad) == pytest.approx(
        0.0, abs=math.radians(0.05))
    rows = (tmp_path / "mcu.csv").read_text().splitlines()
    assert rows[0].split(",") == list(COLUMNS) and 23 <= len(rows) - 1 <= 27  # every 5 s of MCU time
    # closed loop: the boat heads upwind of east, towards the mark's side (south-east), close-hauled
    assert -math.radians(100) < boat.yaw < math.radians(10)
    assert math.hypot(boat.e - 300.0, boat.n + 520.0) < math.hypot(300.0, 520.0)  # closer to the mark


def test_mcu_takes_new_marks_from_wpl(ptys) -> None:
    boat = ToyBoat(ptys, 20.0)
    boat.extra_gps = (emit(Wpl(48.35, -4.54, "A"), talker="GP") + emit(Wpl(48.37, -4.56, "B"), talker="GP")).encode()
    log: list[str] = []
    mcu = VirtualMcu(PilotConfig(), [Mark(0.0, 100.0)], ORIGIN, McuPorts(*(ptys[p].path for p in ("gps", "wind",
                                                                                                       "compass"))),
                     McuOptions(time_scale=20.0, duration_s=30.0), log=log.append)
    boat.thread.start()
    try:
        mcu.run()
    finally:
        boat.stop.set()
        boat.thread.join(2.0)
    assert any("new mission from WPL: 2 marks" in m for m in log)
    names = [m.name for m in mcu.pilot.waypoints.marks]
    assert names == ["A", "B"]
    assert mcu.pilot.waypoints.marks[0].north_m == pytest.approx(-1112.0, abs=5.0)


def test_mcu_without_any_device_keeps_running_and_reports_it(tmp_path: Path) -> None:
    log: list[str] = []
    mcu = VirtualMcu(PilotConfig(), [Mark(0.0, 100.0)], ORIGIN,
                     McuPorts(str(tmp_path / "g"), str(tmp_path / "w"), str(tmp_path / "c")),
                     McuOptions(time_scale=50.0, duration_s=20.0), log=log.append)
    assert mcu.run() == 0
    assert any("cannot open" in m for m in log)
    runs = mcu.pilot.scheduler.task("compass").runs  # how many ran depends on the load, not the count per run
    assert runs >= 1 and mcu.sensors.stats()["compass_not_connected"] == runs  # every poll found no device
