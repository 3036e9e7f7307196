"""Latitude/longitude <-> local ENU metres around a mission origin.

The default model is exact WGS-84: the point on the ellipsoid (height 0) is
converted to ECEF and then to the East-North-Up tangent plane at the origin;
(east_m, north_m) are the first two ENU components, the same numbers that
``pymap3d.geodetic2enu(lat, lon, 0, lat0, lon0, 0)`` gives. The inverse finds
the point on the ellipsoid directly below/above the plane point (a short
Newton iteration along the local up axis), so the pair round-trips to well
below a millimetre out to several hundred kilometres.

The papers' spherical formula (equirectangular, R = 6,371,000 m) is available
with ``model="sphere"``. It is what paper 2's GPS emulator uses.

Angles are degrees at this edge (latitude north positive, longitude east
positive); distances are metres. Works on floats and numpy arrays.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np

from sail_msgs_py.errors import GeoError

WGS84_A_M = 6378137.0
"""WGS-84 semi-major axis (m)."""
WGS84_F = 1.0 / 298.257223563
"""WGS-84 flattening (dimensionless)."""
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)
"""WGS-84 first eccentricity squared."""
WGS84_B_M = WGS84_A_M * (1.0 - WGS84_F)
"""WGS-84 semi-minor axis (m)."""
SPHERE_R_M = 6371000.0
"""Mean Earth radius of the papers' spherical formula (m)."""

Model = Literal["wgs84", "sphere"]
MODELS: tuple[str, ...] = ("wgs84", "sphere")


def _out(x: np.ndarray) -> float | np.ndarray:
    return float(x) if np.ndim(x) == 0 else x


def _is_scalar(*xs: Any) -> bool:
    return all(type(x) is float or type(x) is int for x in xs)


def _check_latlon(name: str, lat_deg: Any, lon_deg: Any) -> None:
    if _is_scalar(lat_deg, lon_deg) and math.isfinite(lat_deg) and math.isfinite(lon_deg) \
            and abs(lat_deg) <= 90.0 and abs(lon_deg) <= 540.0:
        return
    lat_deg, lon_deg = np.asarray(lat_deg, dtype=float), np.asarray(lon_deg, dtype=float)
    if not np.all(np.isfinite(lat_deg)) or not np.all(np.isfinite(lon_deg)):
        raise GeoError(f"{name}: latitude/longitude must be finite, got lat={lat_deg!r} lon={lon_deg!r}")
    if np.any(np.abs(lat_deg) > 90.0):
        raise GeoError(f"{name}: latitude {lat_deg!r} deg is outside [-90, 90]")
    if np.any(np.abs(lon_deg) > 540.0):
        raise GeoError(f"{name}: longitude {lon_deg!r} deg is outside [-540, 540]")


def _check_model(model: str) -> None:
    if model not in MODELS:
        raise GeoError(f"geo model {model!r} is unknown; allowed: {', '.join(MODELS)}")


class _Math:
    """The numpy functions used below, for plain floats (the pilot's and the emulators' hot path)."""

    sin, cos, sqrt, arctan2, hypot = math.sin, math.cos, math.sqrt, math.atan2, math.hypot


def _geodetic_to_ecef(lat_rad: Any, lon_rad: Any, h_m: Any = 0.0, xp: Any = np) -> tuple[Any, Any, Any]:
    sl, cl = xp.sin(lat_rad), xp.cos(lat_rad)
    n = WGS84_A_M / xp.sqrt(1.0 - WGS84_E2 * sl * sl)
    x = (n + h_m) * cl * xp.cos(lon_rad)
    y = (n + h_m) * cl * xp.sin(lon_rad)
    z = (n * (1.0 - WGS84_E2) + h_m) * sl
    return x, y, z


_EP2_B = (WGS84_A_M**2 - WGS84_B_M**2) / WGS84_B_M**2 * WGS84_B_M
"""The second eccentricity squared times b (m): Bowring's constant, as his formula's first product."""
_E2_A = WGS84_E2 * WGS84_A_M
"""e^2 a (m), as Bowring's formula's first product."""


def _ecef_to_geodetic(x: Any, y: Any, z: Any, xp: Any = np) -> tuple[Any, Any, Any]:
    """ECEF (m) to geodetic latitude, longitude (rad) and height (m); Bowring plus Newton refinement."""
    sin, cos, sqrt, atan2 = xp.sin, xp.cos, xp.sqrt, xp.arctan2  # looked up once (the GPS's hot path)
    lon = atan2(y, x)
    p = xp.hypot(x, y)
    theta = atan2(z * WGS84_A_M, p * WGS84_B_M)
    lat = atan2(z + _EP2_B * sin(theta) ** 3, p - _E2_A * cos(theta) ** 3)
    for _ in range(2):  # Bowring is already ~1e-9 m at the surface; two fixed-point steps make it exact
        sl = sin(lat)
        n = WGS84_A_M / sqrt(1.0 - WGS84_E2 * sl * sl)
        lat = atan2(z + WGS84_E2 * n * sl, p)
    sl, cl = sin(lat), cos(lat)
    n = WGS84_A_M / sqrt(1.0 - WGS84_E2 * sl * sl)
    # Height, robust at both the equator and the poles.
    h = p * cl + z * sl - n * (1.0 - WGS84_E2 * sl * sl)
    return lat, lon, h


def _enu_basis(lat0_rad: float, lon0_rad: float) -> tuple[tuple[float, float, float], ...]:
    """The east, north and up unit vectors of the tangent plane, in ECEF."""
    sl, cl = math.sin(lat0_rad), math.cos(lat0_rad)
    so, co = math.sin(lon0_rad), math.cos(lon0_rad)
    return ((-so, co, 0.0), (-sl * co, -sl * so, cl), (cl * co, cl * so, sl))


_Vec3 = tuple[float, float, float]
_Origin = tuple[float, float, tuple[_Vec3, ...], _Vec3]
_ORIGINS: dict[tuple[float, float], _Origin] = {}
_ORIGINS_MAX = 64


def _origin(origin_lat_deg: float, origin_lon_deg: float) -> _Origin:
    """(lat0, lon0 in rad, the ENU basis, the origin in ECEF) of a checked WGS-84 origin, remembered per
    origin: a mission converts every fix around the same one. Zeros are not remembered (0.0 and -0.0 are
    equal keys whose results differ in the sign of a zero), nor unhashable numbers (0-d arrays)."""
    key = (origin_lat_deg, origin_lon_deg)
    try:
        got = _ORIGINS.get(key)
        hashable = True
    except TypeError:
        got, hashable = None, False
    if got is not None:
        return got
    _check_latlon("origin", origin_lat_deg, origin_lon_deg)
    lat0, lon0 = math.radians(origin_lat_deg), math.radians(origin_lon_deg)
    got = (lat0, lon0, _enu_basis(lat0, lon0), _geodetic_to_ecef(lat0, lon0, xp=_Math))
    if hashable and origin_lat_deg != 0.0 and origin_lon_deg != 0.0:
        if len(_ORIGINS) >= _ORIGINS_MAX:
            _ORIGINS.clear()
        _ORIGINS[key] = got
    return got


def latlon_to_enu(
    lat_deg: float | np.ndarray,
    lon_deg: float | np.ndarray,
    origin_lat_deg: float,
    origin_lon_deg: float,
    model: Model = "wgs84",
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """Latitude/longitude (deg) to local ``(east_m, north_m)`` around the origin.

    ``model="wgs84"`` (default): tangent-plane ENU on the WGS-84 ellipsoid.
    ``model="sphere"``: the papers' equirectangular formula with R = 6,371,000 m.
    Raises :class:`GeoError` on a non-finite or out-of-range latitude.
    """
    _check_model(model)
    scalar = _is_scalar(lat_deg, lon_deg)
    _check_latlon("point", lat_deg, lon_deg)
    if model == "sphere":
        _check_latlon("origin", origin_lat_deg, origin_lon_deg)
    else:
        _, lon0, ((ex, ey, ez), (nx, ny, nz), _), (x0, y0, z0) = _origin(origin_lat_deg, origin_lon_deg)
    lat: Any = float(lat_deg) if scalar else np.asarray(lat_deg, dtype=float)
    lon: Any = float(lon_deg) if scalar else np.asarray(lon_deg, dtype=float)
    xp: Any = _Math if scalar else np
    dlon_rad = math.radians(1.0) * ((lon - origin_lon_deg + 180.0) % 360.0 - 180.0)
    if model == "sphere":
        north = SPHERE_R_M * math.radians(1.0) * (lat - origin_lat_deg)
        east = SPHERE_R_M * dlon_rad * math.cos(math.radians(origin_lat_deg))
        return _out(np.asarray(east)), _out(np.asarray(north))
    x, y, z = _geodetic_to_ecef(math.radians(1.0) * lat, lon0 + dlon_rad, xp=xp)
    dx, dy, dz = x - x0, y - y0, z - z0
    east = dx * ex + dy * ey + dz * ez
    north = dx * nx + dy * ny + dz * nz
    if scalar:
        return float(east), float(north)
    return _out(np.asarray(east)), _out(np.asarray(north))


def enu_to_latlon(
    east_m: float | np.ndarray,
    north_m: float | np.ndarray,
    origin_lat_deg: float,
    origin_lon_deg: float,
    model: Model = "wgs84",
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """Local ``(east_m, north_m)`` around the origin to latitude/longitude (deg); inverse of
    :func:`latlon_to_enu` with the same ``model``. Longitude is wrapped into [-180, 180)."""
    _check_model(model)
    if model == "sphere":
        _check_latlon("origin", origin_lat_deg, origin_lon_deg)
    else:
        _, _, ((ex, ey, ez), (nx, ny, nz), (ux, uy, uz)), (x0, y0, z0) = _origin(origin_lat_deg, origin_lon_deg)
    scalar = _is_scalar(east_m, north_m)
    if scalar:
        e: Any = float(east_m)
        n: Any = float(north_m)
        finite = math.isfinite(e) and math.isfinite(n)
    else:
        e, n = np.asarray(east_m, dtype=float), np.asarray(north_m, dtype=float)
        finite = bool(np.all(np.isfinite(e)) and np.all(np.isfinite(n)))
    if not finite:
        raise GeoError(f"enu_to_latlon: east/north must be finite, got east={e!r} north={n!r}")
    xp: Any = _Math if scalar else np
    if model == "sphere":
        lat = origin_lat_deg + math.degrees(1.0) * (n / SPHERE_R_M)
        lon = origin_lon_deg + math.degrees(1.0) * (e / (SPHERE_R_M * math.cos(math.radians(origin_lat_deg))))
        lon = (lon + 180.0) % 360.0 - 180.0
        return (float(lat), float(lon)) if scalar else (_out(np.asarray(lat)), _out(np.asarray(lon)))
    up_m: Any = 0.0 if scalar else np.zeros_like(e + n)

    def point(up: Any) -> tuple[Any, Any, Any]:
        return (x0 + e * ex + n * nx + up * ux, y0 + e * ey + n * ny + up * uy, z0 + e * ez + n * nz + up * uz)

    sin, cos = xp.sin, xp.cos
    for _ in range(6):  # Newton on the up offset so that the point lies on the ellipsoid (h = 0)
        lat, lon, h = _ecef_to_geodetic(*point(up_m), xp=xp)
        # dh/du = the dot product of the local normal with the origin's up axis
        cos_lat = cos(lat)
        up_m = up_m - h / (cos_lat * cos(lon) * ux + cos_lat * sin(lon) * uy + sin(lat) * uz)
        if (abs(h) < 1e-7) if scalar else bool(np.all(np.abs(h) < 1e-7)):
            break
    lat, lon, _ = _ecef_to_geodetic(*point(up_m), xp=xp)
    lat_deg, lon_deg = math.degrees(1.0) * lat, (math.degrees(1.0) * lon + 180.0) % 360.0 - 180.0
    if scalar:
        return float(lat_deg), float(lon_deg)
    return _out(np.asarray(lat_deg)), _out(np.asarray(lon_deg))


def distance_m(lat1_deg: float, lon1_deg: float, lat2_deg: float, lon2_deg: float) -> float:
    """Great-circle (haversine) distance between two points on the mean sphere, in metres."""
    p1, p2 = math.radians(lat1_deg), math.radians(lat2_deg)
    dp, dl = p2 - p1, math.radians(lon2_deg - lon1_deg)
    a = math.sin(dp / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    return 2.0 * SPHERE_R_M * math.asin(min(1.0, math.sqrt(a)))
