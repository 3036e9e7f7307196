"""MCU <-> bridge over pty cables, end to end: fake sensor topics in, /cmd/rudder and /cmd/sail out.

Processes: ``serial_bridge_node`` and ``sailbot mcu`` (time scale 20), joined by three
:class:`~sail_drivers.bridge.ptylink.PtyCable` s. The test publishes ``/gps/fix``, ``/gps/vel``,
``/wind/apparent`` and ``/imu/data`` for a boat at the origin, wind from 150 deg, one mark on a
beam reach at bearing 60 deg (so the pilot wants a heading near 60 deg). With the boat heading
north the rudder must turn it to starboard (``/cmd/rudder`` < 0, RSA > 0 on the wire); heading
120 deg, to port (> 0). The sheet is in [0, pi/2]. Every value crossed the serial lines twice.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest
import yaml

from sail_drivers.bridge.ptylink import PtyCable
from sail_drivers.mcu.core import READY_PATTERN
from sail_msgs_py import msgconv, topics
from sail_msgs_py.frames import heading_deg_to_yaw_enu, wrap_pi
from sail_msgs_py.readings import GpsReading, ImuReading, WindReading

REPO = Path(__file__).resolve().parents[1]
LAT0, LON0 = 48.36, -4.55
WIND_FROM_ENU_RAD = heading_deg_to_yaw_enu(150.0)  # where the wind comes from, ENU


def mission_file(tmp_path: Path) -> Path:
    m = yaml.safe_load((REPO / "config" / "missions" / "default.yaml").read_text())
    m["name"] = "hil_reach"
    m["origin"] = {"lat_deg": LAT0, "lon_deg": LON0}
    east, north = 2000.0 * math.sin(math.radians(60.0)), 2000.0 * math.cos(math.radians(60.0))
    m["waypoints"] = {"radius_m": 25.0, "points": [{"name": "REACH", "east_m": east, "north_m": north}]}
    p = tmp_path / "hil_reach.yaml"
    p.write_text(yaml.safe_dump(m))
    return p


@pytest.mark.ros
@pytest.mark.slow
def test_mcu_and_bridge_over_ptys_close_the_loop_with_the_right_signs(node_procs, tmp_path: Path) -> None:
    from sail_msgs_py.rosutil import Probe, ros_session

    cables = {p: PtyCable(tmp_path / f"{p}_pc", tmp_path / f"{p}_mcu") for p in ("gps", "wind", "compass")}
    try:
        bridge = node_procs.start_python("serial_bridge_node", "sail_drivers.bridge.node", [
            "--ros-args", *[x for p, c in cables.items() for x in ("-p", f"{p}_port:={c.a.path}")],
            "-p", "status_period_s:=0.5", "-p", f"origin_lat_deg:={LAT0}", "-p", f"origin_lon_deg:={LON0}"])
        mcu = node_procs.start_python("mcu", "sail_bringup.cli.main", [
            "mcu", *[x for p, c in cables.items() for x in (f"--{p}-port", c.b.path)],
            "--mission", str(mission_file(tmp_path)), "--time-scale", "20", "--log", str(tmp_path / "mcu.csv"),
            "--set", "pilot.periods.course_s=10.0"])
        with ros_session([]):
            probe = Probe("hil_probe")
            pubs = {t.name: probe.publisher(t) for t in (topics.GPS_FIX, topics.GPS_VEL, topics.WIND_APPARENT,
                                                         topics.IMU_DATA)}
            rudder = probe.collect(topics.CMD_RUDDER)
            sail = probe.collect(topics.CMD_SAIL)
            status = probe.collect(topics.PILOT_STATUS)
            bridge.wait_for_log(r"node ready", 60)
            mcu.wait_for_log(READY_PATTERN, 60)

            def sail_for(heading_deg: float, wall_s: float) -> None:
                yaw = heading_deg_to_yaw_enu(heading_deg)
                t_end = time.monotonic() + wall_s
                k = 0
                while time.monotonic() < t_end:
                    t = time.time()
                    pubs[topics.IMU_DATA.name].publish(msgconv.imu_msg(ImuReading(t, yaw)))
                    if k % 2 == 0:  # 1 Hz of MCU time at time scale 20 (every 50 ms)
                        fix = GpsReading(t, LAT0, LON0, 1.0, yaw)
                        pubs[topics.GPS_FIX.name].publish(msgconv.gps_fix_msg(fix))
                        pubs[topics.GPS_VEL.name].publish(msgconv.gps_vel_msg(fix))
                        w = WindReading(t, wrap_pi(WIND_FROM_ENU_RAD - yaw), 5.0)
                        pubs[topics.WIND_APPARENT.name].publish(msgconv.wind_msg(w))
                    k += 1
                    probe.spin_for(0.025)

            sail_for(0.0, 5.0)  # the first course is selected at 10 s of MCU time (0.5 s wall)
            north = [m.data for m in rudder]
            rudder.clear()
            sail_for(120.0, 5.0)
            east_south_east = [m.data for m in rudder]
            probe.spin_for(0.5)
            probe.close()
        why = f"rudder north {north[-25:]}, ese {east_south_east[-25:]}; MCU log: {mcu.tail(8)}"
        assert len(north) > 30 and len(east_south_east) > 30, why
        # heading 0 deg, desired ~60 deg: turn to starboard = negative /cmd/rudder (saturates at -35 deg)
        assert north[-1] < -math.radians(20.0) and sum(r < 0 for r in north[-20:]) == 20, why
        assert east_south_east[-1] > math.radians(20.0) and sum(r > 0 for r in east_south_east[-20:]) == 20, why
        assert sail and all(0.0 <= m.data <= math.pi / 2 for m in sail)
        last = {s.name: {kv.key: kv.value for kv in s.values} for s in status[-1].status}
        assert last["serial_bridge: commands"]["timed_out"] == "False"
        assert int(last["serial_bridge: gps_port"]["good"]) > 60
        assert int(last["serial_bridge: compass_port"]["good"]) > 100  # 0x50 polls answered
        assert int(last["serial_bridge: gps_port"]["bad"]) == 0
        assert bridge.alive and mcu.alive
        rows = (tmp_path / "mcu.csv").read_text().splitlines()
        assert len(rows) > 10
    finally:
        node_procs.stop_all()
        for c in cables.values():
            c.close()
