"""serial_bridge_node over DDS and real ptys: sensor topics out as NMEA/HMC6343, WPL, timeout, bad-input log.

The test plays the MCU on the pty side and the graph on the ROS side, and reads everything back
with pynmea2 and the HMC6343 decoder.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import pynmea2
import pytest

from sail_drivers.bridge.ptylink import PtyEnd
from sail_drivers.hmc6343 import decode_heading
from sail_drivers.nmea import Rsa, emit

pytestmark = pytest.mark.ros
LAT0, LON0 = 48.36, -4.55


def test_bridge_node_talks_nmea_and_hmc6343_and_holds_neutral_on_timeout(node_procs, tmp_path: Path) -> None:
    from sail_msgs_py import msgconv, topics
    from sail_msgs_py.readings import GpsReading, ImuReading, WindReading
    from sail_msgs_py.rosutil import Probe, ros_session

    ends = {p: PtyEnd(tmp_path / p) for p in ("gps", "wind", "compass")}
    proc = node_procs.start_python("serial_bridge_node", "sail_drivers.bridge.node", [
        "--ros-args", *[x for p, e in ends.items() for x in ("-p", f"{p}_port:={e.path}")],
        "-p", "command_timeout_s:=1.0", "-p", "status_period_s:=0.2", "-p", "wind_speed_unit:=m/s",
        "-p", f"origin_lat_deg:={LAT0}", "-p", f"origin_lon_deg:={LON0}"])
    with ros_session([]):
        probe = Probe("bridge_node_probe")
        pubs = {t.name: probe.publisher(t) for t in (topics.GPS_FIX, topics.GPS_VEL, topics.WIND_APPARENT,
                                                     topics.IMU_DATA, topics.MISSION_WAYPOINTS)}
        rudder = probe.collect(topics.CMD_RUDDER)
        proc.wait_for_log(r"node ready", 60)
        probe.spin_for(1.0)
        pubs[topics.MISSION_WAYPOINTS.name].publish(msgconv.path_msg(0.0, [(100.0, 200.0), (-50.0, 0.0)]))
        raw = {"gps": b"", "wind": b""}

        def lines(port: str) -> list[str]:
            done = raw[port][: raw[port].rfind(b"\r\n") + 2] if b"\r\n" in raw[port] else b""
            return [x for x in done.decode("ascii").split("\r\n") if x]

        gps: list[str] = []
        wind: list[str] = []
        deadline = time.monotonic() + 10.0
        k = 0
        # best effort: repeat until discovery has matched the new publishers and the lines come out
        while not ({x[3:6] for x in gps} >= {"RMC", "GGA", "WPL"} and wind) and time.monotonic() < deadline:
            t = 1_700_000_000.0 + k
            k += 1
            # ENU course 0 (east) = 90 deg true; apparent wind from 30 deg to port (awa +30 deg)
            fix = GpsReading(t, 48.3612, -4.5487, 2.5, 0.0)
            pubs[topics.IMU_DATA.name].publish(msgconv.imu_msg(ImuReading(t, math.radians(45.0),
                                                                          roll_rad=math.radians(-4.0))))
            pubs[topics.GPS_FIX.name].publish(msgconv.gps_fix_msg(fix))
            pubs[topics.GPS_VEL.name].publish(msgconv.gps_vel_msg(fix))
            pubs[topics.WIND_APPARENT.name].publish(msgconv.wind_msg(WindReading(t, math.radians(30.0), 6.0)))
            probe.spin_for(0.2)
            raw["gps"] += ends["gps"].read(0.05)
            raw["wind"] += ends["wind"].read(0.05)
            gps, wind = lines("gps"), lines("wind")
        ends["compass"].write(b"\x50")
        answer = b""
        deadline = time.monotonic() + 3.0
        while len(answer) < 6 and time.monotonic() < deadline:
            answer += ends["compass"].read(0.05)
        # the MCU sends one command, then falls silent: neutral after 1 s
        ends["gps"].write(emit(Rsa(math.radians(12.0)), talker="AG").encode())
        assert probe.spin_until(lambda: any(abs(m.data + math.radians(12.0)) < 1e-3 for m in rudder), 5.0)
        rudder.clear()
        assert probe.spin_until(lambda: any(m.data == 0.0 for m in rudder), 3.0)
        # garbage is counted and logged at a bounded rate
        ends["gps"].write(b"$GPRMC,garbage*00\r\n\xff\xfe noise \r\n")
        probe.spin_for(0.6)
        probe.close()
    by_type = {x[3:6]: pynmea2.parse(x) for x in gps}
    assert set(by_type) == {"RMC", "GGA", "WPL"}
    rmc = by_type["RMC"]
    assert rmc.latitude == pytest.approx(48.3612, abs=1e-6) and rmc.longitude == pytest.approx(-4.5487, abs=1e-6)
    assert float(rmc.true_course) == pytest.approx(90.0, abs=0.1)
    assert float(rmc.spd_over_grnd) == pytest.approx(2.5 / 0.514444, abs=0.01)
    wpl = [pynmea2.parse(x) for x in gps if x[3:6] == "WPL"]
    assert [w.waypoint_id for w in wpl] == ["WP1", "WP2"]
    mwv = pynmea2.parse(wind[-1])
    assert float(mwv.wind_angle) == pytest.approx(330.0, abs=0.1) and mwv.wind_speed_units == "M"
    att = decode_heading(answer)
    assert math.degrees(att.heading_rad) == pytest.approx(45.0, abs=0.1)  # ENU 45 deg = 45 deg true (NE)
    assert math.degrees(att.roll_rad) == pytest.approx(-4.0, abs=0.1)
    log = proc.log_text()
    assert "bad serial input, counted and dropped: gps port:" in log
    assert proc.alive
    for e in ends.values():
        e.remove()
