"""`sailbot run --engine graph --lockstep`: the graph's summary equals the in-process engine's, field for field.

Real node processes over real DDS (loopback, a domain per test worker). In lock-step the simulator
advances only when every node has acknowledged the step, so the result does not depend on timing:
the assertion is equality of every shared field of summary.json (no tolerance, no retry), with the
default mission's gusts, waves, current and sensor noise on.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from sail_bringup.engine.inprocess import run_inprocess
from sail_bringup.engine.registry import RunOptions
from sail_bringup.engine.summary import shared_fields
from sail_bringup.graph.run import GraphOptions, run_graph
from sail_bringup.mission import load_mission
from sail_msgs_py.paths import resolve_config

REPO = Path(__file__).resolve().parents[1]
SHORT = REPO / "tests" / "data" / "graph_short.yaml"
SAILBOT = Path(sys.executable).with_name("sailbot")


def _agree(mission_path: Path, tmp: Path) -> None:
    mission = load_mission(mission_path)
    ref = run_inprocess(mission, tmp / "inprocess", RunOptions(progress=False, plots=False))
    got = run_graph(mission, tmp / "graph", RunOptions(progress=False, plots=False),
                    GraphOptions(lockstep=True, record=False))
    assert got.summary["engine"] == "graph" and got.summary["engine_details"]["lockstep"] is True
    assert all(c == 0 for c in got.summary["engine_details"]["node_exit_codes"].values())
    assert shared_fields(got.summary) == shared_fields(ref.summary)
    assert all(w["validated_s"] is not None for w in ref.summary["waypoints"])  # a real course was sailed


@pytest.mark.ros
@pytest.mark.slow
def test_lockstep_graph_equals_inprocess_on_the_short_course(tmp_path: Path) -> None:
    _agree(SHORT, tmp_path)


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_lockstep_graph_equals_inprocess_on_the_default_mission_with_gusts_and_noise(tmp_path: Path) -> None:
    _agree(resolve_config("missions", "default"), tmp_path)


@pytest.mark.parametrize(("hil", "says"), [("gps=/dev/a,wind=/dev/b,compass=/dev/c", "physical microcontroller"),
                                           ("virtual", "--hil virtual")])
def test_lockstep_with_a_microcontroller_is_refused_before_anything_starts(tmp_path: Path, hil: str,
                                                                           says: str) -> None:
    res = subprocess.run([str(SAILBOT), "run", str(SHORT), "--lockstep", "--hil", hil, "--out", str(tmp_path / "x")],
                         capture_output=True, text=True, timeout=60, env=os.environ.copy())
    assert res.returncode == 2, res.stderr
    assert "--lockstep" in res.stderr and says in res.stderr
    assert not (tmp_path / "x").exists()


def test_lockstep_needs_the_graph_engine(tmp_path: Path) -> None:
    res = subprocess.run([str(SAILBOT), "run", str(SHORT), "--lockstep", "--engine", "inprocess", "--out",
                          str(tmp_path / "x")], capture_output=True, text=True, timeout=60, env=os.environ.copy())
    assert res.returncode == 2 and "--lockstep needs --engine graph" in res.stderr


@pytest.mark.parametrize(("args", "says"), [
    (("--lockstep", "--realtime"), "--realtime with --lockstep: lock-step nodes run flat out"),
    (("--engine", "inprocess", "--realtime"), "--realtime needs --engine graph (got --engine inprocess)"),
    (("--realtime", "--realtime-priority", "100"), "--realtime-priority 100 is out of range; allowed: 1 to 99"),
])
def test_realtime_is_refused_where_it_cannot_apply_before_anything_starts(tmp_path: Path, args: tuple[str, ...],
                                                                         says: str) -> None:
    res = subprocess.run([str(SAILBOT), "run", str(SHORT), *args, "--out", str(tmp_path / "x")],
                         capture_output=True, text=True, timeout=60, env=os.environ.copy())
    assert res.returncode == 2 and says in res.stderr, res.stderr
    assert not (tmp_path / "x").exists()
