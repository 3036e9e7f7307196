"""Boat parameters (:class:`BoatParams`, SI) and the validating boat-file loader (:func:`load_boat`).

A boat file (``config/boats/<name>.yaml``) has a ``name``, an optional
``description`` and the sections ``hull``, ``stability``, ``keel``, ``rudder`` and
``sail``. Every value is a mapping ``{value: <number>, unit: <unit>, source: <text>}``
(``stability.heel_enabled`` is a plain boolean). Units are checked per key: lengths
``m``, areas ``m2``, mass ``kg``, time ``s``, angles ``deg`` or ``rad``, angular
rates ``deg/s`` or ``rad/s``, dimensionless ``1``. An unknown key, a missing key,
a wrong unit or a value outside its plausible range raises :class:`BoatFileError`
in the one format of :mod:`sail_msgs_py.validation`: ``file: hull.loa.value: 50: a number in
[0.5, 25] m``. The ranges (:data:`SCHEMA`) span the presets' families, a 1.8 m robot to an ~11 m
keelboat, with margins. Degrees are converted to radians here, at the edge.

Geometry is in body FLU about the centre of mass: ``x`` forward (negative aft),
``depth_ce`` down the fin from the CM to its centre of effort, ``height_ce`` up
the mast from the CM to the sail's centre of effort.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from sail_msgs_py.errors import SailMsgsError
from sail_msgs_py.paths import read_config_yaml
from sail_msgs_py.validation import NO_VALUE, Spec
from sail_sim.errors import BoatFileError
from sail_sim.hull import hull_speed_mps

UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0},
    "area": {"m2": 1.0, "m^2": 1.0},
    "mass": {"kg": 1.0},
    "time": {"s": 1.0},
    "angle": {"deg": math.pi / 180.0, "rad": 1.0},
    "rate": {"deg/s": math.pi / 180.0, "rad/s": 1.0},
    "ratio": {"1": 1.0, "-": 1.0},
}
"""Allowed units per dimension, with the factor to SI."""

DEG = math.pi / 180.0


def _r(lo: float, hi: float, unit: str, lo_open: bool = False, hi_open: bool = False) -> Spec:
    """The plausible range of one boat value, in SI (``unit`` is the SI unit shown in messages)."""
    return Spec("number", lo, hi, lo_open, hi_open, unit)


# Plausible ranges: the presets' families (a 1.8 m robot to an ~11 m keelboat, config/boats), with
# margins on both sides: 0.5-25 m long, up to 40 t. A value outside is refused naming the key, so an
# absurd boat cannot make the integration diverge.
LENGTH: Spec = _r(0.5, 25.0, "m")
POS_ARM: Spec = _r(0.0, 30.0, "m", lo_open=True)
ARM: Spec = _r(0.0, 10.0, "m")
X: Spec = _r(-15.0, 15.0, "m")
RATIO_POS: Spec = _r(0.0, 20.0, "", lo_open=True)
CD: Spec = _r(0.0, 1.0, "")
STALL: Spec = _r(0.0, 90 * DEG, "rad", lo_open=True, hi_open=True)
HALF_PI: Spec = _r(0.0, 90 * DEG + 1e-12, "rad", lo_open=True)
FRACTION: Spec = _r(0.0, 1.0, "")


@dataclass(frozen=True, slots=True)
class HullParams:
    """Canoe body (SI)."""

    lwl_m: float
    loa_m: float
    beam_m: float
    canoe_draft_m: float
    mass_kg: float
    wetted_area_m2: float
    form_factor: float
    cr_max: float
    fn_half: float
    cr_exponent: float
    crossflow_cd: float
    gyradius_yaw_m: float
    linear_damping_time_s: float


@dataclass(frozen=True, slots=True)
class StabilityParams:
    """Roll degree of freedom (SI)."""

    heel_enabled: bool
    gm_m: float
    gyradius_roll_m: float
    roll_damping_ratio: float


@dataclass(frozen=True, slots=True)
class FoilParams:
    """A fin (keel or rudder) or a sail as a finite wing (SI, rad)."""

    area_m2: float
    aspect_ratio: float
    end_plate_factor: float
    x_m: float
    """Centre of effort forward of the CM (m, negative aft)."""
    arm_m: float
    """Span distance from the CM to the centre of effort (m): down the fin, or up the mast for the sail."""
    cd0: float
    stall_rad: float
    limit_rad: float = math.pi / 2
    """Rudder: largest deflection; sail: largest sheet limit (rad). Unused for the keel."""
    rate_radps: float = math.inf
    """Rudder: slew-rate limit (rad/s). Unused otherwise."""
    sheet_min_rad: float = 0.0
    """Sail: sheeting angle, the closest the rig comes to the centreline whatever the sheet command (rad)."""
    luff_rad: float = 0.0
    """Sail: half-width of the cloth's luffing band (rad): lift builds up only past it. 0 for fins."""

    @property
    def ar_effective(self) -> float:
        return self.aspect_ratio * self.end_plate_factor


@dataclass(frozen=True, slots=True)
class SailPlanParams:
    """The sails of an ORC-style sail plan (SI): areas, effective rig span and the sail-set change time."""

    main_m2: float
    headsail_m2: float
    spinnaker_m2: float
    """Symmetric spinnaker on a pole (0: none)."""
    spinnaker_asym_m2: float
    """Asymmetric spinnaker tacked on the centreline or a bowsprit (0: none)."""
    rig_span_m: float
    """Effective span of the rig for induced drag, upright (m)."""
    hoist_time_s: float
    """Duration of a spinnaker hoist or drop: the spinnaker gives no drive while it lasts (s)."""
    reef_min: float = 1.0
    """Deepest reef: the smallest reef factor (fraction of full hoist; areas x reef^2, span and heeling
    arm x reef; :mod:`sail_sim.sailplan`). 1 = the boat never reefs."""
    reef_time_s: float = 20.0
    """Time to reef from full hoist to ``reef_min`` (or to shake that reef out): reefing is a ramp (s)."""

    @property
    def has_spinnaker(self) -> bool:
        return self.spinnaker_m2 > 0.0 or self.spinnaker_asym_m2 > 0.0


@dataclass(frozen=True, slots=True)
class CrewParams:
    """Crew weight on the windward rail (SI)."""

    mass_kg: float
    rail_arm_m: float
    """Horizontal distance of the crew's centre of mass from the centreline, upright (m)."""


@dataclass(frozen=True, slots=True)
class CanoeBodyParams:
    """Delft Systematic Yacht Hull Series parameters of the canoe body (SI; lcb, lcf fractions of LWL from the bow)."""

    bwl_m: float
    tc_m: float
    cp: float
    lcb: float
    lcf: float
    waterplane_m2: float
    wetted_m2: float


@dataclass(frozen=True, slots=True)
class BoatParams:
    """All parameters of one boat, SI units and radians (see the module docstring for frames)."""

    name: str
    hull: HullParams
    stability: StabilityParams
    keel: FoilParams
    rudder: FoilParams
    sail: FoilParams
    description: str = ""
    source_path: str = ""
    sail_plan: SailPlanParams | None = None
    """ORC-style sail plan (optional): when present it replaces the single-wing sail's force model."""
    crew: CrewParams | None = None
    canoe_body: CanoeBodyParams | None = None
    """DSYHS canoe body (optional): when present, residuary resistance by Keuning & Sonnenberg (1998)."""

    @property
    def lwl_m(self) -> float:
        return self.hull.lwl_m

    @property
    def mass_kg(self) -> float:
        return self.hull.mass_kg

    @property
    def hull_speed_mps(self) -> float:
        """1.34 sqrt(LWL/ft) kn, in m/s."""
        return hull_speed_mps(self.hull.lwl_m)

    @property
    def heel_enabled(self) -> bool:
        return self.stability.heel_enabled

    @property
    def rudder_max_rad(self) -> float:
        return self.rudder.limit_rad

    @property
    def rudder_rate_radps(self) -> float:
        return self.rudder.rate_radps

    @property
    def sheet_max_rad(self) -> float:
        return self.sail.limit_rad

    def with_heel(self, enabled: bool) -> BoatParams:
        """A copy with the heel degree of freedom switched on or off."""
        return dataclasses.replace(self, stability=dataclasses.replace(self.stability, heel_enabled=enabled))


# section -> key -> (attribute, dimension, plausible range in SI)
_FOIL_COMMON: dict[str, tuple[str, str, Spec]] = {
    "aspect_ratio": ("aspect_ratio", "ratio", RATIO_POS),
    "end_plate_factor": ("end_plate_factor", "ratio", _r(1.0, 2.5, "")),
    "x": ("x_m", "length", X),
    "cd0": ("cd0", "ratio", CD),
    "stall": ("stall_rad", "angle", STALL),
}
SCHEMA: dict[str, dict[str, tuple[str, str, Spec]]] = {
    "hull": {
        "lwl": ("lwl_m", "length", LENGTH),
        "loa": ("loa_m", "length", LENGTH),
        "beam": ("beam_m", "length", _r(0.1, 8.0, "m")),
        "canoe_draft": ("canoe_draft_m", "length", _r(0.01, 3.0, "m")),
        "mass": ("mass_kg", "mass", _r(1.0, 40000.0, "kg")),
        "wetted_area": ("wetted_area_m2", "area", _r(0.05, 150.0, "m2")),
        "form_factor": ("form_factor", "ratio", FRACTION),
        "residuary_cr_max": ("cr_max", "ratio", _r(0.0, 5.0, "")),
        "residuary_fn_half": ("fn_half", "ratio", _r(0.0, 2.0, "", lo_open=True)),
        "residuary_exponent": ("cr_exponent", "ratio", _r(1.0, 20.0, "")),
        "crossflow_cd": ("crossflow_cd", "ratio", _r(0.0, 3.0, "")),
        "gyradius_yaw": ("gyradius_yaw_m", "length", _r(0.05, 10.0, "m")),
        "linear_damping_time": ("linear_damping_time_s", "time", _r(1.0, 10000.0, "s")),
    },
    "stability": {
        "gm": ("gm_m", "length", _r(0.01, 10.0, "m")),
        "gyradius_roll": ("gyradius_roll_m", "length", _r(0.02, 5.0, "m")),
        "roll_damping_ratio": ("roll_damping_ratio", "ratio", FRACTION),
    },
    "keel": {**_FOIL_COMMON, "area": ("area_m2", "area", _r(0.0, 10.0, "m2")),
             "depth_ce": ("arm_m", "length", ARM)},
    "rudder": {
        **_FOIL_COMMON,
        "area": ("area_m2", "area", _r(0.0, 3.0, "m2")),
        "depth_ce": ("arm_m", "length", ARM),
        "max": ("limit_rad", "angle", HALF_PI),
        "rate": ("rate_radps", "rate", _r(0.0, 720 * DEG, "rad/s", lo_open=True)),
    },
    "sail": {
        **_FOIL_COMMON,
        "area": ("area_m2", "area", _r(0.05, 300.0, "m2")),
        "height_ce": ("arm_m", "length", POS_ARM),
        "sheet_max": ("limit_rad", "angle", HALF_PI),
        "luff": ("luff_rad", "angle", _r(0.0, 15 * DEG + 1e-12, "rad")),
        "sheet_min": ("sheet_min_rad", "angle", _r(0.0, 20 * DEG + 1e-12, "rad")),
    },
}
OPTIONAL_SCHEMA: dict[str, dict[str, tuple[str, str, Spec]]] = {
    "sail_plan": {
        "main": ("main_m2", "area", _r(0.0, 500.0, "m2", lo_open=True)),
        "headsail": ("headsail_m2", "area", _r(0.0, 500.0, "m2")),
        "spinnaker": ("spinnaker_m2", "area", _r(0.0, 1000.0, "m2")),
        "spinnaker_asym": ("spinnaker_asym_m2", "area", _r(0.0, 1000.0, "m2")),
        "rig_span": ("rig_span_m", "length", _r(0.0, 60.0, "m", lo_open=True)),
        "hoist_time": ("hoist_time_s", "time", _r(0.0, 300.0, "s", lo_open=True)),
        "reef_min": ("reef_min", "ratio", _r(0.5, 1.0, "")),
        "reef_time": ("reef_time_s", "time", _r(0.0, 600.0, "s", lo_open=True)),
    },
    "crew": {
        "mass": ("mass_kg", "mass", _r(0.0, 5000.0, "kg")),
        "rail_arm": ("rail_arm_m", "length", _r(0.0, 6.0, "m")),
    },
    "canoe_body": {
        "bwl": ("bwl_m", "length", _r(0.0, 12.0, "m", lo_open=True)),
        "tc": ("tc_m", "length", _r(0.0, 3.0, "m", lo_open=True)),
        "cp": ("cp", "ratio", _r(0.3, 0.8, "")),
        "lcb": ("lcb", "ratio", _r(0.3, 0.7, "")),
        "lcf": ("lcf", "ratio", _r(0.3, 0.7, "")),
        "waterplane": ("waterplane_m2", "area", _r(0.0, 500.0, "m2", lo_open=True)),
        "wetted": ("wetted_m2", "area", _r(0.0, 1000.0, "m2", lo_open=True)),
    },
}
"""Optional sections (ORC-style boats from ``sailbot boat derive``); same value format as :data:`SCHEMA`."""
TOP_KEYS = {"name", "description", *SCHEMA, *OPTIONAL_SCHEMA}
_CLASSES: dict[str, type] = {"hull": HullParams, "stability": StabilityParams, "keel": FoilParams,
                             "rudder": FoilParams, "sail": FoilParams, "sail_plan": SailPlanParams,
                             "crew": CrewParams, "canoe_body": CanoeBodyParams}


def _err(path: str, where: str, value: Any, allowed: str) -> BoatFileError:
    return BoatFileError(source=path, path=where, value=value, allowed=allowed)


def _value(path: str, section: str, key: str, raw: Any, dim: str, spec: Spec) -> float:
    """The SI value of one ``{value, unit, source}`` leaf, checked against its plausible range ``spec``."""
    where = f"{section}.{key}"
    allowed = UNITS[dim]
    if not isinstance(raw, Mapping):
        raise _err(path, where, raw, "a mapping {value, unit, source}")
    extra = set(raw) - {"value", "unit", "source"}
    missing = {"value", "unit", "source"} - set(raw)
    if extra or missing:
        raise _err(path, where, dict(raw), "exactly the keys value, unit, source"
                   + (f"; missing {', '.join(sorted(missing))}" if missing else "")
                   + (f"; unknown {', '.join(sorted(map(str, extra)))}" if extra else ""))
    unit = str(raw["unit"]).strip()
    if unit not in allowed:
        raise _err(path, f"{where}.unit", raw["unit"], f"one of: {', '.join(allowed)}")
    factor = allowed[unit]
    shown = spec if unit == spec.unit or dim == "ratio" else spec.in_unit(factor, unit)
    v = shown.check(raw["value"], f"{where}.value", BoatFileError, path)
    if not str(raw["source"]).strip():
        raise _err(path, f"{where}.source", raw["source"], "a source, or 'est.' with the rule used")
    return float(v) * factor


def _section(path: str, data: Mapping[str, Any], section: str) -> Any:
    raw = data.get(section)
    if not isinstance(raw, Mapping):
        raise _err(path, section, raw if section in data else NO_VALUE, "a mapping (a required section)")
    spec = SCHEMA[section] if section in SCHEMA else OPTIONAL_SCHEMA[section]
    allowed_keys = set(spec) | ({"heel_enabled"} if section == "stability" else set())
    unknown = sorted(set(map(str, raw)) - allowed_keys)
    if unknown:
        raise _err(path, f"{section}.{unknown[0]}", raw[unknown[0]],
                   f"an unknown key; allowed: {', '.join(sorted(allowed_keys))}")
    missing = sorted(allowed_keys - set(raw))
    if missing:
        raise _err(path, f"{section}.{missing[0]}", NO_VALUE,
                   "a {value, unit, source} mapping (missing: " + ", ".join(missing) + ")")
    kwargs: dict[str, Any] = {attr: _value(path, section, key, raw[key], dim, check)
                              for key, (attr, dim, check) in spec.items()}
    if section == "stability":
        he = raw["heel_enabled"]
        if not isinstance(he, bool):
            raise _err(path, "stability.heel_enabled", he, "true or false")
        kwargs["heel_enabled"] = he
    return _CLASSES[section](**kwargs)


def boat_from_dict(data: object, path: str = "<dict>") -> BoatParams:
    """Validate a parsed boat file and build :class:`BoatParams`; ``path`` names it in errors."""
    if not isinstance(data, Mapping):
        raise _err(path, "", type(data).__name__, "a mapping of sections at the top level")
    unknown = sorted(set(map(str, data)) - TOP_KEYS)
    if unknown:
        raise _err(path, unknown[0], data[unknown[0]], f"an unknown key; allowed: {', '.join(sorted(TOP_KEYS))}")
    name = data.get("name")
    if not isinstance(name, str) or not name.strip():
        raise _err(path, "name", data.get("name", NO_VALUE), "a non-empty string")
    parts = {s: _section(path, data, s) for s in SCHEMA}
    parts.update({s: _section(path, data, s) for s in OPTIONAL_SCHEMA if s in data})
    boat = BoatParams(name=name, description=str(data.get("description", "")), source_path=path, **parts)
    _cross_checks(path, boat)
    return boat


def _cross_checks(path: str, b: BoatParams) -> None:
    h = b.hull
    if h.lwl_m > h.loa_m:
        raise _err(path, "hull.lwl.value", h.lwl_m, f"lwl <= loa ({h.loa_m:g} m)")
    for sec in ("keel", "rudder", "sail"):
        x = getattr(b, sec).x_m
        if abs(x) > h.loa_m:
            raise _err(path, f"{sec}.x.value", x, f"inside the hull: |x| <= loa ({h.loa_m:g} m)")
    if b.rudder.x_m >= 0.0:
        raise _err(path, "rudder.x.value", b.rudder.x_m, "aft of the centre of mass: < 0 m")


def load_boat(path_or_name: str | os.PathLike[str]) -> BoatParams:
    """Load and validate a boat file, by path or preset name (``first_class_8``)."""
    try:
        data, path = read_config_yaml("boats", path_or_name)
    except SailMsgsError as exc:
        raise BoatFileError(str(exc)) from exc
    return boat_from_dict(data, str(path))
