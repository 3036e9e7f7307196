"""The sail stage's reef on a real run (in-process engine: the pilot, the simulator, the polar).

On a close reach in 9 m/s (17.5 kn) the First Class 8's polar reefs (``vpp.reef`` of
config/polars/first_class_8/polar.json). The sail stage must reef as the polar says and the
simulated boat must follow: it heels less and reaches the mark sooner than the same boat that
cannot reef (``sail_plan.reef_min: 1``, its own polar computed here at full hoist), so the speed the
polar promises is really there in the dynamics.
"""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest
import yaml

from sail_bringup.engine import RunOptions
from sail_bringup.engine.inprocess import run_inprocess
from sail_bringup.mission import load_mission
from sail_msgs_py.paths import CONFIG_ENV, config_dir
from sail_sim.boat import load_boat
from sail_sim.vpp.equilibrium import equilibrium_polar
from sail_sim.vpp.grid import VppGrid
from sail_sim.vpp.output import write_polar
from sail_sim.vpp.sail_sets import best_set_polar

pytestmark = pytest.mark.slow

MISSION = Path(__file__).resolve().parent / "data" / "close_reach_reef.yaml"
OPTS = RunOptions(progress=False, plots=False)


def _full_hoist_config(tmp: Path) -> Path:
    """A config folder with a First Class 8 that cannot reef and its polar (full hoist everywhere)."""
    cfg = tmp / "config"
    (cfg / "boats").mkdir(parents=True)
    doc = yaml.safe_load((config_dir() / "boats" / "first_class_8.yaml").read_text())
    doc["name"] = "first_class_8_full_hoist"
    doc["sail_plan"]["reef_min"] = {"value": 1.0, "unit": "1", "source": "test: this boat cannot reef"}
    path = cfg / "boats" / "first_class_8_full_hoist.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    boat = load_boat(path)
    grid = VppGrid.from_specs(tws_mps="7:11:1", twa_deg="30:180:10")
    write_polar(best_set_polar(boat, grid, lambda mp, g: equilibrium_polar(boat, g, mp=mp)),
                cfg / "polars" / boat.name)
    shutil.copytree(config_dir() / "polars" / "first_class_8", cfg / "polars" / "first_class_8")
    return cfg


def _mean_abs_roll(folder: Path, t0_s: float, t1_s: float) -> float:
    with (folder / "trajectory.csv").open() as f:
        rows = [r for r in csv.DictReader(f) if t0_s <= float(r["t_s"]) <= t1_s]
    return sum(abs(float(r["roll_rad"])) for r in rows) / len(rows)


def test_the_pilot_reefs_on_a_close_reach_in_a_breeze_and_it_pays(tmp_path: Path,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    reef = run_inprocess(load_mission(MISSION), tmp_path / "reef", OPTS).summary
    monkeypatch.setenv(CONFIG_ENV, str(_full_hoist_config(tmp_path)))
    full = run_inprocess(load_mission(MISSION, ["boat=first_class_8_full_hoist"]), tmp_path / "full", OPTS).summary
    assert full["boat"] == "first_class_8_full_hoist" and full["polar"] == "first_class_8_full_hoist"
    t_reef, t_full = reef["waypoints"][0]["validated_s"], full["waypoints"][0]["validated_s"]
    assert t_reef is not None and t_full is not None, (reef, full)
    assert t_reef < t_full, (t_reef, t_full)
    # reefed after its first dwell and ramp, the boat heels less on the same reach
    settle_s = 60.0
    assert _mean_abs_roll(tmp_path / "reef", settle_s, t_reef) < _mean_abs_roll(tmp_path / "full", settle_s, t_reef)
