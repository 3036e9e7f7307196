"""A field loaded into memory: a regular lat/lon grid over a time axis, sampled at N boats per call.

:class:`FieldGrid` holds the window a mission needs as one float64 array ``values[t, lat, lon, c]``
(SI; wind and current components east, north in m/s; waves height m, period s, and the unit vector
of the direction they travel TO, east and north). Sampling is bilinear in space and linear in time, in
one numba kernel that also maps the boats' ENU positions (m, the mission's tangent plane) to latitude
and longitude through :class:`GeoTable`: a table of :func:`sail_msgs_py.geo.enu_to_latlon` on a
regular ENU grid, bilinearly interpolated (exact at the table nodes; the error of the bilinear step
is about ``h^2 / (8 R)``, under a metre at the default 5 km spacing). Longitudes are continuous: the
grid's run upwards from ``lon0_deg`` and a query longitude is taken modulo 360 into that run, so a
window across the antimeridian or across 0 deg is one block.

A point outside the table, the grid or the time axis is never clamped: the kernel reports the first
such boat and :meth:`FieldGrid.sample_enu` raises :class:`~sail_sim.fields.errors.OutOfDomainError`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

import numpy as np

from sail_msgs_py.geo import Model, enu_to_latlon
from sail_sim.fields.errors import OutOfDomainError
from sail_sim.jit import njit

OUTSIDE_TABLE = -1
OUTSIDE_TIME = -2
OUTSIDE_GRID = -3
NO_DATA = -4


@dataclass(frozen=True)
class GeoTable:
    """Latitude and longitude (deg) on a regular ENU grid (m) around the mission origin."""

    e0_m: float
    de_m: float
    n0_m: float
    dn_m: float
    lat_deg: np.ndarray
    """(n_north, n_east)."""
    lon_deg: np.ndarray
    """(n_north, n_east), continuous (no jump at +-180)."""

    @classmethod
    def build(cls, east_min_m: float, east_max_m: float, north_min_m: float, north_max_m: float,
              origin_lat_deg: float, origin_lon_deg: float, geo_model: str = "wgs84",
              spacing_m: float = 5000.0) -> GeoTable:
        """The table over an ENU box (widened to whole cells), with the contract's conversion."""
        ne = max(2, math.ceil((east_max_m - east_min_m) / spacing_m) + 1)
        nn = max(2, math.ceil((north_max_m - north_min_m) / spacing_m) + 1)
        de = max((east_max_m - east_min_m) / (ne - 1), 1.0)
        dn = max((north_max_m - north_min_m) / (nn - 1), 1.0)
        e = east_min_m + de * np.arange(ne)
        n = north_min_m + dn * np.arange(nn)
        ee, nn_ = np.meshgrid(e, n)
        lat, lon = enu_to_latlon(ee.ravel(), nn_.ravel(), origin_lat_deg, origin_lon_deg,
                                 cast(Model, geo_model))
        lon_c = origin_lon_deg + (np.asarray(lon) - origin_lon_deg + 180.0) % 360.0 - 180.0
        lat_t = np.ascontiguousarray(np.asarray(lat).reshape(ee.shape))
        return cls(float(east_min_m), float(de), float(north_min_m), float(dn), lat_t,
                   np.ascontiguousarray(lon_c.reshape(ee.shape)))


@njit(cache=True)
def _bilinear(tab: np.ndarray, i: int, j: int, fy: float, fx: float) -> float:
    return float((1.0 - fy) * ((1.0 - fx) * tab[i, j] + fx * tab[i, j + 1])
                 + fy * ((1.0 - fx) * tab[i + 1, j] + fx * tab[i + 1, j + 1]))


@njit(cache=True)
def sample_kernel(t_s: float, east_m: np.ndarray, north_m: np.ndarray, out: np.ndarray, where: np.ndarray,
                  values: np.ndarray, times_s: np.ndarray, geom: np.ndarray, tab_lat: np.ndarray,
                  tab_lon: np.ndarray) -> int:
    """Bilinear-in-space, linear-in-time sample of ``values`` at N ENU points into ``out`` (N, C).

    ``geom`` = [lat0, dlat, lon0, dlon] of the grid (deg) and [e0, de, n0, dn] of the table (m).
    Returns -1 when every point is inside; else the index of the first bad point, with its reason
    code (``OUTSIDE_*`` or ``NO_DATA``) and latitude/longitude in ``where[0:3]``.
    """
    lat0, dlat, lon0, dlon = geom[0], geom[1], geom[2], geom[3]
    e0, de, n0, dn = geom[4], geom[5], geom[6], geom[7]
    nt, ny, nx, nc = values.shape
    # time: one bracket for every boat
    if nt == 1:
        k = 0
        ft = 0.0
    else:
        if t_s < times_s[0] or t_s > times_s[nt - 1]:
            where[0] = OUTSIDE_TIME
            where[1] = math.nan
            where[2] = math.nan
            return 0
        k = int(np.searchsorted(times_s, t_s, side="right")) - 1
        if k >= nt - 1:
            k = nt - 2
        ft = (t_s - times_s[k]) / (times_s[k + 1] - times_s[k])
    tny, tnx = tab_lat.shape
    for b in range(east_m.shape[0]):
        x = (east_m[b] - e0) / de
        y = (north_m[b] - n0) / dn
        if not (0.0 <= x <= tnx - 1 and 0.0 <= y <= tny - 1):
            where[0] = OUTSIDE_TABLE
            where[1] = math.nan
            where[2] = math.nan
            return b
        j = min(int(x), tnx - 2)
        i = min(int(y), tny - 2)
        lat = _bilinear(tab_lat, i, j, y - i, x - j)
        lon = _bilinear(tab_lon, i, j, y - i, x - j)
        gy = (lat - lat0) / dlat
        gx = ((lon - lon0) % 360.0) / dlon
        if not (0.0 <= gy <= ny - 1 and 0.0 <= gx <= nx - 1):
            where[0] = OUTSIDE_GRID
            where[1] = lat
            where[2] = lon
            return b
        gj = min(int(gx), nx - 2) if nx > 1 else 0
        gi = min(int(gy), ny - 2) if ny > 1 else 0
        fx = gx - gj
        fy = gy - gi
        for c in range(nc):
            acc = 0.0
            for kk in range(2 if nt > 1 else 1):
                w_t = (1.0 - ft) if kk == 0 else ft
                v = values[k + kk]
                acc += w_t * ((1.0 - fy) * ((1.0 - fx) * v[gi, gj, c] + fx * v[gi, gj + 1, c])
                              + fy * ((1.0 - fx) * v[gi + 1, gj, c] + fx * v[gi + 1, gj + 1, c]))
            if acc != acc:  # NaN: a cell without data (land)
                where[0] = NO_DATA
                where[1] = lat
                where[2] = lon
                return b
            out[b, c] = acc
    return -1


@dataclass
class FieldGrid:
    """The loaded window of one field file (see the module docstring)."""

    path: str
    variables: tuple[str, ...]
    lat0_deg: float
    dlat_deg: float
    lon0_deg: float
    dlon_deg: float
    times_s: np.ndarray
    """(nt,) seconds from the mission's start_time; one entry = steady field."""
    values: np.ndarray
    """(nt, nlat, nlon, C) float64, SI."""
    start_time: np.datetime64
    geo: GeoTable | None = None

    def __post_init__(self) -> None:
        self.values = np.ascontiguousarray(self.values, dtype=np.float64)
        self.times_s = np.ascontiguousarray(self.times_s, dtype=np.float64)
        self._where = np.zeros(3)
        self._args: tuple[np.ndarray, ...] | None = None

    @property
    def n_components(self) -> int:
        return int(self.values.shape[3])

    def lat_deg(self) -> np.ndarray:
        return self.lat0_deg + self.dlat_deg * np.arange(self.values.shape[1])

    def lon_deg(self) -> np.ndarray:
        return self.lon0_deg + self.dlon_deg * np.arange(self.values.shape[2])

    def time_label(self, t_s: float) -> str:
        """ISO 8601 UTC of mission time ``t_s``."""
        return str(self.start_time + np.timedelta64(round(t_s * 1000.0), "ms"))[:19] + "Z"

    def sample_enu(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray,
                   out: np.ndarray | None = None) -> np.ndarray:
        """The field (N, C) at N ENU positions (m) and mission time ``t_s`` (s); raises
        :class:`OutOfDomainError` naming the boat, position and time when one is outside or on NaN."""
        if self._args is None:
            g = self.geo
            assert g is not None, "FieldGrid.geo must be set before sampling"
            geom = np.array([self.lat0_deg, self.dlat_deg, self.lon0_deg, self.dlon_deg, g.e0_m, g.de_m, g.n0_m,
                             g.dn_m])
            self._args = (self.values, self.times_s, geom, g.lat_deg, g.lon_deg)
        e = east_m if isinstance(east_m, np.ndarray) and east_m.dtype == np.float64 else np.asarray(east_m, float)
        n = north_m if isinstance(north_m, np.ndarray) and north_m.dtype == np.float64 else np.asarray(north_m, float)
        if out is None:
            out = np.empty((e.shape[0], self.n_components))
        bad = sample_kernel(float(t_s), e, n, out, self._where, *self._args)
        if bad >= 0:
            raise OutOfDomainError(self._describe(bad, t_s, float(e[bad]), float(n[bad])))
        return out

    def _describe(self, b: int, t_s: float, e: float, n: float) -> str:
        code, lat, lon = int(self._where[0]), float(self._where[1]), float(self._where[2])
        when = f"at t = {t_s:.1f} s ({self.time_label(t_s)})"
        var = "/".join(self.variables)
        if code == OUTSIDE_TIME:
            return (f"{self.path}: {var}: mission time {when} is outside the loaded time span "
                    f"{self.time_label(float(self.times_s[0]))} .. {self.time_label(float(self.times_s[-1]))}")
        if code == NO_DATA:
            return (f"{self.path}: {var}: boat {b} reached a cell without data (NaN) at lat {lat:.4f}, "
                    f"lon {lon:.4f} {when}")
        lat_hi = self.lat0_deg + self.dlat_deg * (self.values.shape[1] - 1)
        lon_hi = self.lon0_deg + self.dlon_deg * (self.values.shape[2] - 1)
        pos = f"east {e:.0f} m, north {n:.0f} m" + ("" if math.isnan(lat) else f" (lat {lat:.4f}, lon {lon:.4f})")
        return (f"{self.path}: {var}: boat {b} sailed out of the loaded field area (lat {self.lat0_deg:g}..{lat_hi:g}, "
                f"lon {self.lon0_deg:g}..{lon_hi:g}) at {pos} {when}")
