"""What an environment section may hold: one declaration per field, with its plausible range and unit.

These :class:`~sail_msgs_py.validation.Validated` dataclasses are the schema of the ``environment``
mapping of a mission (:mod:`sail_sim.environment` builds the fields from them), and sim_node's flat
``wind_*``/``gust_*``/``current_*``/``wave_*`` parameters derive their ranges from them
(:mod:`sail_sim.nodes.sim_params`). Directions are user-facing compass degrees (DESIGN section 3):
the wind ``from_deg`` (where it blows from), the current ``to_deg`` (where it flows to), the waves
``to_deg`` or ``from_deg``. Speeds also take ``_kn`` spellings.

The ranges are what the physics can honour, so that an absurd input is refused naming the field
instead of making the integration diverge: wind at most :data:`MAX_WIND_MPS` (60 m/s, beyond the
strongest hurricane gusts at 10 m), current at most :data:`MAX_CURRENT_MPS` (5 m/s, the fastest tidal
races), wave height at most :data:`MAX_WAVE_HEIGHT_M` (30 m, beyond the highest measured waves).
No rclpy import.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any, ClassVar

from sail_msgs_py.validation import NO_VALUE, Spec, Validated, ValidationError, free, param, spec_of, text
from sail_sim.errors import EnvironmentConfigError

MAX_WIND_MPS = 60.0
"""Largest plausible true wind speed, m/s (about 117 kn)."""
MAX_CURRENT_MPS = 5.0
"""Largest plausible current, m/s (about 10 kn)."""
MAX_WAVE_HEIGHT_M = 30.0
"""Largest plausible wave height, trough to crest, m."""
MAX_OFFSET_M = 5.0e6
"""Largest distance of a station from the map origin, m."""
DEFAULT_MARGIN_DEG = 1.0
"""Area of a field file loaded around the track, on each side, degrees of latitude/longitude."""


def resolve_path(value: str | Path, base_dir: str | Path | None) -> Path:
    """A file named in an environment section (``file``, ``stations_csv``): ``~`` expanded, and a
    relative path taken relative to ``base_dir`` (the mission file's folder) when there is one."""
    p = Path(value).expanduser()
    if not p.is_absolute() and base_dir is not None:
        p = Path(base_dir) / p
    return p


class _Env(Validated):
    error: ClassVar[type[ValidationError]] = EnvironmentConfigError

    def require(self, *names: str) -> None:
        """Fail for the first of ``names`` that is not set (None)."""
        for name in names:
            if getattr(self, name) is None:
                raise self.fail(name, NO_VALUE, replace(field_spec(type(self), name), optional=False).allowed())


@dataclass(frozen=True)
class GustsConfig(_Env):
    """Gauss-Markov gusts on the wind speed and direction (:class:`sail_sim.wind.GaussMarkovGusts`)."""

    speed_sigma_mps: float = param(0.0, lo=0.0, hi=20.0, unit="m/s",
                                   doc="gusts: 1-sigma of the wind-speed process (0 = no gusts)")
    speed_tau_s: float = param(20.0, lo=0.0, hi=3600.0, lo_open=True, unit="s",
                               doc="gusts: correlation time of the speed process")
    dir_sigma_deg: float = param(0.0, lo=0.0, hi=90.0, unit="deg", doc="gusts: 1-sigma of the direction process")
    dir_tau_s: float = param(60.0, lo=0.0, hi=3600.0, lo_open=True, unit="s",
                             doc="gusts: correlation time of the direction process")
    grid_dt_s: float = param(0.1, lo=0.0, hi=10.0, lo_open=True, unit="s",
                             doc="gusts: time step of the pre-computed gust grid")


@dataclass(frozen=True)
class WindConfig(_Env):
    """Constant wind (``from_deg`` + ``speed_mps``) or wind stations (``stations_csv``), with optional gusts."""

    from_deg: float | None = param(None, lo=-360.0, hi=360.0, unit="deg", optional=True,
                                   doc="true wind direction (where it blows from), compass")
    speed_mps: float | None = param(None, lo=0.0, hi=MAX_WIND_MPS, unit="m/s", optional=True,
                                    doc="true wind speed")
    stations_csv: str = text("", doc="CSV of wind stations: t_s, station, east_m, north_m, speed_mps, from_deg")
    gusts: Any = free(None, doc="a mapping of gust settings (GustsConfig)")
    file: str = text("", doc="met-ocean field file (GRIB2 or NetCDF), relative to the mission file (sail_sim.fields)")
    margin_deg: float = param(DEFAULT_MARGIN_DEG, lo=0.0, hi=30.0, lo_open=True, unit="deg",
                              doc="with file: area loaded around the track, on each side")

    def check(self) -> None:
        if self.file:
            _only_file(self, ("from_deg", "speed_mps"), ("stations_csv",))
        elif self.stations_csv:
            for name in ("from_deg", "speed_mps"):
                if getattr(self, name) is not None:
                    raise self.fail(name, getattr(self, name), "not given with stations_csv (give one of the two)")
        else:
            self.require("from_deg", "speed_mps")


@dataclass(frozen=True)
class CurrentStationConfig(_Env):
    """One current station: where it is and the current there."""

    east_m: float = param(NO_VALUE, lo=-MAX_OFFSET_M, hi=MAX_OFFSET_M, unit="m", doc="station east of the origin")
    north_m: float = param(NO_VALUE, lo=-MAX_OFFSET_M, hi=MAX_OFFSET_M, unit="m",
                           doc="station north of the origin")
    to_deg: float = param(NO_VALUE, lo=-360.0, hi=360.0, unit="deg", doc="current direction (where it flows to)")
    speed_mps: float = param(NO_VALUE, lo=0.0, hi=MAX_CURRENT_MPS, unit="m/s", doc="current speed")


@dataclass(frozen=True)
class CurrentConfig(_Env):
    """Uniform current (``to_deg`` + ``speed_mps``) or current stations weighted by distance."""

    to_deg: float | None = param(None, lo=-360.0, hi=360.0, unit="deg", optional=True,
                                 doc="current direction (where it flows to), compass")
    speed_mps: float | None = param(None, lo=0.0, hi=MAX_CURRENT_MPS, unit="m/s", optional=True,
                                    doc="current speed")
    stations: Any = free(None, doc="a non-empty list of stations {east_m, north_m, to_deg, speed_mps}")
    nearest: int = param(2, lo=1, hi=1000, integer=True, doc="how many nearest stations are blended")
    file: str = text("", doc="met-ocean field file (GRIB2 or NetCDF), relative to the mission file (sail_sim.fields)")
    margin_deg: float = param(DEFAULT_MARGIN_DEG, lo=0.0, hi=30.0, lo_open=True, unit="deg",
                              doc="with file: area loaded around the track, on each side")

    def check(self) -> None:
        if self.file:
            _only_file(self, ("to_deg", "speed_mps", "stations"), ())
        elif self.stations is not None:
            for name in ("to_deg", "speed_mps"):
                if getattr(self, name) is not None:
                    raise self.fail(name, getattr(self, name), "not given with stations (give one of the two)")
            if not isinstance(self.stations, list) or not self.stations:
                raise self.fail("stations", self.stations, "a non-empty list of stations")
        elif self.to_deg is not None or self.speed_mps is not None:
            self.require("to_deg", "speed_mps")


@dataclass(frozen=True)
class WavesConfig(_Env):
    """A regular (Airy) wave train; ``height_m`` 0 means no waves."""

    height_m: float = param(0.0, lo=0.0, hi=MAX_WAVE_HEIGHT_M, unit="m",
                            doc="regular (Airy) wave height, trough to crest (0 = no waves)")
    period_s: float | None = param(None, lo=0.5, hi=30.0, unit="s", optional=True, doc="wave period")
    to_deg: float | None = param(None, lo=-360.0, hi=360.0, unit="deg", optional=True,
                                 doc="direction the waves travel to, compass")
    from_deg: float | None = param(None, lo=-360.0, hi=360.0, unit="deg", optional=True,
                                   doc="direction the waves come from, compass")
    phase_deg: float = param(0.0, lo=-360.0, hi=360.0, unit="deg", doc="phase of the wave at the origin at t = 0")
    depth_m: float | None = param(None, lo=0.0, hi=11000.0, lo_open=True, unit="m", optional=True,
                                  doc="water depth (not set = deep water)")
    file: str = text("", doc="met-ocean field file (GRIB2 or NetCDF), relative to the mission file (sail_sim.fields)")
    margin_deg: float = param(DEFAULT_MARGIN_DEG, lo=0.0, hi=30.0, lo_open=True, unit="deg",
                              doc="with file: area loaded around the track, on each side")
    update_s: float = param(60.0, lo=0.0, hi=86400.0, lo_open=True, unit="s",
                            doc="with file: how often the wave train is re-sampled at the boat")

    def check(self) -> None:
        if self.file:
            _only_file(self, ("period_s", "to_deg", "from_deg"), ())
            if self.height_m != 0.0:
                raise self.fail("height_m", self.height_m, "not given with file (the file gives the height)")
            return
        if self.height_m == 0.0:
            return
        self.require("period_s")
        if (self.to_deg is None) == (self.from_deg is None):
            raise self.fail("to_deg", self.to_deg, "exactly one of to_deg (where they travel) or from_deg")


@dataclass(frozen=True)
class EnvironmentConfig(_Env):
    """The top level of an environment mapping: every section optional (absent means calm)."""

    wind: Any = free(None, doc="a mapping (WindConfig)")
    current: Any = free(None, doc="a mapping (CurrentConfig)")
    waves: Any = free(None, doc="a mapping (WavesConfig)")
    start_time: str = text("", doc="ISO 8601 UTC instant of t = 0 on the field files' time axis")


def _only_file(cfg: _Env, not_set: tuple[str, ...], not_text: tuple[str, ...]) -> None:
    """With ``file``, the constant-field keys must be absent."""
    for name in not_set:
        if getattr(cfg, name) is not None:
            raise cfg.fail(name, getattr(cfg, name), "not given with file (the file gives the field)")
    for name in not_text:
        if getattr(cfg, name):
            raise cfg.fail(name, getattr(cfg, name), "not given with file (give one of the two)")


def field_spec(cls: type[Any], name: str) -> Spec:
    """The declared :class:`Spec` of field ``name`` of ``cls``."""
    for f in fields(cls):
        if f.name == name and (s := spec_of(f)) is not None:
            return s
    raise KeyError(f"{cls.__name__} declares no field {name!r}")


WIND_SPEED = field_spec(WindConfig, "speed_mps")
"""The plausible wind speed (also applied to each row of a stations CSV)."""

