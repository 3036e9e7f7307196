"""Engine building blocks: maneuver counting, decimation, VMG, streamed CSVs and a byte-stable summary."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest

from sail_bringup.engine.metrics import ManeuverDetector, RunMetrics, cross_track_m, vmg_towards
from sail_bringup.engine.outputs import TRAJECTORY_COLUMNS, EventWriter, TrajectoryWriter, _fmt, write_summary
from sail_bringup.engine.plots import Decimator
from sail_bringup.engine.registry import ENGINES, get_engine, register_engine
from sail_bringup.errors import UsageError


def test_tack_and_jibe_are_told_apart_and_dithering_head_to_wind_is_not_a_tack() -> None:
    d = ManeuverDetector(band_rad=math.radians(15.0))
    seq_deg = [40, 30, 20, 10, 0, -10, 5, -5, 10, -10, -20, -40]  # one real tack with dithering in the band
    events = [d.update(float(i), math.radians(a)) for i, a in enumerate(seq_deg)]
    assert events.count("tack") == 1 and d.tacks == 1 and d.jibes == 0
    for i, a in enumerate([-150, -170, 180, 170, 150]):  # stern through the wind
        d.update(100.0 + i, math.radians(a))
    assert d.jibes == 1 and d.tacks == 1


def test_min_tack_interval() -> None:
    m = RunMetrics()
    for t, twa in [(0, 40), (10, -40), (50, 40), (55, -40)]:
        m.update(float(t), 0.0, 0.0, 1.0, 1.0, math.radians(twa))
    assert m.maneuvers.tacks == 3 and m.min_tack_interval_s == pytest.approx(5.0)


def test_distance_and_mean_vmg() -> None:
    m = RunMetrics()
    for k in range(11):
        m.update(float(k), 3.0 * k, 4.0 * k, 5.0, 2.0 if k % 2 else 4.0, 1.0)
    assert m.distance_m == pytest.approx(50.0)
    assert m.mean_vmg_mps == pytest.approx((6 * 4.0 + 5 * 2.0) / 11)


def test_vmg_and_cross_track_geometry() -> None:
    d, vmg = vmg_towards(0.0, 0.0, 3.0, 4.0, 0.0, 100.0)
    assert d == pytest.approx(100.0) and vmg == pytest.approx(4.0)
    assert cross_track_m(-5.0, 50.0, (0.0, 0.0), (0.0, 100.0)) == pytest.approx(5.0)  # left of a northward leg
    assert cross_track_m(7.0, 50.0, (0.0, 0.0), (0.0, 100.0)) == pytest.approx(-7.0)


def test_decimator_keeps_memory_flat_and_spans_the_run() -> None:
    dec = Decimator(("t",), max_points=100)
    for k in range(100_000):
        dec.add(float(k))
    t = dec.data["t"]
    assert len(t) < 100 and t[0] == 0.0 and t[-1] > 99_000 - 2 * dec.stride
    assert all(b - a == dec.stride for a, b in itertools.pairwise(t))


def test_trajectory_and_events_csv(tmp_path: Path) -> None:
    w = TrajectoryWriter(tmp_path / "trajectory.csv")
    row = {name: 0.5 for name, _ in TRAJECTORY_COLUMNS}
    row.update(mode="upwind", wp_index=1, dist_to_wp_m=math.nan)
    w.write(row)
    w.close()
    lines = (tmp_path / "trajectory.csv").read_text().splitlines()
    assert lines[0].split(",") == [n for n, _ in TRAJECTORY_COLUMNS]
    cells = dict(zip(lines[0].split(","), lines[1].split(","), strict=True))
    assert cells["t_s"] == "0.50" and cells["mode"] == "upwind" and cells["dist_to_wp_m"] == "nan"
    ev = EventWriter(tmp_path / "events.csv")
    ev.write(12.345, "tack", "from=10, to=20")
    ev.close()
    assert (tmp_path / "events.csv").read_text().splitlines() == ["stamp_s,kind,detail", "12.35,tack,from=10; to=20"]
    assert ev.counts == {"tack": 1}


@pytest.mark.parametrize("special", [math.nan, -math.nan, math.inf, -math.inf, np.float64("nan"), np.float64(2.5)])
@pytest.mark.parametrize("mode", ["upwind", "reinforce"])  # a mode name holding "inf" takes the slow path
def test_trajectory_rows_are_formatted_field_by_field_bytes(tmp_path: Path, special: float, mode: str) -> None:
    """A row is written in one format call; its bytes are those of formatting each field (_fmt: any
    non-finite float as ``nan``), for NaN, infinities, numpy floats, in every column."""
    w = TrajectoryWriter(tmp_path / "trajectory.csv")
    want = []
    for col, fmt in TRAJECTORY_COLUMNS:
        if fmt == "{}" or fmt == "{:d}":
            continue
        row = {name: 0.1 * i for i, (name, _) in enumerate(TRAJECTORY_COLUMNS)}
        row.update(mode=mode, wp_index=3)
        row[col] = special
        w.write(row)
        want.append(",".join(_fmt(f, row[n]) for n, f in TRAJECTORY_COLUMNS))
    w.close()
    assert (tmp_path / "trajectory.csv").read_text().splitlines()[1:] == want
    assert any("nan" in line for line in want) == (not math.isfinite(special))


def test_summary_is_byte_stable(tmp_path: Path) -> None:
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    write_summary(a, {"z": 0.1 + 0.2, "a": [1.23456, math.nan, -0.0], "m": {"y": 2, "x": None}})
    write_summary(b, {"m": {"x": None, "y": 2}, "a": [1.2345600000001, float("nan"), 0.0], "z": 0.3})
    assert a.read_bytes() == b.read_bytes()
    assert '"a": [\n    1.235,\n    null,\n    0.0\n  ]' in a.read_text()


def test_engine_registry() -> None:
    with pytest.raises(UsageError, match=r"--engine 'warp' is unknown; known engines: .*inprocess"):
        get_engine("warp")
    register_engine("fake", lambda *a: "ran")
    try:
        assert get_engine("fake")() == "ran"
    finally:
        del ENGINES["fake"]
