"""Frame conventions: known values and round-trip properties (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sail_msgs_py import frames as f

angles = st.floats(min_value=-50.0, max_value=50.0, allow_nan=False)
degs = st.floats(min_value=-1000.0, max_value=1000.0, allow_nan=False)
speeds = st.floats(min_value=0.01, max_value=60.0, allow_nan=False)


def ang_close(a: float, b: float, tol: float = 1e-9) -> bool:
    return abs(f.wrap_pi(a - b)) < tol


@given(angles)
def test_wrap_pi_range_and_equivalence(a: float) -> None:
    w = f.wrap_pi(a)
    assert -math.pi <= w < math.pi
    assert math.isclose(math.cos(w), math.cos(a), abs_tol=1e-9)
    assert math.isclose(math.sin(w), math.sin(a), abs_tol=1e-9)


def test_wrap_pi_known_values_and_arrays() -> None:
    assert f.wrap_pi(math.pi) == pytest.approx(-math.pi)
    assert f.wrap_pi(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    out = f.wrap_pi(np.array([0.0, 2 * math.pi + 0.1, -0.1]))
    assert isinstance(out, np.ndarray)
    np.testing.assert_allclose(out, [0.0, 0.1, -0.1], atol=1e-12)


def test_heading_known_values() -> None:
    # A compass heading of 90 deg is east: ENU yaw 0.
    assert f.heading_deg_to_yaw_enu(90.0) == pytest.approx(0.0)
    assert f.heading_deg_to_yaw_enu(0.0) == pytest.approx(math.pi / 2)  # north
    assert f.heading_deg_to_yaw_enu(180.0) == pytest.approx(-math.pi / 2)  # south
    assert abs(f.heading_deg_to_yaw_enu(270.0)) == pytest.approx(math.pi)  # west
    assert f.yaw_enu_to_heading_deg(0.0) == pytest.approx(90.0)
    assert f.yaw_enu_to_heading_deg(math.pi / 2) == pytest.approx(0.0)
    assert f.yaw_enu_to_heading_deg(-math.pi / 2) == pytest.approx(180.0)


@given(degs)
def test_heading_round_trip(h: float) -> None:
    back = f.yaw_enu_to_heading_deg(f.heading_deg_to_yaw_enu(h))
    assert 0.0 <= back < 360.0
    d = (back - h) % 360.0
    assert min(d, 360.0 - d) < 1e-9


@given(angles)
def test_yaw_enu_ned_round_trip(y: float) -> None:
    assert ang_close(f.yaw_ned_to_yaw_enu(f.yaw_enu_to_yaw_ned(y)), y)
    # The compass heading is the NED yaw in degrees.
    assert ang_close(math.radians(f.yaw_enu_to_heading_deg(y)), f.yaw_enu_to_yaw_ned(y), 1e-9)


def test_wind_known_values() -> None:
    # A wind from the north blows towards the south: (0, -s).
    ve, vn = f.wind_from_deg_to_enu(0.0, 5.0)
    assert ve == pytest.approx(0.0, abs=1e-12)
    assert vn == pytest.approx(-5.0)
    ve, vn = f.wind_from_deg_to_enu(90.0, 3.0)  # from the east: blows west
    assert (ve, vn) == pytest.approx((-3.0, 0.0), abs=1e-12)
    ve, vn = f.wind_from_deg_to_enu(150.0, 2.0)  # SSE: blows towards NNW
    assert ve < 0 and vn > 0
    assert f.enu_to_wind_from_deg(0.0, -5.0) == pytest.approx((0.0, 5.0))
    assert f.enu_to_wind_from_deg(-3.0, 0.0) == pytest.approx((90.0, 3.0))


@given(st.floats(min_value=0.0, max_value=359.999, allow_nan=False), speeds)
def test_wind_round_trip(from_deg: float, s: float) -> None:
    d, s2 = f.enu_to_wind_from_deg(*f.wind_from_deg_to_enu(from_deg, s))
    assert s2 == pytest.approx(s, rel=1e-12)
    diff = (d - from_deg) % 360.0
    assert min(diff, 360.0 - diff) < 1e-7


@given(st.floats(-1e4, 1e4), st.floats(-1e4, 1e4), st.floats(-1e4, 1e4))
def test_enu_ned_round_trip(x: float, y: float, z: float) -> None:
    assert f.ned_to_enu(*f.enu_to_ned(x, y, z)) == (x, y, z)
    n, e, d = f.enu_to_ned(x, y, z)
    assert (n, e, d) == (y, x, -z)
    assert f.frd_to_flu(*f.flu_to_frd(x, y, z)) == (x, y, z)


def test_quaternion_known_values() -> None:
    q = f.quaternion_from_rpy(0.0, 0.0, math.pi / 2)
    assert q == pytest.approx((0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)))
    q = f.quaternion_from_rpy(math.pi / 2, 0.0, 0.0)
    assert q == pytest.approx((math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)))
    assert f.quaternion_from_rpy(0.0, 0.0, 0.0) == pytest.approx((0.0, 0.0, 0.0, 1.0))


def _rot(q: tuple[float, float, float, float]) -> np.ndarray:
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


@given(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1))
def test_quaternion_round_trip_and_rotation_order(r: float, p: float, y: float) -> None:
    q = f.quaternion_from_rpy(r, p, y)
    assert math.isclose(sum(c * c for c in q), 1.0, rel_tol=1e-12)
    r2, p2, y2 = f.rpy_from_quaternion(*q)
    assert ang_close(r2, r, 1e-7) and math.isclose(p2, p, abs_tol=1e-7) and ang_close(y2, y, 1e-7)
    # R = Rz(yaw) Ry(pitch) Rx(roll) (fixed axes XYZ, as tf2 setRPY)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    np.testing.assert_allclose(_rot(q), rz @ ry @ rx, atol=1e-9)


@given(st.floats(-100.0, 100.0))
def test_knots_round_trip(kn: float) -> None:
    assert f.mps_to_knots(f.knots_to_mps(kn)) == pytest.approx(kn, abs=1e-12)


def test_knots_known_value() -> None:
    assert f.knots_to_mps(1.0) == pytest.approx(0.514444, rel=1e-6)
    assert f.mps_to_knots(5.0) == pytest.approx(9.719222, rel=1e-6)


@given(st.floats(-20, 20), st.floats(-20, 20), angles)
def test_body_world_round_trip(u: float, v: float, yaw: float) -> None:
    e, n = f.body_to_world_enu(u, v, yaw)
    u2, v2 = f.world_enu_to_body(e, n, yaw)
    assert u2 == pytest.approx(u, abs=1e-9) and v2 == pytest.approx(v, abs=1e-9)


def test_body_to_world_known() -> None:
    # Facing north (yaw pi/2), moving forward goes north; moving left goes west.
    assert f.body_to_world_enu(1.0, 0.0, math.pi / 2) == pytest.approx((0.0, 1.0), abs=1e-12)
    assert f.body_to_world_enu(0.0, 1.0, math.pi / 2) == pytest.approx((-1.0, 0.0), abs=1e-12)


@given(st.floats(-50.0, 50.0), st.floats(-50.0, 50.0), st.floats(-10.0, 10.0))
def test_planar_rotations_of_floats_match_the_array_path(a: float, b: float, yaw: float) -> None:
    """Floats take a math path (plain floats out); arrays numpy's. Both are the same rotation, to
    rounding (bit for bit where numpy's cos/sin are the C library's, as on x86-64 without AVX-512)."""
    for fn in (f.body_to_world_enu, f.world_enu_to_body):
        one = fn(a, b, yaw)
        arr = fn(np.array([a]), np.array([b]), np.array([yaw]))
        assert all(type(v) is float for v in one)
        for x, y in zip(one, arr, strict=True):
            assert math.isclose(x, float(y[0]), rel_tol=1e-14, abs_tol=1e-12)
    e, n = f.body_to_world_enu(a, b, yaw)
    fwd, left = f.world_enu_to_body(e, n, yaw)
    assert math.isclose(fwd, a, abs_tol=1e-12) and math.isclose(left, b, abs_tol=1e-12)
