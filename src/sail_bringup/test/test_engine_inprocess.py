"""The in-process engine on short runs: files, row counts, determinism, flat streaming, CLI exit codes."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from sail_bringup.cli.main import main
from sail_bringup.engine import RunOptions, get_engine
from sail_bringup.engine.outputs import TRAJECTORY_COLUMNS
from sail_bringup.mission import MissionError, load_mission

SHORT = ["duration_s=120"]


def _run(tmp: Path, name: str, overrides=SHORT, **kw):
    mission = load_mission("default", overrides, **kw)
    return get_engine("inprocess")(mission, tmp / name, RunOptions(progress=False, plots=False))


def test_short_run_writes_every_file_with_the_expected_rows(tmp_path: Path) -> None:
    res = _run(tmp_path, "a")
    out = tmp_path / "a"
    for f in ("trajectory.csv", "events.csv", "summary.json", "mission.yaml", "pilot_log.csv"):
        assert (out / f).is_file(), f
    log = list(csv.DictReader((out / "pilot_log.csv").open()))
    assert len(log) == 25 and float(log[1]["stamp_s"]) == pytest.approx(5.0)  # the log task, every 5 s
    assert load_mission(out / "mission.yaml").raw == load_mission("default", SHORT).raw | {"name": "default"}
    rows = list(csv.DictReader((out / "trajectory.csv").open()))
    assert list(rows[0]) == [c for c, _ in TRAJECTORY_COLUMNS]
    assert len(rows) == 121  # t = 0..120 s at 1 s
    assert float(rows[-1]["t_s"]) == pytest.approx(120.0)
    summary = json.loads((out / "summary.json").read_text())
    assert summary["sim_time_s"] == pytest.approx(120.0) and summary["trajectory_rows"] == 121
    assert summary["pilot"] == "layline" and summary["seed"] == 1
    assert res.sim_time_s == pytest.approx(120.0)
    # the boat moved: distance over ground matches the trajectory
    assert summary["distance_m"] > 50.0
    # the pilot ran: a course was chosen and the rudder moved
    assert any(r["desired_yaw_enu_rad"] != "nan" for r in rows)
    assert len({r["rudder_rad"] for r in rows}) > 5


def test_same_seed_same_bytes_other_seed_other_track(tmp_path: Path) -> None:
    _run(tmp_path, "a")
    _run(tmp_path, "b")
    _run(tmp_path, "c", seed=2)
    a, b, c = ((tmp_path / x / "summary.json").read_bytes() for x in "abc")
    assert a == b
    assert (tmp_path / "a" / "trajectory.csv").read_bytes() == (tmp_path / "b" / "trajectory.csv").read_bytes()
    assert (tmp_path / "a" / "trajectory.csv").read_bytes() != (tmp_path / "c" / "trajectory.csv").read_bytes()
    assert a != c


def test_trajectory_period_option(tmp_path: Path) -> None:
    mission = load_mission("default", SHORT)
    get_engine("inprocess")(mission, tmp_path / "p", RunOptions(progress=False, plots=False, trajectory_period_s=5.0))
    assert sum(1 for _ in (tmp_path / "p" / "trajectory.csv").open()) == 1 + 25


def test_bad_input_fails_before_any_output(tmp_path: Path) -> None:
    with pytest.raises(MissionError, match=r"pilot\.strategy: 'magic': a known strategy: alves, layline"):
        load_mission("default", pilot="magic")
    bad = load_mission("default", ["environment.wind.speed_mps=-3"], check_external=False)
    with pytest.raises(MissionError,
                       match=r"default\.yaml: environment\.wind\.speed_mps: -3: a number in \[0, 60\] m/s"):
        get_engine("inprocess")(bad, tmp_path / "x", RunOptions(progress=False))
    assert not (tmp_path / "x").exists()


def test_cli_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "cli"
    argv = ["run", "default", "--engine", "inprocess", "--out", str(out), "--no-progress", "--no-plots"]
    assert main([*argv, "--set", "duration_s=60"]) == 0
    assert "default [layline, seed 1]" in capsys.readouterr().out
    assert (out / "summary.json").is_file()
    # a 60 s run cannot reach the marks: --require-success makes that a failure
    assert main([*argv, "--set", "duration_s=60", "--require-success"]) == 1
    assert main([*argv, "--set", "duration_z=60"]) == 2
    assert "unknown key 'duration_z'" in capsys.readouterr().err
    assert main([*argv, "--pilot", "nope"]) == 2
    assert "a known strategy: alves, layline, sealeon" in capsys.readouterr().err


@pytest.mark.parametrize(("override", "message"), [
    ("environment.wind.speed_mps=1e6", "environment.wind.speed_mps: 1000000.0: a number in [0, 60] m/s"),
    ("environment.current.speed_mps=1e4", "environment.current.speed_mps: 10000.0: a number in [0, 5] m/s"),
])
def test_an_absurd_wind_or_current_is_refused_naming_the_field(tmp_path: Path, override: str, message: str,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    """As a new user would try it: the run is refused before anything starts, naming the field."""
    out = tmp_path / "gale"
    assert main(["run", "default", "--engine", "inprocess", "--out", str(out), "--no-progress", "--set", override]) == 2
    err = capsys.readouterr().err
    assert "default.yaml: " + message in err and "enu_to_latlon" not in err
    assert not out.exists()


def test_a_diverging_integration_stops_the_run_with_time_state_and_culprit(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # every value is allowed, but a 0.5 s RK4 step is unstable for the 1.8 m robot in 40 m/s of wind
    out = tmp_path / "diverge"
    argv = ["run", "default", "--engine", "inprocess", "--out", str(out), "--no-progress", "--no-plots",
            "--set", "boat=robot_1m8", "--set", "dt_s=0.5", "--set", "environment.wind.speed_mps=40",
            "--set", "environment.waves.height_m=0"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "sailbot run: error: the simulation diverged at t = " in err
    assert "state: east_m=" in err and "inputs: wind " in err
    assert "most likely at fault: dt_s, the physics step (0.5 s)" in err
    assert (out / "trajectory.csv").is_file() and not (out / "summary.json").exists()


def test_a_whole_run_never_imports_rclpy(tmp_path: Path) -> None:
    code = (
        "import sys\n"
        "from sail_bringup.engine import RunOptions, get_engine\n"
        "from sail_bringup.mission import load_mission\n"
        f"get_engine('inprocess')(load_mission('default', ['duration_s=20']), {str(tmp_path / 'r')!r}, "
        "RunOptions(progress=False))\n"
        "sys.exit(3 if any(m == 'rclpy' or m.startswith('rclpy.') for m in sys.modules) else 0)\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert (tmp_path / "r" / "track.png").stat().st_size > 10_000 and (tmp_path / "r" / "vmg.png").is_file()


def test_the_loops_truth_from_the_output_row_is_published_truth() -> None:
    """The loop reads boat 0's output row itself: its truth is the one sim_node publishes from outputs()."""
    from sail_bringup.engine.inprocess import _boat_outputs, _published
    from sail_bringup.engine.world import build_world
    from sail_sim.sensors.truth import published_truth

    sim = build_world(load_mission("default")).sim
    for n in (0, 1, 250):
        sim.advance(n, 0.1, 0.5)
        row = _boat_outputs(sim)
        assert all(type(v) is float for v in row)
        assert repr(_published(row, sim.t_s)) == repr(published_truth(sim.outputs(), 0, sim.t_s))
