"""Domain readings <-> ROS messages, with rclpy messages and with rosbags-deserialised ones."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sail_msgs_py import msgconv as mc
from sail_msgs_py.readings import GpsReading, ImuReading, WaterSpeedReading, WindReading

ang = st.floats(-math.pi + 1e-6, math.pi - 1e-6)


@settings(max_examples=50, deadline=None)
@given(st.floats(-80, 80), st.floats(-179, 179), st.floats(0, 20), ang, st.floats(0, 1e6))
def test_gps_round_trip(lat: float, lon: float, sog: float, cog: float, t: float) -> None:
    r = GpsReading(t, lat, lon, sog, cog, True, 3.0)
    back = mc.gps_reading_from_msgs(mc.gps_fix_msg(r), mc.gps_vel_msg(r))
    assert back.lat_deg == lat and back.lon_deg == lon and back.valid
    assert back.stamp_s == pytest.approx(t, abs=1e-9)
    assert back.sog_mps == pytest.approx(sog, abs=1e-9)
    if sog > 1e-6:
        assert math.isclose(math.cos(back.cog_enu_rad - cog), 1.0, abs_tol=1e-9)
    assert back.horizontal_sigma_m == pytest.approx(3.0)


def test_gps_fix_fields() -> None:
    r = GpsReading(12.5, 52.0, 5.0, 2.0, math.pi / 2, False, 2.0)
    fix = mc.gps_fix_msg(r)
    assert fix.status.status == mc.NAVSAT_STATUS_NO_FIX
    assert fix.position_covariance_type == mc.COVARIANCE_TYPE_DIAGONAL_KNOWN
    assert fix.position_covariance[0] == pytest.approx(4.0)
    vel = mc.gps_vel_msg(r)  # moving north: linear.y
    assert vel.twist.linear.x == pytest.approx(0.0, abs=1e-12) and vel.twist.linear.y == pytest.approx(2.0)
    assert (fix.header.stamp.sec, fix.header.stamp.nanosec) == (12, 500_000_000)


@given(ang, st.floats(0.1, 40))
def test_wind_round_trip(awa: float, aws: float) -> None:
    back = mc.wind_reading_from_msg(mc.wind_msg(WindReading(1.0, awa, aws)))
    assert back.aws_mps == pytest.approx(aws)
    assert math.isclose(math.cos(back.awa_rad - awa), 1.0, abs_tol=1e-9)


def test_wind_vector_is_where_the_air_goes() -> None:
    # Head to wind (awa 0): the air moves aft, -x in FLU. Wind over the port bow: air moves to starboard (-y).
    m = mc.wind_msg(WindReading(0.0, 0.0, 5.0))
    assert (m.vector.x, m.vector.y) == pytest.approx((-5.0, 0.0))
    m = mc.wind_msg(WindReading(0.0, math.pi / 2, 5.0))
    assert m.vector.y == pytest.approx(-5.0) and m.header.frame_id == "base_link"


@given(st.floats(-1.0, 1.0), st.floats(-0.5, 0.5), ang)
def test_imu_round_trip_and_rep145(roll: float, pitch: float, yaw: float) -> None:
    m = mc.imu_msg(ImuReading(3.0, yaw, pitch, roll))
    assert m.angular_velocity_covariance[0] == -1 and m.linear_acceleration_covariance[0] == -1
    back = mc.imu_reading_from_msg(m)
    assert back.gyro_flu_radps is None and back.accel_flu_mps2 is None
    assert back.roll_rad == pytest.approx(roll, abs=1e-9) and back.pitch_rad == pytest.approx(pitch, abs=1e-9)
    assert math.isclose(math.cos(back.yaw_enu_rad - yaw), 1.0, abs_tol=1e-9)


def test_imu_with_rates() -> None:
    m = mc.imu_msg(ImuReading(0.0, 0.1, gyro_flu_radps=(0.0, 0.0, 0.2), accel_flu_mps2=(0.1, 0.0, 9.8)))
    assert m.angular_velocity.z == pytest.approx(0.2) and m.angular_velocity_covariance[0] != -1
    assert mc.imu_reading_from_msg(m).accel_flu_mps2 == pytest.approx((0.1, 0.0, 9.8))


def test_water_speed_and_path() -> None:
    assert mc.water_speed_from_msg(mc.water_speed_msg(WaterSpeedReading(1.0, 2.5))).speed_mps == pytest.approx(2.5)
    stalled = mc.water_speed_from_msg(mc.water_speed_msg(WaterSpeedReading(1.0, 0.0, valid=False)))
    assert not stalled.valid
    marks = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0)]
    p = mc.path_msg(0.0, marks)
    assert mc.marks_from_path(p) == marks and p.header.frame_id == "map"
    assert p.poses[0].pose.orientation.w == pytest.approx(1.0)  # faces east, towards the next mark


def test_from_msg_functions_accept_rosbags_messages() -> None:
    """Bag analysis reads messages deserialised by rosbags, not rclpy classes."""
    from rclpy.serialization import serialize_message
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_JAZZY)
    r = GpsReading(5.0, 52.1, 5.2, 1.5, 0.3)
    fix = ts.deserialize_cdr(serialize_message(mc.gps_fix_msg(r)), "sensor_msgs/msg/NavSatFix")
    vel = ts.deserialize_cdr(serialize_message(mc.gps_vel_msg(r)), "geometry_msgs/msg/TwistStamped")
    back = mc.gps_reading_from_msgs(fix, vel)
    assert back.lat_deg == 52.1 and back.sog_mps == pytest.approx(1.5)
    imu = ts.deserialize_cdr(serialize_message(mc.imu_msg(ImuReading(1.0, 0.4))), "sensor_msgs/msg/Imu")
    assert mc.imu_reading_from_msg(imu).yaw_enu_rad == pytest.approx(0.4)


# -- through_wire: the in-process engine's readings equal what a subscriber reads from the messages ------------

_t = st.floats(0.0, 1e5)
_a = st.floats(-3.2, 3.2)
_v = st.floats(-30.0, 30.0)
_vec3 = st.none() | st.tuples(_v, _v, _v)


@given(_t, st.floats(-80.0, 80.0), st.floats(-179.0, 179.0), st.floats(0.0, 20.0), _a, st.booleans(),
       st.floats(0.1, 50.0))
def test_through_wire_is_the_gps_messages_read_back(t, lat, lon, sog, cog, valid, sigma) -> None:
    r = GpsReading(t, lat, lon, sog, cog, valid=valid, horizontal_sigma_m=sigma)
    assert mc.through_wire(r) == mc.gps_reading_from_msgs(mc.gps_fix_msg(r), mc.gps_vel_msg(r))


@given(_t, _v, _v)
def test_through_wire_is_the_wind_message_read_back(t, vx, vy) -> None:
    r = WindReading.from_velocity_flu(t, vx, vy)
    assert mc.through_wire(r) == mc.wind_reading_from_msg(mc.wind_msg(r))


@given(_t, _a, st.floats(-1.5, 1.5), st.floats(-1.5, 1.5), _vec3, _vec3, st.floats(1e-4, 0.5))
def test_through_wire_is_the_imu_message_read_back(t, yaw, pitch, roll, gyro, acc, sigma) -> None:
    r = ImuReading(t, yaw, pitch, roll, gyro, acc, sigma)
    assert mc.through_wire(r) == mc.imu_reading_from_msg(mc.imu_msg(r))


@given(_t, st.floats(0.0, 10.0), st.booleans())
def test_through_wire_is_the_water_speed_message_read_back(t, v, valid) -> None:
    r = WaterSpeedReading(t, v, valid)
    assert mc.through_wire(r) == mc.water_speed_from_msg(mc.water_speed_msg(r))


@given(st.one_of(st.floats(min_value=-1e3, max_value=1e7, allow_nan=False),
                 st.integers(min_value=-1000, max_value=10**7),
                 st.sampled_from([0.0, -0.0, 5e-10, -5e-10, 1.5e-9, 2.5e-9, 0.05 * 3, 1e-12])))
def test_quantize_s_is_the_stamp_round_trip(t: float) -> None:
    """The one-call quantize_s gives the bits of ns_to_s(s_to_ns(t)), for Python and numpy numbers."""
    import numpy as np

    for x in (t, np.float64(t)):
        got, want = mc.quantize_s(x), mc.ns_to_s(mc.s_to_ns(x))
        assert type(got) is float
        assert got.hex() == want.hex()


def test_quantize_s_refuses_what_the_round_trip_refuses() -> None:
    for bad in (math.nan, math.inf):
        with pytest.raises((ValueError, OverflowError)):
            mc.ns_to_s(mc.s_to_ns(bad))
        with pytest.raises((ValueError, OverflowError)):
            mc.quantize_s(bad)


def test_odom_state_rpy_is_computed_once_and_is_no_field() -> None:
    from sail_msgs_py.frames import rpy_from_quaternion

    a = mc.odom_state(3.0, 1.0, 2.0, 0.2, 2.9, 1.5, -0.1, 0.01, 0.02)
    b = mc.odom_state(3.0, 1.0, 2.0, 0.2, 2.9, 1.5, -0.1, 0.01, 0.02)
    first = a.rpy_rad
    assert first == tuple(float(x) for x in rpy_from_quaternion(*a.quaternion)) and a.rpy_rad is first
    assert a == b and hash(a) == hash(b) and repr(a) == repr(b)  # the remembered angles are no field
    assert "_rpy" not in repr(a)
    assert a.vel_ground_enu_mps == b.vel_ground_enu_mps
