"""The shipped missions load and validate against the boat, environment and pilot packages, and say
what the issue asks of them."""

from __future__ import annotations

import itertools
import math

import pytest

from sail_bringup.mission import load_mission, read_mission_dict

SHIPPED = ("default", "paper1_upwind", "paper1_downwind", "microtransat_leg", "microtransat_leg_forecast",
           "sealeon_grand_banks")


def _bearing_deg(a, b) -> float:
    """Compass bearing from a to b (east, north), deg."""
    return math.degrees(math.atan2(b[0] - a[0], b[1] - a[1])) % 360.0


def _angle_deg(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_mission_is_valid(name: str) -> None:
    m = load_mission(name)  # boat file, environment and pilot checked by their own packages
    assert m.name == name and m.waypoints and m.duration_s > 0


def test_default_is_paper2_windward_leeward_course() -> None:
    m = load_mission("default")
    raw, _ = read_mission_dict("default")
    assert m.boat == "first_class_8" and m.duration_s == 2200.0
    assert [w.radius_m for w in m.waypoints] == [25.0, 25.0]
    wind = raw["environment"]["wind"]
    assert 140.0 <= wind["from_deg"] <= 160.0 and "gusts" in wind
    assert raw["environment"]["current"]["speed_mps"] > 0.0
    assert raw["environment"]["waves"]["height_m"] == 0.3 and raw["environment"]["waves"]["period_s"] == 3.5
    start = (m.start.east_m, m.start.north_m)
    wp1, wp2 = ((w.east_m, w.north_m) for w in m.waypoints)
    assert _angle_deg(_bearing_deg(start, wp1), wind["from_deg"]) <= 20.0  # mark 1 upwind
    assert _angle_deg(_bearing_deg(wp1, wp2), (wind["from_deg"] + 180.0) % 360.0) < 15.0  # mark 2 downwind


def test_paper1_scenarios() -> None:
    up, down = load_mission("paper1_upwind"), load_mission("paper1_downwind")
    for m in (up, down):
        assert m.boat == "robot_1m8"
        assert m.environment["wind"]["speed_mps"] == 2.0  # paper 1's second wind (see the file's comment)
        assert _bearing_deg((m.start.east_m, m.start.north_m), (m.waypoints[0].east_m, m.waypoints[0].north_m)) == 0.0
    assert up.environment["wind"]["from_deg"] == 0.0 and down.environment["wind"]["from_deg"] == 180.0
    assert math.degrees(up.start.yaw_enu_rad) == pytest.approx(160.0)  # heading -70 deg = ENU yaw 160 deg
    assert up.start.speed_mps == 0.0


def test_microtransat_leg_is_long_and_in_latlon() -> None:
    m = load_mission("microtransat_leg")
    raw, _ = read_mission_dict("microtransat_leg")
    assert all("lat_deg" in p for p in raw["waypoints"]["points"])
    assert m.duration_s >= 6 * 3600.0
    legs = [(m.start.east_m, m.start.north_m), *((w.east_m, w.north_m) for w in m.waypoints)]
    total = sum(math.dist(a, b) for a, b in itertools.pairwise(legs))
    assert total > 50_000.0


def test_the_field_missions_sail_on_the_shipped_files() -> None:
    """Their files are in the repo, relative to the mission file, and cover the mission (checked at load)."""
    from sail_msgs_py.paths import resolve_config

    for name in ("sealeon_grand_banks", "microtransat_leg_forecast"):
        m = load_mission(name)
        folder = resolve_config("missions", name).parent
        for kind in ("wind", "current", "waves"):
            assert (folder / m.environment[kind]["file"]).is_file()
        assert m.boat == "microtransat_2m4"
    gb = load_mission("sealeon_grand_banks")
    assert gb.duration_s >= 3 * 86400.0  # several days
    leg, fc = load_mission("microtransat_leg"), load_mission("microtransat_leg_forecast")
    assert [w.name for w in leg.waypoints] == [w.name for w in fc.waypoints] and leg.duration_s == fc.duration_s
