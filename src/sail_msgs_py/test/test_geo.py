"""Geodesy: WGS-84 tangent plane against pymap3d, round trips, and the spherical option."""

from __future__ import annotations

import math

import numpy as np
import pymap3d
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sail_msgs_py import geo
from sail_msgs_py.errors import GeoError
from sail_msgs_py.geo import SPHERE_R_M, distance_m, enu_to_latlon, latlon_to_enu

origins = st.tuples(st.floats(-80.0, 80.0), st.floats(-179.9, 179.9))
offsets = st.tuples(st.floats(-100e3, 100e3), st.floats(-100e3, 100e3))


@settings(max_examples=300, deadline=None)
@given(origins, offsets)
def test_agrees_with_pymap3d_within_1mm_over_100km(origin: tuple[float, float], off: tuple[float, float]) -> None:
    lat0, lon0 = origin
    e, n = off
    lat, lon = enu_to_latlon(e, n, lat0, lon0)
    # pymap3d: the same point on the ellipsoid (h = 0) seen from the origin's tangent plane
    e_ref, n_ref, _ = pymap3d.geodetic2enu(lat, lon, 0.0, lat0, lon0, 0.0)
    assert abs(e_ref - e) < 1e-3 and abs(n_ref - n) < 1e-3
    e2, n2 = latlon_to_enu(lat, lon, lat0, lon0)
    assert abs(e2 - e_ref) < 1e-3 and abs(n2 - n_ref) < 1e-3


@settings(max_examples=300, deadline=None)
@given(origins, offsets)
def test_round_trip_wgs84(origin: tuple[float, float], off: tuple[float, float]) -> None:
    lat, lon = enu_to_latlon(off[0], off[1], *origin)
    e, n = latlon_to_enu(lat, lon, *origin)
    assert e == pytest.approx(off[0], abs=1e-6) and n == pytest.approx(off[1], abs=1e-6)


@settings(max_examples=200, deadline=None)
@given(origins, offsets)
def test_round_trip_sphere(origin: tuple[float, float], off: tuple[float, float]) -> None:
    lat, lon = enu_to_latlon(off[0], off[1], *origin, model="sphere")
    e, n = latlon_to_enu(lat, lon, *origin, model="sphere")
    assert e == pytest.approx(off[0], abs=1e-6) and n == pytest.approx(off[1], abs=1e-6)


def test_known_values() -> None:
    # One minute of latitude is about one nautical mile (1852 m); at 52 deg N on WGS-84 it is 1854.6 m.
    e, n = latlon_to_enu(52.0 + 1.0 / 60.0, 5.0, 52.0, 5.0)
    assert n == pytest.approx(1854.6, abs=0.5)
    assert e == pytest.approx(0.0, abs=1e-6)
    # East is positive longitude; north is positive latitude; origin maps to (0, 0).
    assert latlon_to_enu(52.0, 5.0, 52.0, 5.0) == pytest.approx((0.0, 0.0), abs=1e-9)
    e, _ = latlon_to_enu(52.0, 5.01, 52.0, 5.0)
    assert e > 0
    # The papers' spherical formula: lat = x / R.
    _, n = latlon_to_enu(1.0, 0.0, 0.0, 0.0, model="sphere")
    assert n == pytest.approx(SPHERE_R_M * math.radians(1.0))


def test_sphere_and_wgs84_close_near_origin() -> None:
    lat, lon = enu_to_latlon(1000.0, -2000.0, 43.1, 5.9)
    e, n = latlon_to_enu(lat, lon, 43.1, 5.9, model="sphere")
    assert e == pytest.approx(1000.0, rel=5e-3) and n == pytest.approx(-2000.0, rel=5e-3)


def test_arrays_and_antimeridian() -> None:
    e = np.array([-5000.0, 0.0, 5000.0])
    lat, lon = enu_to_latlon(e, np.zeros(3), -16.0, 179.99)
    assert isinstance(lat, np.ndarray) and lat.shape == (3,)
    assert lon[2] < -179.9  # crossed the antimeridian, wrapped into [-180, 180)
    e2, _ = latlon_to_enu(lat, lon, -16.0, 179.99)
    np.testing.assert_allclose(e2, e, atol=1e-6)


def test_haversine_distance() -> None:
    assert distance_m(0.0, 0.0, 0.0, 1.0) == pytest.approx(SPHERE_R_M * math.radians(1.0), rel=1e-9)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((91.0, 0.0, 0.0, 0.0), r"latitude .* outside \[-90, 90\]"),
        ((0.0, 0.0, float("nan"), 0.0), "must be finite"),
        ((0.0, float("inf"), 0.0, 0.0), "must be finite"),
    ],
)
def test_bad_input_is_a_clear_error(args: tuple[float, ...], match: str) -> None:
    with pytest.raises(GeoError, match=match):
        latlon_to_enu(*args)


def test_unknown_model() -> None:
    with pytest.raises(GeoError, match="allowed: wgs84, sphere"):
        latlon_to_enu(0.0, 0.0, 0.0, 0.0, model="flat")  # type: ignore[arg-type]


@settings(max_examples=100, deadline=None)
@given(origins, offsets)
def test_scalar_fast_path_equals_the_array_path(origin: tuple[float, float], off: tuple[float, float]) -> None:
    lat_s, lon_s = enu_to_latlon(off[0], off[1], *origin)
    lat_a, lon_a = enu_to_latlon(np.array([off[0]]), np.array([off[1]]), *origin)
    assert isinstance(lat_s, float) and lat_s == pytest.approx(lat_a[0], abs=1e-12)
    assert lon_s == pytest.approx(lon_a[0], abs=1e-12)
    e_s, n_s = latlon_to_enu(lat_s, lon_s, *origin)
    e_a, n_a = latlon_to_enu(np.array([lat_s]), np.array([lon_s]), *origin)
    assert e_s == pytest.approx(e_a[0], abs=1e-9) and n_s == pytest.approx(n_a[0], abs=1e-9)


@given(st.floats(-89.0, 89.0), st.floats(-179.0, 179.0), st.floats(-5e4, 5e4), st.floats(-5e4, 5e4))
def test_remembered_origin_gives_the_same_bits(lat0: float, lon0: float, e: float, n: float) -> None:
    """Conversions around a remembered origin (after other origins) equal those around the same origin
    as 0-d arrays, which are never remembered (computed afresh each call), bit for bit."""
    geo._origin(lat0, lon0)
    geo._origin(-lat0 / 2.0 + 1.0, lon0 / 3.0 - 1.0)
    ref_ll = geo.enu_to_latlon(e, n, np.array(lat0), np.array(lon0))
    ref_en = geo.latlon_to_enu(*ref_ll, np.array(lat0), np.array(lon0))
    got_ll = geo.enu_to_latlon(e, n, lat0, lon0)
    got_en = geo.latlon_to_enu(*got_ll, lat0, lon0)
    assert [float(x).hex() for x in (*ref_ll, *ref_en)] == [float(x).hex() for x in (*got_ll, *got_en)]


def test_origin_memory_keeps_signed_zeros_apart_and_still_checks() -> None:
    geo._ORIGINS.clear()
    for lat0, lon0 in ((0.0, 10.0), (-0.0, 10.0), (10.0, 0.0), (10.0, -0.0)):
        assert geo._origin(lat0, lon0) == geo._origin(lat0, lon0)
        assert (lat0, lon0) not in geo._ORIGINS
    # -0.0 and 0.0 keep their own basis: the east axis's zero carries the longitude's sign
    assert math.copysign(1.0, geo._origin(10.0, 0.0)[2][0][0]) != math.copysign(1.0, geo._origin(10.0, -0.0)[2][0][0])
    geo.enu_to_latlon(1.0, 2.0, 48.0, -4.5)
    assert (48.0, -4.5) in geo._ORIGINS
    with pytest.raises(GeoError, match="origin"):
        geo.enu_to_latlon(1.0, 2.0, 95.0, -4.5)
    with pytest.raises(GeoError, match="origin"):
        geo.latlon_to_enu(48.0, -4.5, math.nan, -4.5)
    assert geo.latlon_to_enu(48.0, -4.5, np.array(48.0), np.array(-4.5)) == geo.latlon_to_enu(48.0, -4.5, 48.0, -4.5)
    for k in range(geo._ORIGINS_MAX + 5):
        geo._origin(1.0 + k, 2.0)
    assert len(geo._ORIGINS) <= geo._ORIGINS_MAX
