"""Issue 5's acceptance runs on the in-process engine (each a full mission: marked slow).

- the default course validates both marks with ``layline`` and ``sealeon`` on seeds 1, 2 and 3 (the
  paper's pilot in about 1450-1800 s, ``layline`` faster to mark 1 and to the finish on average);
- all three pilots finish paper 1's upwind scenario, and ``alves`` keeps within its beating band
  (half-width + 10 %);
- with gusts and sensor noise on, ``layline`` never tacks twice within its minimum tack interval,
  even when a narrow corridor asks it to tack all the time.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from sail_bringup.engine import RunOptions, get_engine
from sail_bringup.mission import load_mission
from sail_pilot.guidance import validate_params

pytestmark = pytest.mark.slow

OPTS = RunOptions(progress=False, plots=False)


def _run(tmp: Path, name: str, pilot: str, overrides=()):
    mission = load_mission(name, list(overrides), pilot=pilot)
    return mission, get_engine("inprocess")(mission, tmp / f"{name}-{pilot}", OPTS).summary


def test_default_course_validates_both_marks_and_layline_is_fastest(tmp_path: Path) -> None:
    wp1: dict[str, list[float]] = {"sealeon": [], "layline": []}
    wp2: dict[str, list[float]] = {"sealeon": [], "layline": []}
    for seed in (1, 2, 3):
        for pilot in ("sealeon", "layline"):
            _, s = _run(tmp_path, "default", pilot, [f"seed={seed}"])
            t1, t2 = (w["validated_s"] for w in s["waypoints"])
            assert s["success"] and s["completed"], (pilot, seed, s)
            assert t1 is not None and t2 is not None and 0.0 < t1 < t2 <= 1823.0
            assert s["distance_m"] > 1200.0 + 1300.0  # the two legs, and a beat is longer than its leg
            wp1[pilot].append(t1)
            wp2[pilot].append(t2)
    print("WP1", wp1, "WP2", wp2)
    mean = {p: sum(v) / len(v) for p, v in wp2.items()}
    # the course is placed to take about 1700-1800 s with the paper's pilot (seeds 1-3: 1450-1790 s)
    assert 1450.0 <= mean["sealeon"] <= 1823.0
    # tacking on the layline beats the SeaLeon rule, to the first mark and to the finish
    assert sum(wp1["layline"]) <= sum(wp1["sealeon"])
    assert mean["layline"] < mean["sealeon"]


@pytest.mark.parametrize("pilot", ["alves", "sealeon", "layline"])
def test_all_pilots_finish_paper1_upwind(tmp_path: Path, pilot: str) -> None:
    mission, s = _run(tmp_path, "paper1_upwind", pilot)
    assert s["success"], s
    assert s["waypoints"][0]["validated_s"] < mission.duration_s
    if pilot == "alves":
        half_width_m = validate_params("alves", mission.pilot["strategy_params"]).band_half_width_m
        assert s["waypoints"][0]["max_abs_cross_track_m"] <= 1.1 * half_width_m
        assert s["commanded_tacks"] >= 2  # it really beat inside the band


def test_layline_respects_its_minimum_tack_interval_in_gusts_and_noise(tmp_path: Path) -> None:
    overrides = ["pilot.strategy_params.corridor_half_width_m=10", "environment.wind.gusts.dir_sigma_deg=12",
                 "duration_s=900"]
    mission, s = _run(tmp_path, "default", "layline", overrides)
    assert mission.sensors.wind_vane.angle_sigma_rad > 0 and mission.sensors.gps.position_sigma_m > 0
    min_interval_s = validate_params("layline", mission.pilot["strategy_params"]).min_tack_interval_s
    assert s["commanded_tacks"] >= 10  # the narrow corridor keeps asking for tacks
    assert s["min_commanded_tack_interval_s"] >= min_interval_s - 1e-6
    assert s["min_tack_interval_s"] >= min_interval_s - 5.0  # the physical tacks follow the commands
