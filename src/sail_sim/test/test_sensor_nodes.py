"""The four sensor-emulator nodes as real processes, fed fake ground truth over DDS."""

from __future__ import annotations

import math
import re

import pytest

from sail_msgs_py import msgconv, topics
from sail_msgs_py.geo import latlon_to_enu
from sail_msgs_py.procs import ProcessGroup
from sail_msgs_py.rosutil import READY_PATTERN, Probe, ros_session

ORIGIN = (43.0, 5.0)
pytestmark = pytest.mark.ros


def odom(t_s: float, east: float, north: float, yaw: float, u: float) -> object:
    return msgconv.odom_msg(msgconv.odom_state(t_s, east, north, 0.1, yaw, u, 0.0, 0.0, 0.0))


def test_sensor_nodes_publish_what_the_truth_implies(node_procs: ProcessGroup) -> None:
    common = ["--ros-args", "-p", "seed:=7"]
    node_procs.start_python("gps", "sail_sim.nodes.gps_node",
                            [*common, "-p", f"origin_lat_deg:={ORIGIN[0]}", "-p", f"origin_lon_deg:={ORIGIN[1]}",
                             "-p", "rate_hz:=2.0", "-p", "position_sigma_m:=0.0", "-p", "velocity_sigma_mps:=0.0"])
    node_procs.start_python("vane", "sail_sim.nodes.wind_vane_node", [*common, "-p", "angle_sigma_rad:=0.0",
                                                                        "-p", "speed_sigma_mps:=0.0"])
    node_procs.start_python("imu", "sail_sim.nodes.imu_node", [*common, "-p", "heading_sigma_rad:=0.0"])
    node_procs.start_python("log", "sail_sim.nodes.water_speed_node", [*common, "-p", "speed_sigma_mps:=0.0"])
    for p in node_procs.procs:
        p.wait_for_log(READY_PATTERN, 30)
    with ros_session([]):
        probe = Probe("sensor_probe")
        pub_odom = probe.publisher(topics.SIM_ODOM)
        pub_wind = probe.publisher(topics.SIM_TRUE_WIND)
        fixes = probe.collect(topics.GPS_FIX)
        vels = probe.collect(topics.GPS_VEL)
        winds = probe.collect(topics.WIND_APPARENT)
        imus = probe.collect(topics.IMU_DATA)
        logs = probe.collect(topics.SPEED_WATER)
        yaw = math.pi / 2  # heading north at 2 m/s
        t = [0.0]

        def tick() -> None:
            t[0] += 0.1
            pub_wind.publish(msgconv.vector3_stamped_msg(t[0], -5.0, 0.0))  # wind blowing west (from the east)
            pub_odom.publish(odom(t[0], 0.0, 2.0 * t[0], yaw, 2.0))

        probe.node.create_timer(0.02, tick)
        ok = probe.spin_until(lambda: len(fixes) >= 4 and len(winds) >= 3 and len(imus) >= 20 and len(logs) >= 3,
                              timeout_s=30)
        probe.close()
    assert ok, f"fixes {len(fixes)} winds {len(winds)} imus {len(imus)} logs {len(logs)}"
    fix = fixes[-1]
    east, north = latlon_to_enu(fix.latitude, fix.longitude, *ORIGIN)
    stamp = msgconv.stamp_to_s(fix.header.stamp)
    assert east == pytest.approx(0.0, abs=1e-3) and north == pytest.approx(2.0 * stamp, abs=0.25)
    assert fix.status.status == msgconv.NAVSAT_STATUS_FIX
    assert vels[-1].twist.linear.y == pytest.approx(2.0, abs=1e-6)  # over ground, ENU: north
    # Apparent wind: true wind from the east (over starboard beam when heading north) plus the
    # 2 m/s head wind from the boat's motion. Air velocity in FLU: x = -2 (aft), y = +5 rotated... from
    # starboard the air moves to port (+y).
    w = msgconv.wind_reading_from_msg(winds[-1])
    assert w.aws_mps == pytest.approx(math.hypot(5.0, 2.0), rel=0.05)
    assert w.awa_rad < 0  # wind comes over the starboard side: negative (clockwise) in FLU
    reading = msgconv.imu_reading_from_msg(imus[-1])
    assert reading.yaw_enu_rad == pytest.approx(yaw, abs=1e-6)
    assert reading.roll_rad == pytest.approx(0.1, abs=0.05)
    assert msgconv.water_speed_from_msg(logs[-1]).speed_mps == pytest.approx(2.0, abs=1e-6)


def test_gps_node_gives_the_fixes_of_its_core_while_skipping_odometry(node_procs: ProcessGroup) -> None:
    """With noise and latency on, the node (which deserializes only the odometry it needs) publishes
    exactly the fixes its emulator core gives when fed every odometry message."""
    from sail_sim.nodes.sensor_params import core_config_dict, node_specs
    from sail_sim.sensors.suite import SensorSuite, SensorSuiteConfig
    from sail_sim.sensors.truth import truth_from_odometry

    settings = {"seed": 11, "rate_hz": 2.0, "latency_s": 0.3, "position_sigma_m": 2.5, "position_tau_s": 30.0,
                "velocity_sigma_mps": 0.05, "origin_lat_deg": ORIGIN[0], "origin_lon_deg": ORIGIN[1]}
    node_procs.start_python("gps", "sail_sim.nodes.gps_node",
                            ["--ros-args", *[a for k, v in settings.items() for a in ("-p", f"{k}:={v}")]])
    node_procs.procs[0].wait_for_log(READY_PATTERN, 30)
    truth = [(0.1 * k, 0.5 * k, 0.2 * k * k / 100.0, 1.2 + 0.01 * k, 2.0 + 0.01 * k) for k in range(1, 121)]
    with ros_session([]):
        probe = Probe("gps_probe")
        pub_odom = probe.publisher(topics.SIM_ODOM)
        fixes = probe.collect(topics.GPS_FIX)
        vels = probe.collect(topics.GPS_VEL)
        assert probe.spin_until(lambda: pub_odom.get_subscription_count() > 0, 20)
        probe.spin_for(0.5)
        for row in truth:  # 10 Hz of simulated time, 50 Hz of wall time: nothing is dropped
            pub_odom.publish(odom(*row))
            probe.spin_for(0.02)
        probe.spin_until(lambda: len(fixes) >= 24, 10)
        probe.close()
    gps = node_procs.procs[0]
    assert gps.stop() == 0
    used, skipped = map(int, re.search(r"(\d+) odometry messages used, (\d+) skipped", gps.log_text()).groups())
    assert used + skipped == len(truth) and skipped > used  # most of the 10 Hz odometry is never deserialized
    values = {s.name: s.default for s in node_specs("gps")} | settings
    cfg = SensorSuiteConfig.from_dict({"gps": core_config_dict("gps", values)}, where="test")
    core = SensorSuite(cfg, ORIGIN[0], ORIGIN[1], 11, 0).gps
    expected = []
    for t, east, north, yaw, u in truth:
        state = msgconv.odom_state(t, east, north, 0.1, yaw, u, 0.0, 0.0, 0.0)
        reading = core.sample(truth_from_odometry(state, (0.0, 0.0), (0.0, 0.0), (0.0, 0.0)))
        if reading is not None:
            expected.append(reading)
    got = [msgconv.gps_reading_from_msgs(f, v) for f, v in zip(fixes, vels, strict=True)]
    assert len(expected) == 24  # 2 Hz from t = 0.1 to 11.6 s (released 0.3 s later)
    assert [r.stamp_s for r in got] == pytest.approx([r.stamp_s for r in expected], abs=1e-6)
    assert [r.lat_deg for r in got] == pytest.approx([r.lat_deg for r in expected], abs=1e-9)
    assert [r.lon_deg for r in got] == pytest.approx([r.lon_deg for r in expected], abs=1e-9)
    assert [r.sog_mps for r in got] == pytest.approx([r.sog_mps for r in expected], abs=1e-9)
    assert [r.cog_enu_rad for r in got] == pytest.approx([r.cog_enu_rad for r in expected], abs=1e-9)


def test_in_lockstep_a_reading_waits_for_the_wind_of_its_own_stamp(node_procs: ProcessGroup) -> None:
    """DDS does not order messages across topics. Here every odometry comes *before* the true wind of its
    stamp (one timer tick later), and the wind flips side at every stamp: in lock-step each reading must use
    the wind of its own stamp."""
    vane = node_procs.start_python("vane", "sail_sim.nodes.wind_vane_node", [
        "--ros-args", "-p", "seed:=7", "-p", "angle_sigma_rad:=0.0", "-p", "speed_sigma_mps:=0.0",
        "-p", "rate_hz:=5.0", "-p", "lockstep:=true", "-p", "lockstep_dt_s:=0.1"])
    vane.wait_for_log(READY_PATTERN, 30)

    def east_wind(k: int) -> float:  # from the west on even steps, from the east on odd ones
        return 5.0 if k % 2 == 0 else -5.0

    with ros_session([]):
        probe = Probe("vane_probe")
        pub_odom = probe.publisher(topics.SIM_ODOM)
        pub_wind = probe.publisher(topics.SIM_TRUE_WIND)
        winds = probe.collect(topics.WIND_APPARENT)
        k = [0]

        def tick() -> None:
            if k[0] > 0:  # the wind of the previous odometry, one tick after it
                t_prev = k[0] * 0.1
                pub_wind.publish(msgconv.vector3_stamped_msg(t_prev, east_wind(k[0]), 0.0))
            k[0] += 1
            pub_odom.publish(odom(k[0] * 0.1, 0.0, 0.0, math.pi / 2, 0.0))  # heading north, at rest

        probe.node.create_timer(0.05, tick)
        ok = probe.spin_until(lambda: len(winds) >= 6, timeout_s=30)
        probe.close()
    assert ok, f"winds {len(winds)}"
    for m in winds:
        step = round(msgconv.stamp_to_s(m.header.stamp) / 0.1)
        w = msgconv.wind_reading_from_msg(m)
        # heading north at rest: a wind blowing east (from the west) comes over port (awa > 0), and vice versa
        assert (w.awa_rad > 0) == (east_wind(step) > 0), (step, w.awa_rad)
