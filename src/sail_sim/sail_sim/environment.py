"""The environment a simulation runs in: wind, current and waves, built from plain dicts.

The mission file holds these dicts; :func:`environment_from_config` validates them
against the declarations of :mod:`sail_sim.env_config` (plausible ranges: wind <= 60 m/s,
current <= 5 m/s, wave height <= 30 m; errors ``file: wind.speed_mps: value: what is allowed``)
and builds an :class:`Environment`. User-facing directions use compass degrees (clockwise from
north) at this edge only: the wind ``from_deg`` (where it blows from), the current
``to_deg`` (where it flows to), the waves ``to_deg`` or ``from_deg``. Inside, all
vectors are ENU velocities in m/s (DESIGN section 3).

Configuration (every section optional; absent means calm)::

    wind:                     # either from_deg + speed_mps, or stations_csv
      from_deg: 150
      speed_mps: 5.0
      stations_csv: wind.csv  # columns t_s, station, east_m, north_m, speed_mps, from_deg
      gusts: {speed_sigma_mps: 0.8, speed_tau_s: 20, dir_sigma_deg: 8, dir_tau_s: 60, grid_dt_s: 0.1}
    current:                  # either to_deg + speed_mps, or stations
      to_deg: 90
      speed_mps: 0.3
      stations: [{east_m: 0, north_m: 0, to_deg: 90, speed_mps: 0.3}, ...]
      nearest: 2
    waves: {height_m: 0.3, period_s: 3.5, from_deg: 150, phase_deg: 0, depth_m: null}

Met-ocean field files (DESIGN section 6; :mod:`sail_sim.fields`) replace the constant values::

    start_time: 2026-01-10T00:00:00Z    # t = 0 on the files' time axis (ISO 8601 UTC)
    wind: {file: wind.grib2, margin_deg: 1.0, gusts: {...}}   # GRIB2 10 m u/v (or NetCDF)
    current: {file: current.nc, margin_deg: 1.0}              # NetCDF, CF names (or GRIB2)
    waves: {file: waves.grib2, update_s: 60, depth_m: null}   # swh/mwp/mwd or VHM0/VTPK/VMDR

They need the mission's site (origin, track, duration: ``site``), only the window around the track is
loaded (``margin_deg`` on each side), and the gusts stay a seeded process on top of the file's wind.

The gusts are seeded by ``seed``; the same seed gives the same wind at the same
time, however the field is sampled.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sail_msgs_py.frames import heading_deg_to_yaw_enu, wind_from_deg_to_enu
from sail_msgs_py.validation import from_mapping, join_path
from sail_sim.current import StationCurrent, UniformCurrent
from sail_sim.env_config import (
    CurrentConfig,
    CurrentStationConfig,
    EnvironmentConfig,
    GustsConfig,
    WavesConfig,
    WindConfig,
    resolve_path,
)
from sail_sim.errors import EnvironmentConfigError
from sail_sim.fields.seam import FieldCurrent, FieldWaves, FieldWind, field_source
from sail_sim.fields.site import FieldSite
from sail_sim.waves import AiryWave
from sail_sim.wind import ConstantWind, GaussMarkovGusts, StationWind, WindField

_FieldContext = tuple[FieldSite | None, Any]
"""What field files need besides their own keys: the mission's site and environment.start_time."""


@dataclass(frozen=True)
class EnvSample:
    """The environment at N positions and one time (ENU, m/s)."""

    wind_enu_mps: np.ndarray
    """True wind velocity (N, 2)."""
    current_enu_mps: np.ndarray
    """Current velocity (N, 2)."""
    wave: AiryWave
    """The wave train; its kernel vector is ``wave.as_vector()``."""


@dataclass
class Environment:
    """Wind, current and waves. :meth:`sample` is deterministic in (seed, t, position)."""

    wind: WindField = field(default_factory=lambda: WindField(ConstantWind()))
    current: UniformCurrent | StationCurrent | FieldCurrent = field(default_factory=UniformCurrent)
    wave: AiryWave = field(default_factory=AiryWave)
    wave_field: FieldWaves | None = None
    """Waves from a file: the simulator takes its wave train from ``wave_field.wave_at`` every step."""

    @property
    def wave_vector(self) -> np.ndarray:
        """The wave train as the kernels take it (:meth:`sail_sim.waves.AiryWave.as_vector`)."""
        return self.wave.as_vector()

    def sample(self, t_s: float, east_m: np.ndarray | float, north_m: np.ndarray | float) -> EnvSample:
        """Wind and current at N ENU positions (m) at time ``t_s`` (s), plus the wave train."""
        e = np.atleast_1d(np.asarray(east_m, dtype=float))
        n = np.atleast_1d(np.asarray(north_m, dtype=float))
        return EnvSample(self.wind.velocity(t_s, e, n), self.current.velocity(t_s, e, n), self.wave)


def _wind(cfg: Any, seed: int, base_dir: Path | None, source: str, path: str, ctx: _FieldContext) -> WindField:
    w = from_mapping(WindConfig, cfg, path, source)
    base: ConstantWind | StationWind | FieldWind
    if w.file:
        base = field_source("wind", resolve_path(w.file, base_dir), *ctx, w.margin_deg)  # type: ignore[assignment]
    elif w.stations_csv:
        base = StationWind.from_csv(resolve_path(w.stations_csv, base_dir))
    else:
        assert w.from_deg is not None and w.speed_mps is not None  # WindConfig.check
        ve, vn = wind_from_deg_to_enu(w.from_deg, w.speed_mps)
        base = ConstantWind(float(ve), float(vn))
    gusts = None
    if w.gusts is not None:
        g = from_mapping(GustsConfig, w.gusts, f"{path}.gusts", source)
        gusts = GaussMarkovGusts(
            speed_sigma_mps=g.speed_sigma_mps, speed_tau_s=g.speed_tau_s,
            # compass degrees turn clockwise; ENU angles counter-clockwise
            dir_sigma_rad=math.radians(g.dir_sigma_deg), dir_tau_s=g.dir_tau_s, seed=seed, grid_dt_s=g.grid_dt_s,
        )
    return WindField(base, gusts)


def _current(cfg: Any, source: str, path: str, base_dir: Path | None, ctx: _FieldContext
             ) -> UniformCurrent | StationCurrent | FieldCurrent:
    c = from_mapping(CurrentConfig, cfg, path, source)
    if c.file:
        return field_source("current", resolve_path(c.file, base_dir), *ctx, c.margin_deg)  # type: ignore[return-value]
    if c.stations is not None:
        rows = []
        for i, s in enumerate(c.stations):
            st = from_mapping(CurrentStationConfig, s, f"{path}.stations[{i}]", source)
            ve, vn = _to_vec(st.to_deg, st.speed_mps)
            rows.append((st.east_m, st.north_m, ve, vn))
        a = np.array(rows)
        return StationCurrent(a[:, 0], a[:, 1], a[:, 2], a[:, 3], nearest=c.nearest)
    if c.to_deg is None or c.speed_mps is None:
        return UniformCurrent()
    ve, vn = _to_vec(c.to_deg, c.speed_mps)
    return UniformCurrent(ve, vn)


def _to_vec(to_deg: float, speed_mps: float) -> tuple[float, float]:
    """A flow going TO compass ``to_deg`` at ``speed_mps``: ENU (m/s)."""
    ve, vn = wind_from_deg_to_enu(to_deg + 180.0, speed_mps)
    return float(ve), float(vn)


def _waves(cfg: Any, source: str, path: str) -> AiryWave:
    w = from_mapping(WavesConfig, cfg, path, source)
    if w.height_m == 0.0:
        return AiryWave()
    assert w.period_s is not None  # WavesConfig.check
    to_deg = w.to_deg if w.to_deg is not None else float(w.from_deg or 0.0) + 180.0
    wave = AiryWave(height_m=w.height_m, period_s=w.period_s, to_enu_rad=float(heading_deg_to_yaw_enu(to_deg)),
                    phase_rad=math.radians(w.phase_deg), depth_m=w.depth_m)
    steep = w.height_m / wave.wavelength_m
    if steep > 1.0 / 7.0:
        raise EnvironmentConfigError(
            source=source, path=f"{path}.height_m", value=w.height_m,
            allowed=f"at most 1/7 of the wavelength {wave.wavelength_m:.2f} m (the breaking limit)")
    return wave


def with_absolute_paths(cfg: Mapping[str, Any] | None, base_dir: str | Path | None) -> dict[str, Any]:
    """A copy of the environment mapping whose file paths (``file``, ``stations_csv``) are absolute, so
    that it can be written anywhere (``sailbot run`` writes it into the run folder)."""
    out: dict[str, Any] = {k: (dict(v) if isinstance(v, Mapping) else v) for k, v in (cfg or {}).items()}
    for section in out.values():
        if isinstance(section, dict):
            for key in ("file", "stations_csv"):
                if isinstance(section.get(key), str) and section[key]:
                    section[key] = str(resolve_path(section[key], base_dir).resolve())
    return out


def environment_from_config(cfg: Mapping[str, Any] | None, seed: int = 0, base_dir: str | Path | None = None,
                            site: FieldSite | None = None, source: str = "", path: str = "") -> Environment:
    """Build an :class:`Environment` from a plain dict (see the module docstring); ``seed`` drives the gusts.

    ``base_dir`` resolves relative paths (``wind.stations_csv``, field ``file`` keys: the mission file's
    folder); ``site`` (origin, duration, track) is needed by field files. Every value is
    checked against its declaration in :mod:`sail_sim.env_config` (plausible ranges); errors read
    ``source: path.wind.speed_mps: value: what is allowed`` (``source``: the file, ``path``: where the
    mapping sits in it, e.g. ``environment``).
    """
    top = from_mapping(EnvironmentConfig, cfg or {}, path, source)

    def at(key: str) -> str:
        return join_path(path, key)

    bd = Path(base_dir) if base_dir is not None else None
    ctx: _FieldContext = (site, top.start_time or None)
    wave, wave_field = AiryWave(), None
    if top.waves is not None:
        wv = from_mapping(WavesConfig, top.waves, at("waves"), source)
        if wv.file:
            wave_field = field_source("waves", resolve_path(wv.file, bd), *ctx, wv.margin_deg, wv.update_s, wv.depth_m)
        else:
            wave = _waves(top.waves, source, at("waves"))
    return Environment(
        wind=_wind(top.wind, seed, bd, source, at("wind"), ctx) if top.wind is not None else WindField(ConstantWind()),
        current=(_current(top.current, source, at("current"), bd, ctx) if top.current is not None
                 else UniformCurrent()),
        wave=wave,
        wave_field=wave_field,  # type: ignore[arg-type]
    )
