"""Holding inside a mark's circle: entry (close to the wind / off the wind), stop, creep back, exit."""

from __future__ import annotations

import math

import pytest

from sail_pilot.config import HoldConfig
from sail_pilot.holding import MarkHolder
from sail_pilot.waypoints import Mark

D = math.radians
NORTH = D(90.0)  # the wind comes from the north (ENU yaw 90 deg): it blows towards -y
MARK = Mark(0.0, 0.0, 25.0, "M")


def test_entry_close_to_the_wind_at_the_entry_fraction() -> None:
    h = MarkHolder(HoldConfig(entry_fraction=0.8))
    assert h.update(MARK, 0.0, -21.0, NORTH, D(45.0), 2.0) is None  # 21 m: not yet
    cmd = h.update(MARK, 0.0, -19.0, NORTH, D(45.0), 2.0)  # close-hauled, 19 m below the mark
    assert cmd is not None and h.active
    # 19 m out is outside the core (10 m): creep back towards the centre, the mark is dead upwind
    assert cmd.phase == "creep" and abs(math.degrees(NORTH - cmd.desired_yaw_enu_rad)) == pytest.approx(50.0)
    assert cmd.sheet_rad == pytest.approx(math.pi / 2)  # 2 m/s is too fast: sail depowered (eased, forward)
    cmd = h.update(MARK, 0.0, -5.0, NORTH, D(80.0), 0.5)  # in the core: stop nearly head to wind, eased
    assert cmd.phase == "stop" and math.degrees(cmd.desired_yaw_enu_rad) == pytest.approx(80.0)  # twa +10
    assert cmd.sheet_rad == pytest.approx(math.pi / 2)
    # the bow swings past the wind (twa -5): holding stays on the side it arrived on, it does not tack
    cmd = h.update(MARK, 0.0, -4.0, NORTH, D(95.0), 0.1)
    assert math.degrees(cmd.desired_yaw_enu_rad) == pytest.approx(80.0)
    # drifted back out of the core with the centre dead upwind: close-hauled on that same side
    cmd = h.update(MARK, 0.0, -15.0, NORTH, D(95.0), 0.1)
    assert cmd.phase == "creep" and math.degrees(cmd.desired_yaw_enu_rad) == pytest.approx(40.0)
    assert cmd.sheet_rad is None  # slow: the normal trim, to get going again


def test_offwind_entry_waits_until_the_boat_is_past_the_mark_downwind() -> None:
    h = MarkHolder(HoldConfig(entry_fraction=0.8, offwind_pass_fraction=0.4))
    run_yaw = D(-90.0 + 20.0)  # running south (twa 160)
    assert h.update(MARK, 5.0, 5.0, NORTH, run_yaw, 2.0) is None  # 7 m away but still upwind of it
    assert h.update(MARK, 5.0, -5.0, NORTH, run_yaw, 2.0) is None  # 5 m past: < 10 m
    cmd = h.update(MARK, 5.0, -12.0, NORTH, run_yaw, 2.0)  # 12 m downwind of it: round up now
    assert cmd is not None and cmd.phase == "creep"
    # creeping faster than allowed abaft the beam: the sail is sheeted in to depower
    assert cmd.sheet_rad == 0.0


def test_exit_beyond_the_exit_fraction_and_disabled() -> None:
    h = MarkHolder(HoldConfig(exit_fraction=1.5))
    assert h.update(MARK, 0.0, -5.0, NORTH, NORTH, 0.0) is not None
    assert h.update(MARK, 0.0, -36.0, NORTH, NORTH, 0.2) is not None  # drifted to 36 m: creep back
    assert h.update(MARK, 0.0, -38.0, NORTH, NORTH, 0.2) is None and not h.active  # 38 > 37.5: give up
    off = MarkHolder(HoldConfig(enabled=False))
    assert off.update(MARK, 0.0, 0.0, NORTH, NORTH, 0.0) is None
