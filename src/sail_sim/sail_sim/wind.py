"""True-wind fields (world ENU, m/s, the velocity the air moves with): constant, gusts and station records.

- :class:`ConstantWind`: one vector everywhere.
- :class:`StationWind`: records of several anemometers (paper 2 uses four: three
  on a circle around the area and one at its centre), read from a CSV with the
  columns ``t_s, station, east_m, north_m, speed_mps, from_deg``. Each station's
  record is interpolated linearly in time (held constant outside its span), as a
  velocity vector (never as an angle, so no wrap-around trouble); the stations are
  then blended in space by inverse-distance weighting (power 2; a point on a
  station gets that station's value).
- :class:`GaussMarkovGusts`: first-order Gauss-Markov (Ornstein-Uhlenbeck)
  fluctuations of the speed (m/s) and direction (rad), each with its own standard
  deviation and correlation time, spatially uniform. The processes live on a fixed
  internal time grid and are drawn chunk by chunk, in order, from a seeded
  generator with the exact discretisation
  ``x[k+1] = x[k] exp(-h/tau) + sigma sqrt(1 - exp(-2h/tau)) xi``, then
  interpolated linearly: the value at a time never depends on how often, or in
  what order, the field is sampled.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np

from sail_msgs_py.frames import wind_from_deg_to_enu
from sail_sim.env_config import WIND_SPEED
from sail_sim.errors import EnvironmentConfigError
from sail_sim.jit import njit

CHUNK = 4096
"""Grid points drawn at a time by :class:`GaussMarkovGusts`."""


@dataclass(frozen=True)
class ConstantWind:
    """A uniform, steady wind: ENU velocity (m/s)."""

    ve_mps: float = 0.0
    vn_mps: float = 0.0

    def velocity(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray) -> np.ndarray:
        out = np.empty((np.shape(east_m)[0], 2))
        out[:, 0] = self.ve_mps
        out[:, 1] = self.vn_mps
        return out


def inverse_distance_weights(east_m: np.ndarray, north_m: np.ndarray, st_e: np.ndarray, st_n: np.ndarray,
                             nearest: int | None = None, power: float = 2.0) -> np.ndarray:
    """(N, S) inverse-distance weights of S stations at N points, rows summing to 1.

    With ``nearest`` = k only the k closest stations get a weight. A point within
    1 mm of a station takes that station alone.
    """
    d = np.hypot(np.asarray(east_m)[:, None] - st_e[None, :], np.asarray(north_m)[:, None] - st_n[None, :])
    w = 1.0 / np.maximum(d, 1e-3) ** power
    if nearest is not None and nearest < st_e.size:
        far = np.argsort(d, axis=1)[:, nearest:]
        np.put_along_axis(w, far, 0.0, axis=1)
    weights: np.ndarray = w / w.sum(axis=1, keepdims=True)
    return weights


@dataclass
class StationWind:
    """Anemometer records interpolated in time (per station) and space (inverse distance)."""

    names: list[str]
    east_m: np.ndarray
    north_m: np.ndarray
    times_s: list[np.ndarray]
    ve_mps: list[np.ndarray]
    vn_mps: list[np.ndarray]

    @classmethod
    def from_csv(cls, path: str | Path) -> StationWind:
        """Read ``t_s, station, east_m, north_m, speed_mps, from_deg`` rows; errors name the file and line."""
        p = Path(path)
        need = ("t_s", "station", "east_m", "north_m", "speed_mps", "from_deg")
        try:
            with p.open(newline="", encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
                header = rows[0].keys() if rows else []
        except OSError as exc:
            raise EnvironmentConfigError(f"wind.stations_csv: cannot read {p}: {exc}") from exc
        missing = [c for c in need if c not in header]
        if not rows or missing:
            raise EnvironmentConfigError(
                f"wind.stations_csv {p}: needs a header with {', '.join(need)} and at least one row"
                + (f"; missing {', '.join(missing)}" if missing else ""))
        data: dict[str, list[tuple[float, float, float, float, float]]] = {}
        for i, row in enumerate(rows, start=2):
            try:
                vals = tuple(float(row[c]) for c in ("t_s", "east_m", "north_m", "speed_mps", "from_deg"))
            except (TypeError, ValueError) as exc:
                raise EnvironmentConfigError(f"wind.stations_csv {p} line {i}: not a number ({exc})") from exc
            if not all(math.isfinite(v) for v in vals):
                raise EnvironmentConfigError(
                    f"wind.stations_csv {p} line {i}: values must be finite, got {vals}")
            WIND_SPEED.check(vals[3], f"line {i}.speed_mps", EnvironmentConfigError, str(p))
            data.setdefault(row["station"], []).append(vals)  # type: ignore[arg-type]
        names = sorted(data)
        st_e, st_n, ts, ves, vns = [], [], [], [], []
        for name in names:
            rec = np.array(sorted(data[name]))
            if np.any(np.diff(rec[:, 0]) <= 0.0):
                raise EnvironmentConfigError(f"wind.stations_csv {p}: station {name!r} repeats a time stamp")
            st_e.append(float(np.mean(rec[:, 1])))
            st_n.append(float(np.mean(rec[:, 2])))
            ve, vn = wind_from_deg_to_enu(rec[:, 4], rec[:, 3])
            ts.append(rec[:, 0])
            ves.append(np.asarray(ve))
            vns.append(np.asarray(vn))
        return cls(names, np.array(st_e), np.array(st_n), ts, ves, vns)

    def velocity(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray) -> np.ndarray:
        at_e = np.array([np.interp(t_s, t, v) for t, v in zip(self.times_s, self.ve_mps, strict=True)])
        at_n = np.array([np.interp(t_s, t, v) for t, v in zip(self.times_s, self.vn_mps, strict=True)])
        w = inverse_distance_weights(east_m, north_m, self.east_m, self.north_m)
        return np.stack([w @ at_e, w @ at_n], axis=1)


@njit(cache=True)
def apply_gust(base: np.ndarray, gust_speed_mps: float, gust_dir_rad: float, out: np.ndarray) -> None:
    """Gusted wind (N, 2) into ``out``: speed ``max(|w| + g_s, 0)``, direction turned CCW by ``g_d``."""
    c = math.cos(gust_dir_rad)
    s = math.sin(gust_dir_rad)
    for i in range(base.shape[0]):
        we = base[i, 0]
        wn = base[i, 1]
        sp = math.sqrt(we * we + wn * wn)
        scale = max(sp + gust_speed_mps, 0.0) / sp if sp > 1e-9 else 0.0
        out[i, 0] = scale * (c * we - s * wn)
        out[i, 1] = scale * (s * we + c * wn)


@dataclass
class GaussMarkovGusts:
    """Spatially uniform Gauss-Markov gusts in speed (m/s) and direction (rad) on a fixed time grid."""

    speed_sigma_mps: float
    speed_tau_s: float
    dir_sigma_rad: float
    dir_tau_s: float
    seed: int
    grid_dt_s: float = 0.1
    _speed: list[float] = field(default_factory=list, repr=False)
    _dir: list[float] = field(default_factory=list, repr=False)
    _rng: np.random.Generator | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for name in ("speed_tau_s", "dir_tau_s", "grid_dt_s"):
            if not getattr(self, name) > 0.0:
                raise EnvironmentConfigError(f"wind.gusts.{name} must be > 0, got {getattr(self, name)}")
        for name in ("speed_sigma_mps", "dir_sigma_rad"):
            if not getattr(self, name) >= 0.0:
                raise EnvironmentConfigError(f"wind.gusts.{name} must be >= 0, got {getattr(self, name)}")
        self._rng = np.random.default_rng([int(self.seed), 0x6A57])
        # the grid as arrays too (for the compiled loops): views of buffers that double when full, so that
        # drawing further costs the new points only (a copy of the whole grid per chunk grew with the run)
        self._buf_s = np.zeros(0)
        self._buf_d = np.zeros(0)
        self._arr_s = self._buf_s
        self._arr_d = self._buf_d
        # stationary start: the first grid value is drawn from the process's own distribution
        first = self._rng.standard_normal(2)
        self._speed = [float(self.speed_sigma_mps * first[0])]
        self._dir = [float(self.dir_sigma_rad * first[1])]

    @staticmethod
    def _ou(x0: float, xi: list[float], h: float, tau: float, sigma: float) -> list[float]:
        """The process from ``x0`` driven by the unit normal draws ``xi``: ``x <- a x + b xi`` (floats: the
        same double operations as on numpy scalars)."""
        a = math.exp(-h / tau)
        b = sigma * math.sqrt(1.0 - a * a)
        out: list[float] = []
        append = out.append
        x = x0
        for e in xi:
            x = a * x + b * e
            append(x)
        return out

    def _extend_to(self, k: int) -> None:
        assert self._rng is not None
        n0 = self._arr_s.size
        while len(self._speed) <= k + 1:
            xi = self._rng.standard_normal((2, CHUNK))
            self._speed.extend(self._ou(self._speed[-1], xi[0].tolist(), self.grid_dt_s, self.speed_tau_s,
                                        self.speed_sigma_mps))
            self._dir.extend(self._ou(self._dir[-1], xi[1].tolist(), self.grid_dt_s, self.dir_tau_s,
                                      self.dir_sigma_rad))
        n = len(self._speed)
        if n > self._buf_s.size:
            cap = max(n, 2 * self._buf_s.size)
            for name in ("_buf_s", "_buf_d"):
                grown = np.empty(cap)
                grown[:n0] = getattr(self, name)[:n0]
                setattr(self, name, grown)
        self._buf_s[n0:n] = self._speed[n0:n]
        self._buf_d[n0:n] = self._dir[n0:n]
        self._arr_s = self._buf_s[:n]
        self._arr_d = self._buf_d[:n]

    def at(self, t_s: float) -> tuple[float, float]:
        """Gust ``(speed_mps, direction_rad)`` at time ``t_s`` >= 0 (direction CCW, ENU sense)."""
        x = max(t_s, 0.0) / self.grid_dt_s
        k = int(x)
        if k + 1 >= self._arr_s.size:
            self._extend_to(k)
        f = x - k
        s, d = self._speed, self._dir  # the grid as floats (the arrays hold the same values)
        return float(s[k] * (1.0 - f) + s[k + 1] * f), float(d[k] * (1.0 - f) + d[k + 1] * f)

    def grid_until(self, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        """The speed (m/s) and direction (rad) grids, drawn far enough for :meth:`at` up to ``t_s``.

        For compiled loops that interpolate the grid themselves (:func:`sail_sim.advance.rk4_advance`):
        drawing further ahead changes no value (the grid is drawn chunk by chunk, in order).
        """
        k = int(max(t_s, 0.0) / self.grid_dt_s) + 1
        if k + 1 >= self._arr_s.size:
            self._extend_to(k)
        return self._arr_s, self._arr_d

    def apply(self, t_s: float, wind_enu: np.ndarray) -> np.ndarray:
        """Add the gust to base wind vectors (N, 2) (see :func:`apply_gust`)."""
        gs, gd = self.at(t_s)
        out = np.empty((wind_enu.shape[0], 2))
        apply_gust(np.ascontiguousarray(wind_enu, dtype=float), gs, gd, out)
        return out


class VelocityField(Protocol):
    """Any base wind that gives ENU velocities (m/s) at N positions (e.g. a field file's wind)."""

    def velocity(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray) -> np.ndarray: ...


@dataclass
class WindField:
    """A base wind (constant, stations or a field file) plus optional gusts."""

    base: ConstantWind | StationWind | VelocityField
    gusts: GaussMarkovGusts | None = None

    def velocity(self, t_s: float, east_m: Sequence[float] | np.ndarray, north_m: Sequence[float] | np.ndarray
                 ) -> np.ndarray:
        """True wind ENU velocity (m/s) at N positions: (N, 2)."""
        e = np.atleast_1d(np.asarray(east_m, dtype=float))
        n = np.atleast_1d(np.asarray(north_m, dtype=float))
        w = self.base.velocity(t_s, e, n)
        return self.gusts.apply(t_s, w) if self.gusts is not None else w
