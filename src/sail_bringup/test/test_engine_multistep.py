"""The in-process engine advancing to its next event in one compiled call gives the bytes of stepping one dt."""

from __future__ import annotations

from pathlib import Path

import pytest

from sail_bringup.engine import RunOptions, get_engine
from sail_bringup.mission import load_mission
from sail_sim.simulator import Simulator

FILES = ("summary.json", "trajectory.csv", "events.csv", "pilot_log.csv")


def _run(out: Path, overrides: list[str]) -> dict[str, bytes]:
    mission = load_mission("default", overrides)
    get_engine("inprocess")(mission, out, RunOptions(progress=False, plots=False))
    return {f: (out / f).read_bytes() for f in FILES}


@pytest.mark.parametrize("overrides", [[], ["pilot.strategy=sealeon", "seed=3", "pilot.periods.compass_s=0.35"]],
                         ids=["default", "sealeon-odd-period"])
def test_multistep_run_is_byte_identical_to_stepping_one_dt_at_a_time(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, overrides: list[str]) -> None:
    fast = _run(tmp_path / "fast", overrides)
    monkeypatch.setattr(Simulator, "compiled_advance", False)  # the reference: one Simulator.step per loop turn
    ref = _run(tmp_path / "ref", overrides)
    for f in FILES:
        assert fast[f] == ref[f], f
    assert fast["trajectory.csv"].count(b"\n") > 1000  # the whole default course, not a stub
