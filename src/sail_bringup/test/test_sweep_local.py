"""Sweeps with a stand-in engine (sweep_fakes.fake_engine): validation before any run, local executor
(in-process and 2 spawned processes), failed runs, byte-identical results.csv, table.md and plots."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import pytest
import yaml

from sail_bringup.sweep import SweepError, SweepOptions, expand, experiment_from_dict, run_sweep, validate

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))  # so that spawned workers can import sweep_fakes (sys.path is passed on)
import sweep_fakes  # noqa: E402

FAKE = "sweep_fakes:fake_engine"


@pytest.fixture
def base(tmp_path: Path) -> Path:
    p = tmp_path / "tiny.yaml"
    p.write_text(yaml.safe_dump(sweep_fakes.tiny_mission(duration_s=1000.0)))
    return p


def _exp(base: Path, seeds=(1, 2, 3), periods=(0.5, 5.0), **extra):
    return experiment_from_dict({"name": "t", "base_mission": str(base),
                                 "grid": {"pilot.periods.compass_s": list(periods)}, "seeds": list(seeds),
                                 "labels": {"pilot.periods.compass_s": "compass period (s)"}, **extra}, "t.yaml")


def _opts(**kw) -> SweepOptions:
    kw.setdefault("engine", FAKE)
    kw.setdefault("progress", False)
    kw.setdefault("check_external", False)
    return SweepOptions(**kw)


def test_expand_applies_common_then_grid_then_seed(base: Path) -> None:
    exp = _exp(base, set={"duration_s": 900, "pilot.periods.course_s": 30})
    runs = expand(exp, ["waypoints.radius_m=30"])
    assert [r.run_id for r in runs] == ["s00-r00", "s00-r01", "s00-r02", "s01-r00", "s01-r01", "s01-r02"]
    r = runs[4]
    assert (r.seed, r.setting.label) == (2, "compass_s=5")
    assert r.mission["pilot"]["periods"] == {"compass_s": 5.0, "course_s": 30}
    assert r.mission["duration_s"] == 900 and r.mission["waypoints"]["radius_m"] == 30 and r.mission["seed"] == 2
    assert runs[0].mission["pilot"]["periods"]["compass_s"] == 0.5  # copies, not shared
    missions = validate(runs, check_external=False)
    assert [m.seed for m in missions] == [1, 2, 3, 1, 2, 3]


def test_bad_input_fails_before_any_run(base: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    with pytest.raises(SweepError, match=r"grid setting 0 \(compas_s=0.5\).*unknown key 'compas_s' under "
                                         r"pilot.periods; known keys: compass_s"):
        run_sweep(experiment_from_dict({"base_mission": str(base), "grid": {"pilot.periods.compas_s": [0.5]},
                                        "seeds": [1]}, "t.yaml"), out, _opts())
    with pytest.raises(SweepError, match=r"set: override 'duration_z=1'.*unknown key 'duration_z'"):
        run_sweep(_exp(base, set={"duration_z": 1}), out, _opts())
    with pytest.raises(SweepError, match=r"run s01-r00 \(compass_s=-1, seed 1\): "
                                         r".*tiny\.yaml: pilot\.periods\.compass_s: -1: "
                                         r"a number in \[0\.001, 3600\] s$"):
        run_sweep(_exp(base, periods=(0.5, -1)), out, _opts(check_external=True))
    with pytest.raises(SweepError, match=r"--jobs 0 must be an integer >= 1"):
        run_sweep(_exp(base), out, _opts(jobs=0))
    with pytest.raises(SweepError, match=r"--scheduler 'tcp://127.0.0.1:1' is only for --executor dask"):
        run_sweep(_exp(base), out, _opts(scheduler="tcp://127.0.0.1:1"))
    with pytest.raises(SweepError, match=r"--executor 'slurm' is unknown; allowed: local, dask"):
        run_sweep(_exp(base), out, _opts(executor="slurm"))
    base.unlink()
    with pytest.raises(SweepError, match=r"t.yaml: base_mission: .*tiny.yaml"):
        run_sweep(_exp(base), out, _opts())
    assert not out.exists()  # nothing started


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def test_serial_sweep_results_table_and_plots(base: Path, tmp_path: Path) -> None:
    res = run_sweep(_exp(base, seeds=(1, 2, 13)), tmp_path / "a", _opts(jobs=1))
    rows = _read(res.files["results"])
    assert [r["run_id"] for r in rows] == ["s00-r00", "s00-r01", "s00-r02", "s01-r00", "s01-r01", "s01-r02"]
    assert rows[0]["pilot.periods.compass_s"] == "0.5" and rows[0]["seed"] == "1" and rows[0]["status"] == "ok"
    v = sweep_fakes.speed_of(0.5, 1)
    assert float(rows[0]["wp1_s"]) == pytest.approx(775.0 / v, abs=0.006)
    assert float(rows[0]["wp2_s"]) == pytest.approx(1550.0 / v, abs=0.006) or rows[0]["wp2_s"] == ""
    # 0.5 s: v ~ 1.9 m/s, both marks by 1000 s; 5 s: v ~ 1.33 m/s, mark 2 (1162 s) missed
    assert rows[0]["wp2_s"] != "" and rows[0]["success"] == "true"
    assert rows[3]["wp1_s"] != "" and rows[3]["wp2_s"] == "" and rows[3]["success"] == "false"
    failed = [r for r in rows if r["status"] == "failed"]
    assert [r["run_id"] for r in failed] == ["s00-r02", "s01-r02"]
    assert "RuntimeError: fake engine: seed 13 always fails" in failed[0]["error"] and failed[0]["wp1_s"] == ""
    assert (tmp_path / "a" / "runs" / "s00-r02" / "error.txt").read_text().startswith("Traceback")
    assert res.n_failed == 2
    # every run has its own folder with the engine's outputs and the mission it ran
    m = yaml.safe_load((tmp_path / "a" / "runs" / "s01-r01" / "mission.yaml").read_text())
    assert m["seed"] == 2 and m["pilot"]["periods"]["compass_s"] == 5.0
    assert (tmp_path / "a" / "runs" / "s01-r01" / "trajectory.csv").is_file()
    # table.md: mean ± sd over the completed seeds, "not reached", failures listed
    t1 = [775.0 / sweep_fakes.speed_of(0.5, s) for s in (1, 2)]
    import statistics

    table = res.files["table"].read_text()
    cell = f"{statistics.fmean(t1):.1f} ± {statistics.stdev(t1):.1f}"
    assert f"| 0.5 | {cell} |" in table
    assert "| compass period (s) | WP1 (s) | WP2 (s) | success | tacks (made / commanded) |" in table
    assert "| not reached | 0/2 |" in table.split("| 5 |")[1].splitlines()[0] + "|"
    assert "## Failed runs (2)" in table and "`s01-r02`: RuntimeError" in table
    for name in ("trajectories", "vmg"):
        data = res.files[name].read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and 5_000 < len(data) < 200_000


def test_parallel_sweep_is_byte_identical_to_serial(base: Path, tmp_path: Path) -> None:
    exp = _exp(base, seeds=(1, 2), periods=(0.5, 2.0, 5.0))
    a = run_sweep(exp, tmp_path / "a", _opts(jobs=1, plots=False))
    b = run_sweep(exp, tmp_path / "b", _opts(jobs=2, plots=False))
    assert a.files["results"].read_bytes() == b.files["results"].read_bytes()
    assert a.files["table"].read_bytes() == b.files["table"].read_bytes()
    assert b.n_failed == 0 and len(b.records) == 6
    assert str(tmp_path) not in a.files["results"].read_text()


def test_a_worker_that_dies_fails_only_its_own_run(base: Path, tmp_path: Path) -> None:
    res = run_sweep(_exp(base, seeds=(1, sweep_fakes.CRASH_SEED, 2, 3), periods=(0.5,)), tmp_path / "c",
                    _opts(jobs=2, plots=False))
    status = {r["seed"]: (r["status"], r["error"]) for r in _read(res.files["results"])}
    assert status["66"][0] == "failed" and "worker process died while running it" in status["66"][1]
    assert [status[s] for s in ("1", "2", "3")] == [("ok", "")] * 3


def test_a_second_batch_reuses_the_live_workers() -> None:
    import os

    from sail_bringup.sweep.executors import run_local, shutdown_pools

    shutdown_pools()
    first = {pid for _, pid, err in run_local(sweep_fakes.pid_after, [0.2] * 4, jobs=2) if err is None}
    second = {pid for _, pid, err in run_local(sweep_fakes.pid_after, [0.2] * 4, jobs=2) if err is None}
    assert first and os.getpid() not in first
    assert second <= first  # the same processes: no new spawn, no second start-up
    shutdown_pools()
    third = {pid for _, pid, err in run_local(sweep_fakes.pid_after, [0.2] * 2, jobs=2) if err is None}
    assert not third & first  # after shutdown_pools, fresh processes
    shutdown_pools()



def test_a_round_on_a_pool_broken_before_it_is_submitted_reruns_each_run() -> None:
    """A worker of the live pool can die while a round is still being submitted (its first run crashed at
    once): ``submit`` then raises. Made certain here by breaking the pool first; every run must still run."""
    from concurrent.futures.process import BrokenProcessPool

    from sail_bringup.sweep.executors import run_local, shutdown_pools, worker_pool

    shutdown_pools()
    assert isinstance(worker_pool(2).submit(sweep_fakes.die, None).exception(), BrokenProcessPool)
    got = sorted(run_local(sweep_fakes.pid_after, [0.0] * 3, jobs=2))
    assert [(i, err) for i, _, err in got] == [(0, None), (1, None), (2, None)]
    shutdown_pools()
