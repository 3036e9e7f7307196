"""``sailbot open-loop``: the CSV, the PNG, and clear errors (run as a real subprocess)."""

from __future__ import annotations

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

COLUMNS = ["t", "east_m", "north_m", "yaw_enu_rad", "u_mps", "v_mps", "r_radps", "heel_rad", "sog_mps", "awa_rad",
           "aws_mps", "sail_rad", "rudder_rad"]


def _sailbot(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "sail_bringup.cli.main", *args], capture_output=True, text=True,
                          timeout=180)


def test_beam_reach_run_writes_csv_and_png(tmp_path: Path) -> None:
    out, png = tmp_path / "ol.csv", tmp_path / "ol.png"
    res = _sailbot("open-loop", "--boat", "first_class_8", "--wind-from-deg", "0", "--wind-mps", "5",
                   "--rudder-deg", "0", "--sheet-deg", "30", "--heading-deg", "90", "--duration", "120",
                   "--current-to-deg", "90", "--current-mps", "0.2", "--waves-height-m", "0.3",
                   "--out", str(out), "--plot", str(png))
    assert res.returncode == 0, res.stderr
    with out.open() as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == COLUMNS
    assert len(rows) == 2401  # the start plus one row per 0.05 s step
    assert float(rows[-1]["t"]) == pytest.approx(120.0)
    last = rows[-1]
    assert 1.0 < float(last["u_mps"]) < 3.4  # FC8 hull speed 3.33 m/s
    assert float(last["east_m"]) > 150.0  # sailed east on the beam reach
    assert float(last["awa_rad"]) > 0.5  # wind over the port side
    assert float(last["sail_rad"]) == pytest.approx(-math.radians(30.0), abs=1e-6)  # boom to starboard, at the limit
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_input_is_a_clear_error(tmp_path: Path) -> None:
    res = _sailbot("open-loop", "--boat", "no_such_boat", "--wind-from-deg", "0", "--wind-mps", "5",
                   "--rudder-deg", "0", "--sheet-deg", "30", "--duration", "10", "--out", str(tmp_path / "x.csv"))
    assert res.returncode == 2
    assert "sailbot open-loop: error:" in res.stderr and "no_such_boat" in res.stderr
    res = _sailbot("open-loop", "--boat", "robot_1m8", "--wind-from-deg", "0", "--wind-mps", "5",
                   "--rudder-deg", "0", "--sheet-deg", "120", "--duration", "10", "--out", str(tmp_path / "x.csv"))
    assert res.returncode == 2 and "--sheet-deg" in res.stderr and "[0, 90]" in res.stderr
    assert not (tmp_path / "x.csv").exists()
