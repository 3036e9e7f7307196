"""A boat sailing out of a field file's area stops a graph run as it stops the in-process one.

sim_node never holds the edge value: it publishes the truth of the instant it cannot step from and the
reason on ``/sim/stopped``; the launcher ends the run there with that ``stop_reason``. In lock-step the
whole summary equals the in-process engine's, field for field; free-running, the reason is there too.
Real node processes over real DDS.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from sail_bringup.cli.main import main
from sail_bringup.engine.summary import shared_fields

SIM_TEST = Path(__file__).resolve().parents[1] / "src" / "sail_sim" / "test"
if str(SIM_TEST) not in sys.path:
    sys.path.insert(0, str(SIM_TEST))

from fieldfiles import START_Z, current_nc, wind_grib  # noqa: E402

LAT, LON = (44.0, 47.0, 0.25), (-52.0, -48.0, 0.25)
pytestmark = [pytest.mark.ros, pytest.mark.slow]


def _west_wind(lat: np.ndarray, lon: np.ndarray, t_h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return 6.0 + 0.0 * lat + 0.0 * lon + 0.0 * t_h, 0.0 * lat + 0.0 * lon + 0.0 * t_h


def _east_current(lat: np.ndarray, lon: np.ndarray, t_h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return 2.0 + 0.0 * lat + 0.0 * lon + 0.0 * t_h, 0.0 * lat + 0.0 * lon + 0.0 * t_h


@pytest.fixture(scope="module")
def swept_out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 2 m/s eastward current sweeps the boat out of a window loaded 0.01 deg around its track."""
    tmp = tmp_path_factory.mktemp("swept")
    current_nc(tmp / "cur.nc", _east_current, LAT, LON)
    wind_grib(tmp / "wind.grib2", _west_wind, LAT, LON)
    m = {
        "name": "swept_out", "boat": "microtransat_2m4", "origin": {"lat_deg": 45.5, "lon_deg": -50.0},
        "start": {"east_m": 0.0, "north_m": 0.0, "heading_deg": 0.0, "speed_mps": 1.0},
        "environment": {"start_time": START_Z, "wind": {"file": "wind.grib2"},
                        "current": {"file": "cur.nc", "margin_deg": 0.01}},
        "waypoints": {"radius_m": 50.0, "points": [{"name": "N1", "lat_deg": 45.8, "lon_deg": -50.0}]},
        "pilot": {"strategy": "layline"}, "duration_s": 3600.0, "seed": 1,
    }
    p = tmp / "mission.yaml"
    p.write_text(yaml.safe_dump(m, sort_keys=False))
    return p


def _run(mission: Path, out: Path, *extra: str) -> dict:
    assert main(["run", str(mission), "--out", str(out), "--no-progress", "--no-plots", *extra]) == 0
    return json.loads((out / "summary.json").read_text())


def test_lockstep_graph_stops_where_the_inprocess_engine_stops(swept_out: Path, tmp_path: Path) -> None:
    ref = _run(swept_out, tmp_path / "inprocess", "--engine", "inprocess")
    assert ref["stop_reason"] and "sailed out of the loaded field area" in ref["stop_reason"]
    assert ref["sim_time_s"] < 3600.0 and ref["success"] is False
    got = _run(swept_out, tmp_path / "graph", "--engine", "graph", "--lockstep", "--no-record")
    assert got["engine_details"]["stopped_by"] == "simulation stopped"
    assert all(c == 0 for c in got["engine_details"]["node_exit_codes"].values())
    assert shared_fields(got) == shared_fields(ref)


def test_free_running_graph_ends_with_the_stop_reason(swept_out: Path, tmp_path: Path) -> None:
    got = _run(swept_out, tmp_path / "graph", "--engine", "graph", "--rtf", "40")
    assert "cur.nc" in got["stop_reason"] and "sailed out of the loaded field area" in got["stop_reason"]
    assert got["success"] is False and got["sim_time_s"] < 3600.0
    assert got["engine_details"]["stopped_by"] == "simulation stopped"
    assert all(c == 0 for c in got["engine_details"]["node_exit_codes"].values())
    from rosbags.highlevel import AnyReader

    with AnyReader([tmp_path / "graph" / "bag"]) as r:  # the reason is in the bag too
        conns = [c for c in r.connections if c.topic == "/sim/stopped"]
        msgs = [r.deserialize(raw, c.msgtype) for c, _, raw in r.messages(conns)]
    assert len(msgs) == 1 and msgs[0].status[0].message == got["stop_reason"]
