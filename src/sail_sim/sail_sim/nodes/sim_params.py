"""ROS parameters of sim_node, and the environment they describe. No rclpy import.

Field files (``wind_file``, ``current_file``, ``waves_file``, with ``start_time``, the origin and the
planned track ``track_enu_m``) are sampled by the same core object as the in-process engine's
(:mod:`sail_sim.fields`). The environment comes either from ``environment_file`` (a YAML file holding the
``environment`` mapping of a mission, as ``sailbot run`` writes it into the run
folder) or, when that is empty, from the flat ``wind_*``/``gust_*``/``current_*``/
``wave_*`` parameters, whose ranges and units derive from the environment's own declarations
(:mod:`sail_sim.env_config`). Compass degrees appear here because these are the
user-facing edge (DESIGN section 3): the wind blows FROM ``wind_from_deg``, the
current flows TO ``current_to_deg``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from sail_msgs_py.params import TOPIC_COUNT_MAX, ParamSpec, spec_param, topic_counts
from sail_sim.env_config import CurrentConfig, GustsConfig, WavesConfig, WindConfig, field_spec
from sail_sim.errors import EnvironmentConfigError


def _env(name: str, cls: type, field: str, default: float, description: str = "") -> ParamSpec:
    return spec_param(name, dataclasses.replace(field_spec(cls, field), optional=False), default, description)


def _env_specs() -> list[ParamSpec]:
    """The flat environment parameters, each with the range and unit of its field in :mod:`sail_sim.env_config`."""
    return [
        _env("wind_from_deg", WindConfig, "from_deg", 150.0),
        _env("wind_speed_mps", WindConfig, "speed_mps", 5.0),
        _env("gust_speed_sigma_mps", GustsConfig, "speed_sigma_mps", 0.0),
        _env("gust_speed_tau_s", GustsConfig, "speed_tau_s", 20.0),
        _env("gust_dir_sigma_deg", GustsConfig, "dir_sigma_deg", 0.0),
        _env("gust_dir_tau_s", GustsConfig, "dir_tau_s", 60.0),
        _env("current_to_deg", CurrentConfig, "to_deg", 0.0),
        _env("current_speed_mps", CurrentConfig, "speed_mps", 0.0),
        _env("wave_height_m", WavesConfig, "height_m", 0.0),
        _env("wave_period_s", WavesConfig, "period_s", 3.5),
        _env("wave_from_deg", WavesConfig, "from_deg", 150.0),
    ]


SPECS = [
    ParamSpec("boat", "first_class_8", "boat preset name (config/boats) or path to a boat YAML file"),
    ParamSpec("environment_file", "", "YAML file with the environment mapping (wind, current, waves); "
                                      "empty = use the flat wind_/gust_/current_/wave_ parameters"),
    ParamSpec("seed", 1, "seed of the gust processes", min=0, max=2**31 - 1),
    ParamSpec("dt_s", 0.05, "physics step (fixed-step RK4)", "s", 0.001, 0.5),
    ParamSpec("real_time_factor", 1.0, "simulated seconds per wall-clock second", "", 0.01, 10000.0),
    ParamSpec("publish_period_s", 0.1, "simulated time between ground-truth messages", "s", 0.01, 10.0),
    ParamSpec("clock_period_s", 0.1, "simulated time between /clock messages (the time resolution of every "
                                     "use_sim_time timer in the graph)", "s", 0.001, 1.0),
    ParamSpec("clock_phase_s", 0.0, "after t = 0, /clock goes out at k * clock_period_s + clock_phase_s (the "
                                    "launcher sets the pilot's input_delay_s, so that a pilot task due at a "
                                    "multiple of the period runs at the tick after its due time plus delay)",
              "s", 0.0, 1.0),
    ParamSpec("paused", False, "start paused (toggle with the std_srvs/SetBool service /sim/pause)"),
    ParamSpec("start_readers", [""], "start (leave the initial pause) only once each of these topics of this node "
                                     "has at least this many matched subscriptions, as 'topic=count' (e.g. "
                                     "'clock=4'; the launcher sets one entry per topic from the node registry); "
                                     "until then a start request is refused, saying what is missing",
              element="string"),
    ParamSpec("lockstep", False, "lock-step (sail_msgs_py.lockstep): advance only when every node below has "
                                 "acknowledged the step; no pacing (real_time_factor is not used)"),
    ParamSpec("lockstep_sensors", [""], "lock-step: the sensor nodes that acknowledge the truth of each step",
              element="string"),
    ParamSpec("lockstep_pilots", [""], "lock-step: the pilot nodes that acknowledge each /sim/step",
              element="string"),
    ParamSpec("lockstep_row_period_s", 1.0, "lock-step: also stop every this much simulated time (the launcher's "
                                            "trajectory rows)", "s", 0.01, 3600.0),
    ParamSpec("lockstep_end_s", 1e9, "lock-step: the last instant simulated (the mission's duration)", "s",
              0.0, 1e9),
    ParamSpec("max_catch_up_s", 0.5, "wall time the simulator may fall behind before it reports an overrun "
                                     "and drops the backlog", "s", 0.01, 60.0),
    ParamSpec("start_east_m", 0.0, "initial position east of the map origin", "m", -1e7, 1e7),
    ParamSpec("start_north_m", 0.0, "initial position north of the map origin", "m", -1e7, 1e7),
    ParamSpec("start_yaw_enu_rad", 0.0, "initial heading, ENU yaw (counter-clockwise from east)", "rad",
              -math.pi, math.pi),
    ParamSpec("start_speed_mps", 0.0, "initial speed through the water, forward", "m/s", 0.0, 20.0),
    *_env_specs(),
    # met-ocean field files (sail_sim.fields): they replace the constant wind / current / waves
    ParamSpec("wind_file", "", "GRIB2 (or NetCDF) 10 m wind field file; empty = the constant wind; with "
                               "environment_file it must name the same file as its wind.file"),
    ParamSpec("current_file", "", "NetCDF (or GRIB2) current field file (CF names); empty = constant current"),
    ParamSpec("waves_file", "", "GRIB2 or NetCDF wave field file (swh/mwp/mwd or VHM0/VTPK/VMDR); empty = Airy "
                                "wave_* parameters"),
    ParamSpec("start_time", "", "ISO 8601 UTC instant of t = 0 on the field files' time axis"),
    ParamSpec("origin_lat_deg", 0.0, "latitude of the map origin (field files are in lat/lon)", "deg", -89.0, 89.0),
    ParamSpec("origin_lon_deg", 0.0, "longitude of the map origin", "deg", -180.0, 180.0),
    ParamSpec("geo_model", "wgs84", "lat/lon <-> ENU model", choices=("wgs84", "sphere")),
    ParamSpec("field_duration_s", 86400.0, "mission duration: the time span field files must cover", "s",
              1.0, 30 * 86400.0),
    ParamSpec("track_enu_m", [0.0, 0.0], "planned track as flat east, north pairs (start, marks): the area "
                                         "field files must cover and load around", "m", -1e7, 1e7),
]

FIELD_PARAMS = {"wind": "wind_file", "current": "current_file", "waves": "waves_file"}


def environment_from_params(values: Mapping[str, Any]) -> tuple[dict[str, Any], Path | None, str]:
    """The environment mapping (for ``environment_from_config``), the folder that relative paths use, and
    where the mapping came from (the file, or ``sim_node parameters``) for messages."""
    env_file = str(values["environment_file"])
    if env_file:
        path = Path(env_file).expanduser()
        try:
            data = yaml.safe_load(path.read_text())
        except OSError as exc:
            raise EnvironmentConfigError(f"sim_node parameter 'environment_file' = {env_file!r}: {exc}") from exc
        except yaml.YAMLError as exc:
            raise EnvironmentConfigError(f"{env_file}: not valid YAML: {exc}") from exc
        if isinstance(data, Mapping) and "environment" in data:
            data = data["environment"]
        if data is not None and not isinstance(data, Mapping):
            raise EnvironmentConfigError(f"{env_file}: expected an environment mapping, got {type(data).__name__}")
        env = dict(data or {})
        for kind, name in FIELD_PARAMS.items():
            given = str(values[name])
            section = env.get(kind)
            in_file = section.get("file") if isinstance(section, Mapping) else None
            if given and (in_file is None or Path(str(in_file)).expanduser().resolve() != Path(given).resolve()):
                raise EnvironmentConfigError(
                    f"sim_node parameter {name!r} = {given!r} does not match {env_file}'s {kind}.file {in_file!r}; "
                    "give the file in one place, or the same file in both")
        return env, path.parent, env_file
    wind: dict[str, Any] = {"from_deg": values["wind_from_deg"], "speed_mps": values["wind_speed_mps"]}
    if values["gust_speed_sigma_mps"] > 0 or values["gust_dir_sigma_deg"] > 0:
        wind["gusts"] = {"speed_sigma_mps": values["gust_speed_sigma_mps"], "speed_tau_s": values["gust_speed_tau_s"],
                         "dir_sigma_deg": values["gust_dir_sigma_deg"], "dir_tau_s": values["gust_dir_tau_s"]}
    if values["wind_file"]:
        wind = {"file": str(values["wind_file"]), **({"gusts": wind["gusts"]} if "gusts" in wind else {})}
    env: dict[str, Any] = {"wind": wind}
    if values["current_file"]:
        env["current"] = {"file": str(values["current_file"])}
    elif values["current_speed_mps"] > 0:
        env["current"] = {"to_deg": values["current_to_deg"], "speed_mps": values["current_speed_mps"]}
    if values["waves_file"]:
        env["waves"] = {"file": str(values["waves_file"])}
    elif values["wave_height_m"] > 0:
        env["waves"] = {"height_m": values["wave_height_m"], "period_s": values["wave_period_s"],
                        "from_deg": values["wave_from_deg"]}
    if values["start_time"]:
        env["start_time"] = str(values["start_time"])
    return env, None, "sim_node parameters"


def field_site(values: Mapping[str, Any]) -> Any:
    """The :class:`sail_sim.fields.FieldSite` the node's field files are checked and loaded for."""
    from sail_sim.fields.site import site_from_track

    flat = [float(x) for x in values["track_enu_m"]]
    if len(flat) < 2 or len(flat) % 2:
        raise EnvironmentConfigError(f"sim_node parameter 'track_enu_m' = {flat!r} must hold east, north pairs")
    track = list(zip(flat[0::2], flat[1::2], strict=True))
    return site_from_track(values["origin_lat_deg"], values["origin_lon_deg"], str(values["geo_model"]),
                           float(values["field_duration_s"]), track)


START_READERS_MAX = TOPIC_COUNT_MAX
"""Largest count of a ``start_readers`` entry."""


def start_readers(entries: list[str], known: tuple[str, ...]) -> dict[str, int]:
    """Parse the ``start_readers`` parameter (:func:`sail_msgs_py.params.topic_counts`)."""
    return topic_counts("start_readers", entries, known)
