"""Sweep outputs from hand-made records: the table cells, results.csv formatting, VMG resampling, tracks."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sail_bringup.sweep.experiment import Setting, experiment_from_dict
from sail_bringup.sweep.plan import RunSpec
from sail_bringup.sweep.plots import vmg_on_grid
from sail_bringup.sweep.results import results_csv_text
from sail_bringup.sweep.runner import failed_record, read_track, record_from_result
from sail_bringup.sweep.table import NOT_REACHED, fmt_mean_sd, mark_cell, mean_sd, summarise, table_markdown


def test_cells() -> None:
    assert mean_sd([900.0, 910.0, 920.0]) == (910.0, 10.0)
    assert fmt_mean_sd([900.0, 910.0, 920.0]) == "910.0 ± 10.0"
    assert fmt_mean_sd([912.74]) == "912.7" and fmt_mean_sd([]) == "-" and fmt_mean_sd([math.nan]) == "-"
    assert mark_cell([], 10) == NOT_REACHED == "not reached"
    assert mark_cell([1000.0, 1010.0], 2) == "1005.0 ± 7.1"
    assert mark_cell([1000.0, 1010.0], 10) == "1005.0 ± 7.1 (2/10)"


def _spec(i: int, j: int, value: float, seed: int) -> RunSpec:
    return RunSpec(f"s{i:02d}-r{j:02d}", Setting(i, f"compass_s={value:g}", {"pilot.periods.compass_s": value}),
                   seed, {}, "m.yaml")


def test_results_and_table_from_records(tmp_path: Path) -> None:
    (tmp_path / "m.yaml").write_text("name: m\n")
    exp = experiment_from_dict({"base_mission": str(tmp_path / "m.yaml"),
                                "grid": {"pilot.periods.compass_s": [1.0, 4.0]}, "seeds": [1, 2],
                                "labels": {"pilot.periods.compass_s": "compass period (s)"}}, "e")
    runs = [_spec(1, 1, 4.0, 2), _spec(0, 0, 1.0, 1), _spec(0, 1, 1.0, 2), _spec(1, 0, 4.0, 1)]
    summ = {"waypoints": [{"name": "WP1", "validated_s": 912.7049}, {"name": "WP2", "validated_s": None}],
            "distance_m": 2345.678, "tacks": 7, "commanded_tacks": 9, "jibes": 1, "mean_vmg_mps": 0.81234}
    recs = {
        "s00-r00": record_from_result("s00-r00", summ, False, 1823.0),
        "s00-r01": record_from_result("s00-r01", {**summ, "waypoints": [{"name": "WP1", "validated_s": 932.9},
                                                                          {"name": "WP2", "validated_s": 1782.6}]},
                                      True, 1782.6),
        "s01-r00": record_from_result("s01-r00", {**summ, "waypoints": [{"name": "WP1", "validated_s": None}]},
                                      False, 1823.0),
        "s01-r01": failed_record("s01-r01", ValueError(f"boom in {tmp_path}/runs/s01-r01\nsecond line")),
    }
    for rid, frac in (("s00-r00", 0.2), ("s00-r01", 0.3), ("s01-r00", 0.12345)):
        recs[rid].update(maneuver_frac=frac, mean_stw_mps=2.0 + frac)
    text = results_csv_text(exp, runs, recs, 2, scrub=[str(tmp_path)])
    lines = text.splitlines()
    assert lines[0] == ("run_id,setting,pilot.periods.compass_s,seed,status,success,wp1_s,wp2_s,sim_time_s,"
                        "distance_m,tacks,commanded_tacks,jibes,maneuver_frac,mean_stw_mps,mean_vmg_mps,error")
    assert lines[1] == "s00-r00,compass_s=1,1,1,ok,false,912.70,,1823.00,2345.7,7,9,1,0.200,2.200,0.812,"
    assert lines[2] == "s00-r01,compass_s=1,1,2,ok,true,932.90,1782.60,1782.60,2345.7,7,9,1,0.300,2.300,0.812,"
    assert lines[3] == "s01-r00,compass_s=4,4,1,ok,false,,,1823.00,2345.7,7,9,1,0.123,2.123,0.812,"
    assert lines[4] == "s01-r01,compass_s=4,4,2,failed,,,,,,,,,,,,ValueError: boom in runs/s01-r01 second line"
    stats = summarise(runs, recs, 2)
    assert [(s.n_runs, s.n_ok, s.n_success) for s in stats] == [(2, 2, 1), (2, 1, 0)]
    md = table_markdown(exp, stats, ["WP1", "WP2"], "default")
    assert ("| compass period (s) | WP1 (s) | WP2 (s) | success | tacks (made / commanded) | time tacking or "
            "jibing (%) | distance (m) | mean VMG (m/s) | failed runs |") in md
    assert ("| 1 | 922.8 ± 14.3 | 1782.6 (1/2) | 1/2 | 7.0 ± 0.0 / 9.0 ± 0.0 | 25 ± 7 | 2346 ± 0 | 0.812 ± 0.000 "
            "| 0/2 |") in md
    assert "| 4 | not reached | not reached | 0/1 | 7.0 / 9.0 | 12 | 2346 | 0.812 | 1/2 |" in md
    assert "- `s01-r01`: ValueError: boom in" in md


def test_read_track_decimates_and_keeps_the_last_row(tmp_path: Path) -> None:
    p = tmp_path / "trajectory.csv"
    rows = ["t_s,east_m,north_m,vmg_mps,mode,u_water_mps"]
    rows += [f"{t},{t * 2},{-t},{0.5},{'tacking' if t % 10 == 0 else 'upwind'},{1 + t % 2}" for t in range(2501)]
    p.write_text("\n".join(rows) + "\n")
    tr, maneuver_frac, stw = read_track(p, max_points=1000)
    assert maneuver_frac == pytest.approx(251 / 2501) and stw == pytest.approx((1251 + 2 * 1250) / 2501)
    assert tr["t_s"][:2] == [0.0, 3.0] and tr["t_s"][-1] == 2500.0 and len(tr["t_s"]) <= 1001
    assert tr["east_m"][-1] == 5000.0 and tr["north_m"][-1] == -2500.0
    tr, frac, stw = read_track(tmp_path / "missing.csv")
    assert tr == {"t_s": [], "east_m": [], "north_m": [], "vmg_mps": []} and math.isnan(frac) and math.isnan(stw)


def test_vmg_on_grid_means_over_the_runs_still_sailing() -> None:
    a = {"track": {"t_s": [0.0, 100.0], "vmg_mps": [1.0, 1.0]}}
    b = {"track": {"t_s": [0.0, 200.0], "vmg_mps": [2.0, 2.0]}}
    t, mean, sd, n = vmg_on_grid([a, b], step_s=10.0, smooth_s=10.0)
    assert t[0] == 0.0 and t[-1] == 200.0
    assert mean[t <= 100.0] == pytest.approx(1.5) and mean[t > 100.0] == pytest.approx(2.0)
    assert np.all(n[t <= 100.0] == 2) and np.all(n[t > 100.0] == 1)
    assert sd[0] == pytest.approx(math.sqrt(0.5)) and np.all(sd[t > 100.0] == 0.0)
