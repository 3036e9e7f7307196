"""Boat presets and the validating loader (sail_sim.boat)."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml

from sail_msgs_py.paths import resolve_config
from sail_sim.boat import BoatParams, boat_from_dict, load_boat
from sail_sim.errors import BoatFileError, SailbotError
from sail_sim.params import model_params

PRESETS = ("first_class_8", "robot_1m8", "microtransat_2m4")


def _raw(name: str = "first_class_8") -> dict:
    return yaml.safe_load(resolve_config("boats", name).read_text())


@pytest.mark.parametrize("name", PRESETS)
def test_presets_load_with_sane_values(name: str) -> None:
    b = load_boat(name)
    assert isinstance(b, BoatParams) and b.name == name
    assert b.mass_kg > 0 and b.lwl_m > 0
    assert 0 < b.sheet_max_rad <= math.pi / 2 + 1e-12
    assert 0 < b.rudder_max_rad <= math.pi / 2 and b.rudder_rate_radps > 0
    assert b.heel_enabled
    assert b.rudder.x_m < 0 < b.sail.arm_m
    mp = model_params(b)
    assert mp.m11_kg > b.mass_kg and mp.m22_kg > mp.m11_kg  # added mass: sway >> surge
    assert b.hull_speed_mps == pytest.approx(1.2486 * math.sqrt(b.lwl_m), rel=1e-3)


def test_first_class_8_published_facts() -> None:
    b = load_boat("first_class_8")
    assert b.lwl_m == 7.10 and b.hull.wetted_area_m2 == 13.8
    assert 1400 <= b.mass_kg <= 1467
    assert b.hull_speed_mps == pytest.approx(3.33, abs=0.01)
    assert math.degrees(b.rudder.stall_rad) == pytest.approx(18.0)


def test_every_value_carries_unit_and_source() -> None:
    for name in PRESETS:
        raw = _raw(name)
        for sec in ("hull", "stability", "keel", "rudder", "sail"):
            for key, leaf in raw[sec].items():
                if key == "heel_enabled":
                    continue
                assert set(leaf) == {"value", "unit", "source"}, (name, sec, key)
                assert str(leaf["source"]).strip()


def test_load_by_path_and_name_agree(tmp_path: Path) -> None:
    p = tmp_path / "mine.yaml"
    p.write_text(resolve_config("boats", "robot_1m8").read_text())
    assert load_boat(p).hull == load_boat("robot_1m8").hull


def _expect(data: dict, *fragments: str) -> None:
    with pytest.raises(BoatFileError) as ei:
        boat_from_dict(data, "boats/test.yaml")
    msg = str(ei.value)
    assert "boats/test.yaml" in msg
    for f in fragments:
        assert f in msg, msg
    assert isinstance(ei.value, SailbotError)


def test_unknown_key_is_named() -> None:
    d = _raw()
    d["hull"]["lwl_ft"] = {"value": 23.3, "unit": "m", "source": "x"}
    _expect(d, "hull", "lwl_ft", "allowed")


def test_missing_key_is_named() -> None:
    d = _raw()
    del d["keel"]["area"]
    _expect(d, "keel", "missing", "area")


def test_wrong_unit_names_the_allowed_units() -> None:
    d = _raw()
    d["hull"]["lwl"]["unit"] = "ft"
    _expect(d, "hull.lwl", "'ft'", "allowed: m")
    d = _raw()
    d["rudder"]["max"]["unit"] = "degrees"
    _expect(d, "rudder.max", "deg, rad")


@pytest.mark.parametrize(("sec", "key", "value", "allowed"), [
    ("hull", "mass", 0.0, "> 0"),
    ("hull", "mass", -5.0, "> 0"),
    ("sail", "area", -1.0, ">= 0"),
    ("keel", "stall", 95.0, "(0, 90)"),
    ("sail", "sheet_max", 120.0, "(0, 90]"),
    ("hull", "lwl", 9.0, "lwl <= loa"),
])
def test_non_physical_values(sec: str, key: str, value: float, allowed: str) -> None:
    d = _raw()
    d[sec][key]["value"] = value
    _expect(d, allowed)


def test_bad_leaf_shapes() -> None:
    d = _raw()
    d["hull"]["mass"] = 1430
    _expect(d, "hull.mass", "{value, unit, source}")
    d = _raw()
    d["hull"]["mass"]["value"] = "heavy"
    _expect(d, "hull.mass", "not a finite number")
    d = _raw()
    d["hull"]["mass"]["source"] = " "
    _expect(d, "hull.mass", "source")
    d = copy.deepcopy(_raw())
    d["stability"]["heel_enabled"] = "yes"
    _expect(d, "heel_enabled")


def test_unknown_preset_is_a_boat_file_error() -> None:
    with pytest.raises(BoatFileError, match="no_such_boat"):
        load_boat("no_such_boat")


def test_with_heel_switch() -> None:
    b = load_boat("first_class_8").with_heel(False)
    assert not b.heel_enabled and not model_params(b).heel_enabled
