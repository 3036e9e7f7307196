"""The pilot's reef decision (sail_pilot.reef) and the sail stage around it: polar's reef, dead band, dwell;
the spinnaker flies at full hoist and comes down at the finish."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sail_pilot.config import SailControllerConfig
from sail_pilot.errors import PolarError
from sail_pilot.modes import SheetSource
from sail_pilot.polar import Polar
from sail_pilot.reef import FULL_HOIST, ReefDecider
from sail_pilot.sail_set import SPINNAKER, UPWIND
from sail_pilot.stages import SailRequest, SailStage

TWS_MPS = [3.0, 5.0, 7.0, 9.0]
TWA_DEG = [40, 90, 150]
REEF = [[1.0, 1.0, 1.0],   # light air: full sail everywhere
        [1.0, 1.0, 1.0],
        [0.8, 1.0, 1.0],   # 7 m/s: reef close-hauled only
        [0.6, 0.8, 1.0]]   # 9 m/s: deeper, and on the beam too
SETS = [["upwind", "upwind", "spinnaker"]] * 4


def _polar() -> Polar:
    speed = [[1.0 + 0.1 * i + 0.01 * a for a in TWA_DEG] for i in range(len(TWS_MPS))]
    return Polar(TWS_MPS, np.radians(TWA_DEG), speed, sail_sets=SETS, reef=REEF)


def test_reef_only_past_the_dead_band_and_shake_out_only_below_it() -> None:
    d = ReefDecider(_polar(), margin_mps=1.0, min_dwell_s=0.0)
    up = math.radians(40.0)
    assert d.update(0.0, 4.0, up) == FULL_HOIST
    assert d.update(1.0, 5.8, up) == FULL_HOIST             # reef(4.8) = 1: not yet
    assert d.update(2.0, 8.0, up) == pytest.approx(0.8)     # reef(7) = 0.8 even 1 m/s below the wind now
    assert d.update(3.0, 7.0, up) == pytest.approx(0.8)     # a lull inside the band: the reef stays in
    assert d.update(4.0, 10.0, -up) == pytest.approx(0.6)   # more wind, other tack: deeper
    assert d.update(5.0, 8.5, up) == pytest.approx(0.6)     # reef(9.5) = 0.6: held
    assert d.update(6.0, 7.0, up) == pytest.approx(0.7)     # reef(8) = 0.7 > 0.6: shaken out to it
    assert d.update(7.0, 4.0, up) == FULL_HOIST
    assert d.polar_reef(9.0, math.radians(150.0)) == FULL_HOIST  # running: never reefed


def test_no_second_reef_change_within_the_dwell() -> None:
    d = ReefDecider(_polar(), margin_mps=0.5, min_dwell_s=30.0)
    up = math.radians(40.0)
    assert d.update(0.0, 9.0, up) < FULL_HOIST
    assert d.update(10.0, 3.0, up) < FULL_HOIST              # the wind dies 10 s later: too soon
    assert d.update(31.0, 3.0, up) == FULL_HOIST


def test_bad_settings_and_a_polar_without_reef_are_refused() -> None:
    bare = Polar(TWS_MPS, np.radians(TWA_DEG), [[1.0] * 3] * 4)
    with pytest.raises(ValueError, match="no reef grid"):
        ReefDecider(bare)
    with pytest.raises(ValueError, match="margin_mps"):
        ReefDecider(_polar(), margin_mps=-1.0)
    with pytest.raises(PolarError, match=r"vpp\.reef"):
        Polar(TWS_MPS, np.radians(TWA_DEG), [[1.0] * 3] * 4, reef=[[1.5] * 3] * 4)


def test_polar_keeps_its_reef_through_save_and_load(tmp_path: Path) -> None:
    _polar().save(tmp_path)
    back = Polar.load(tmp_path)
    assert back.reef is not None
    np.testing.assert_allclose(back.reef, REEF)
    assert back.reef_fraction(8.0, math.radians(40.0)) == pytest.approx(0.7)  # bilinear between 7 and 9 m/s


def _req(t_s: float, tws: float, twa_deg: float, done: bool = False) -> SailRequest:
    twa = math.radians(twa_deg)
    if done:
        return SailRequest(tws, twa, twa, twa, override_sheet_rad=math.pi / 2, override_source=SheetSource.DONE,
                           stamp_s=t_s)
    return SailRequest(tws, twa, twa, twa, stamp_s=t_s)


def test_sail_stage_reefs_by_the_polar_and_flies_the_spinnaker_at_full_hoist() -> None:
    stage = SailStage(SailControllerConfig(sail_set_dwell_s=0.0, reef_dwell_s=0.0), _polar())
    stage.step(_req(0.0, 9.5, 40.0))
    assert stage.sail_set == UPWIND and stage.reef == pytest.approx(0.65)  # reef(9.5 - 1 m/s margin)
    stage.step(_req(1.0, 9.5, 160.0))           # bearing away onto a run: the spinnaker goes up, unreefed
    assert stage.sail_set == SPINNAKER and stage.reef == FULL_HOIST
    off = SailStage(SailControllerConfig(reef=False), _polar())
    off.step(_req(0.0, 9.5, 40.0))
    assert off.reef == FULL_HOIST


def test_the_spinnaker_comes_down_at_the_finish_whatever_the_dwell() -> None:
    stage = SailStage(SailControllerConfig(sail_set_dwell_s=600.0), _polar())
    stage.step(_req(0.0, 4.0, 160.0))
    assert stage.sail_set == SPINNAKER
    stage.step(_req(5.0, 4.0, 160.0, done=True))  # mission done 5 s after the hoist: still dropped
    assert stage.sail_set == UPWIND
    stage.step(_req(10.0, 4.0, 170.0, done=True))  # and it stays down while done
    assert stage.sail_set == UPWIND
