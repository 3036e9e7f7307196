"""``sailbot vpp`` end to end: the files it writes load in sail_pilot's Polar; bad input exits non-zero."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sail_pilot.polar import Polar

SAILBOT = [sys.executable, "-m", "sail_bringup.cli.main", "vpp"]


def _run(*args: str, timeout: float = 300.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*SAILBOT, *args], capture_output=True, text=True, timeout=timeout)


@pytest.mark.slow
def test_both_methods_write_the_three_files_that_the_pilot_loads(tmp_path: Path) -> None:
    out = tmp_path / "vpp"
    res = _run("--boat", "robot_1m8", "--tws-kn", "6,12", "--twa-deg", "20,45,90,135,180", "--method", "both",
               "--out", str(out))
    assert res.returncode == 0, res.stderr[-2000:]
    for name in ("polar.csv", "polar.json", "polar.png", "compare.csv", "simulation/polar.json"):
        assert (out / name).is_file(), name
    assert "largest deviation" in res.stdout
    doc = json.loads((out / "polar.json").read_text())
    assert doc["format"] == "sailbot-polar/1" and doc["boat"] == "robot_1m8" and doc["method"] == "equilibrium"
    assert doc["model_version"].startswith("sail_sim ")
    assert doc["vpp"]["cross_check"]["max_abs_deviation"] < 0.05
    assert len(doc["vmg"]) == 2 and all(33.0 < r["upwind_twa_deg"] < 60.0 for r in doc["vmg"])
    polar = Polar.load(out)
    assert polar.has_sheet and polar.speed_mps.shape == (2, 5)
    np.testing.assert_allclose(polar.twa_rad, np.radians([20, 45, 90, 135, 180]))
    assert polar.boat_speed_mps(12 * 1852 / 3600, np.radians(90)) == pytest.approx(polar.speed_mps[1, 2])
    from_csv = Polar.from_csv(out / "polar.csv")
    np.testing.assert_allclose(from_csv.speed_mps, polar.speed_mps, rtol=1e-5)
    with (out / "compare.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0][0] == "tws_mps" and len(rows) == 3


@pytest.mark.slow
def test_the_simulation_on_two_threads_writes_the_same_polar(tmp_path: Path) -> None:
    """--threads 2: the scan's batches (2 TWS x 16 TWA x 10 sheets = 320 boats) on two threads, the same files."""
    runs = {}
    for threads in ("1", "2"):
        out = tmp_path / f"t{threads}"
        res = _run("--boat", "robot_1m8", "--tws-kn", "6,12", "--twa-deg", "40:175:9", "--method", "simulation",
                   "--threads", threads, "--no-plot", "--out", str(out))
        assert res.returncode == 0, res.stderr[-2000:]
        assert ("on 2 threads" in res.stdout) == (threads == "2"), res.stdout
        doc = json.loads((out / "polar.json").read_text())
        doc["vpp"].pop("wall_s", None)
        runs[threads] = ((out / "polar.csv").read_bytes(), doc)
    assert runs["2"] == runs["1"]
    lines = runs["1"][0].decode().splitlines()
    assert len(lines) == 3 and len(lines[0].split(",")) == 17  # the TWA header, a row per TWS


def test_not_converged_cells_are_empty_in_csv_and_null_in_json(tmp_path: Path) -> None:
    from sail_sim.boat import load_boat
    from sail_sim.vpp.equilibrium import equilibrium_polar
    from sail_sim.vpp.grid import VppGrid
    from sail_sim.vpp.newton import FAILED
    from sail_sim.vpp.output import write_polar

    res = equilibrium_polar(load_boat("robot_1m8"), VppGrid.from_specs(tws_kn="8", twa_deg="60,90"))
    res.status[0, 1] = FAILED  # as a solver failure leaves it
    res.speed_mps[0, 1] = np.nan
    write_polar(res, tmp_path)
    line = (tmp_path / "polar.csv").read_text().splitlines()[1].split(",")
    assert line[2] == "" and float(line[1]) > 0.0
    doc = json.loads((tmp_path / "polar.json").read_text())
    assert doc["boat_speed_mps"][0][1] is None and doc["converged"] == [[True, False]]
    assert doc["cell_status"] == [["converged", "failed"]]
    polar = Polar.load(tmp_path)
    assert np.isnan(polar.speed_mps[0, 1])


@pytest.mark.parametrize(("args", "match"), [
    (["--boat", "robot_1m8", "--tws-kn", ""], "--tws-kn: the grid is empty"),
    (["--boat", "robot_1m8", "--tws-kn", "0,8"], "--tws-kn: 0 kn is not allowed"),
    (["--boat", "robot_1m8", "--tws-mps", "-1"], "--tws-mps: -1 m/s is not allowed"),
    (["--boat", "robot_1m8", "--twa-deg", "30:200:10"], r"--twa-deg: 190 deg is outside \[0, 180\]"),
    (["--boat", "robot_1m8", "--twa-deg", "-10"], r"--twa-deg: -10 deg is outside"),
    (["--boat", "/nonexistent/boat.yaml"], r"boat( file)? '/nonexistent/boat.yaml' (not found|does not exist)"),
    (["--boat", "no_such_preset"], "known boats: "),
    (["--boat", "robot_1m8", "--trim-keep", "0.5"], r"--trim-keep 0.5 is out of range; allowed: 0.9-1.0"),
    (["--boat", "robot_1m8", "--threads", "0"], r"--threads 0 is out of range; allowed: 1-\d+ \(the CPUs this"),
])
def test_bad_input_gets_a_clear_error_and_exit_2(tmp_path: Path, args: list[str], match: str) -> None:
    import re

    res = _run(*args, "--out", str(tmp_path / "o"), timeout=120.0)
    assert res.returncode == 2, res.stdout + res.stderr
    assert re.search(match, res.stderr), res.stderr
    assert res.stderr.startswith("sailbot vpp: error: ")
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("boat", ["first_class_8", "robot_1m8", "microtransat_2m4"])
def test_committed_polars_load_and_pass_the_sanity_limits(boat: str) -> None:
    """config/polars/<boat>: every cell converged, VMG angles within BOATS.md's limits, under 1.3x hull speed."""
    from sail_bringup.engine.world import find_polar
    from sail_sim.boat import load_boat

    path = find_polar(boat)
    assert path is not None and path.name == boat
    polar = Polar.load(path)
    doc = json.loads((path / "polar.json").read_text())
    assert polar.boat == boat and polar.method == "equilibrium" and polar.has_sheet
    assert polar.speed_mps.shape == (7, 31) and np.all(np.isfinite(polar.speed_mps))
    assert all(all(row) for row in doc["converged"])
    hs = load_boat(boat).hull_speed_mps
    kn12 = polar.tws_mps <= 12 * 1852 / 3600 + 1e-9
    assert np.max(polar.speed_mps[kn12]) < 1.3 * hs
    for r in polar.vmg:  # 20 kn: see test_vpp_physics.test_best_upwind_vmg_angle_in_20_kn
        if r.tws_mps < 17 * 1852 / 3600:
            assert np.radians(33.0) < r.upwind_twa_rad < np.radians(60.0)
        assert r.downwind_twa_rad > np.radians(120.0) and r.downwind_vmg_mps > r.upwind_vmg_mps
    assert doc["model_version"].startswith("sail_sim ") and " boat " in doc["model_version"]
