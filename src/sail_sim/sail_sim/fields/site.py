"""Where and when a mission sails, as the field sources need it: origin, start time, duration, track.

The track is the start and the marks in order (ENU, m). :meth:`FieldSite.points` densifies it into
lat/lon points every few kilometres with the mission time at which the straight-line track would be
there (the field's domain, time span and NaN checks run on these); :meth:`FieldSite.window` is the
area around it (``margin_deg`` on every side) that is loaded, and the ENU box of the geo table.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from sail_msgs_py.geo import Model, enu_to_latlon, latlon_to_enu
from sail_sim.fields.errors import FieldFileError

TRACK_STEP_M = 2000.0


def parse_time(value: object, where: str) -> np.datetime64:
    """An ISO 8601 UTC instant (``2026-01-10T00:00:00Z``) as datetime64[ns]."""
    s = str(value).strip()
    if s.endswith("Z"):
        s = s[:-1]
    try:
        t: np.datetime64 = np.datetime64(s, "ns")
    except ValueError:
        t = np.datetime64("NaT", "ns")
    if np.isnat(t):
        raise FieldFileError(f"{where}: {value!r} must be an ISO 8601 UTC time such as 2026-01-10T00:00:00Z")
    return t


@dataclass(frozen=True)
class FieldSite:
    """The mission's origin (deg), geo model, start time (t = 0), duration (s) and track (ENU, m)."""

    origin_lat_deg: float
    origin_lon_deg: float
    geo_model: str
    duration_s: float
    track_enu_m: tuple[tuple[float, float], ...]

    def points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(east_m, north_m, lat_deg, lon_deg (continuous), t_s) along the track, every TRACK_STEP_M."""
        pts = np.asarray(self.track_enu_m, dtype=float).reshape(-1, 2)
        segs = [pts[:1]]
        for a, b in itertools.pairwise(pts):
            n = max(1, math.ceil(float(np.hypot(*(b - a))) / TRACK_STEP_M))
            f = np.arange(1, n + 1)[:, None] / n
            segs.append(a + f * (b - a))
        p = np.concatenate(segs)
        d = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
        t = self.duration_s * (d / d[-1] if d[-1] > 0.0 else np.zeros_like(d))
        lat, lon = enu_to_latlon(p[:, 0], p[:, 1], self.origin_lat_deg, self.origin_lon_deg,
                                 cast(Model, self.geo_model))
        lon_c = self.origin_lon_deg + (np.asarray(lon) - self.origin_lon_deg + 180.0) % 360.0 - 180.0
        return p[:, 0], p[:, 1], np.asarray(lat), lon_c, t

    def window(self, margin_deg: float) -> tuple[tuple[float, float], tuple[float, float],
                                                 tuple[float, float, float, float]]:
        """Lat range, lon range (continuous) and ENU box (e_min, e_max, n_min, n_max) of the loaded area."""
        _, _, lat, lon, _ = self.points()
        lat_r = (max(float(lat.min()) - margin_deg, -89.9), min(float(lat.max()) + margin_deg, 89.9))
        lon_r = (float(lon.min()) - margin_deg, float(lon.max()) + margin_deg)
        corners_lat = np.array([lat_r[0], lat_r[0], lat_r[1], lat_r[1], lat_r[0], lat_r[1]])
        mid = 0.5 * (lon_r[0] + lon_r[1])
        corners_lon = np.array([lon_r[0], lon_r[1], lon_r[0], lon_r[1], mid, mid])
        e, n = latlon_to_enu(corners_lat, (corners_lon + 180.0) % 360.0 - 180.0, self.origin_lat_deg,
                             self.origin_lon_deg, cast(Model, self.geo_model))
        # the table only needs to cover where the lat/lon window is; its inner box in ENU
        e, n = np.asarray(e), np.asarray(n)
        box = (float(np.sort(e)[1]), float(np.sort(e)[-2]), float(n.min()), float(n.max()))
        return lat_r, lon_r, box


def site_from_track(origin_lat_deg: float, origin_lon_deg: float, geo_model: str, duration_s: float,
                    track_enu_m: Sequence[tuple[float, float]]) -> FieldSite:
    return FieldSite(float(origin_lat_deg), float(origin_lon_deg), str(geo_model), float(duration_s),
                     tuple((float(e), float(n)) for e, n in track_enu_m))
