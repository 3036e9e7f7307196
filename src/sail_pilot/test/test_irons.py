"""The shared in-irons recovery: detection by lack of progress, fall off eased, build speed, hand back."""

from __future__ import annotations

import math

import pytest

from sail_msgs_py.frames import wrap_pi
from sail_pilot.config import IronsConfig, PilotConfig
from sail_pilot.errors import PilotConfigError
from sail_pilot.irons import IronsRecovery

WIND_FROM = math.radians(90.0)  # wind from ENU north
EASED = math.pi / 2


def _yaw(twa_deg: float) -> float:
    """The ENU yaw that puts the true wind at ``twa_deg`` (+ = port tack)."""
    return wrap_pi(WIND_FROM - math.radians(twa_deg))


def _twa_deg(yaw: float) -> float:
    return math.degrees(wrap_pi(WIND_FROM - yaw))


def _feed(rec: IronsRecovery, twa_of_t, desired_twa_deg: float, t0: float, t1: float):
    """Run ``update`` once a second; returns [(t, command)]."""
    out, t = [], t0
    while t <= t1 + 1e-9:
        out.append((t, rec.update(t, _yaw(twa_of_t(t)), _yaw(desired_twa_deg), WIND_FROM)))
        t += 1.0
    return out


def test_pinned_close_to_the_wind_triggers_after_the_stuck_time_and_falls_off_eased_on_its_side() -> None:
    rec = IronsRecovery(IronsConfig(stuck_time_s=30.0), EASED)
    cmds = _feed(rec, lambda t: 35.0 + 0.5 * math.sin(t), 45.0, 0.0, 40.0)  # wants 45 deg, stays at 35
    first = next(t for t, c in cmds if c is not None)
    assert first == pytest.approx(30.0, abs=1.0)
    c = cmds[-1][1]
    assert c is not None and c.phase == "fall off" and c.sheet_rad == EASED
    assert _twa_deg(c.desired_yaw_enu_rad) == pytest.approx(90.0)  # port tack stays port: never through the wind
    assert rec.recoveries == 1


def test_then_builds_speed_normally_trimmed_and_hands_back() -> None:
    c = IronsConfig(stuck_time_s=10.0, fall_off_twa_rad=math.radians(90), fall_off_tol_rad=math.radians(20),
                    build_twa_rad=math.radians(65), build_time_s=15.0)
    rec = IronsRecovery(c, EASED)
    _feed(rec, lambda t: -30.0, -50.0, 0.0, 12.0)  # starboard tack, pinned at 30 wanting 50
    assert rec.active and rec.side == -1.0
    cmds = _feed(rec, lambda t: -30.0 - 3.0 * (t - 12.0), -50.0, 13.0, 60.0)  # falling off 3 deg/s
    build = [(t, x) for t, x in cmds if x is not None and x.phase == "build"]
    t_build = build[0][0]
    assert 30.0 <= -(-30.0 - 3.0 * (t_build - 12.0)) <= 75.0  # build starts near 70 deg (90 - 20)
    assert build[0][1].sheet_rad is None  # normal trim
    assert _twa_deg(build[0][1].desired_yaw_enu_rad) == pytest.approx(-65.0)
    released = next(t for t, x in cmds if t > t_build and x is None)
    assert released == pytest.approx(t_build + 15.0, abs=1.0)
    assert not rec.active


def test_a_tack_that_swings_back_on_the_old_tack_is_irons_too() -> None:
    rec = IronsRecovery(IronsConfig(stuck_time_s=30.0), EASED)
    # starboard, wanting port close-hauled; bow swings between 16 and 58 deg and never crosses
    cmds = _feed(rec, lambda t: -37.0 - 21.0 * math.cos(2 * math.pi * t / 60.0), 45.0, 0.0, 100.0)
    started = [t for t, c in cmds if c is not None]
    assert started and started[0] <= 70.0
    assert rec.side == -1.0  # it falls off on the tack it is on


def test_steady_progress_is_left_alone_however_slow() -> None:
    rec = IronsRecovery(IronsConfig(stuck_time_s=30.0, progress_rad=math.radians(5.0)), EASED)
    # a small robot's tack: the bow crosses and falls off on the new tack at 0.35 deg/s for two minutes
    cmds = _feed(rec, lambda t: max(-60.0 + 0.35 * t * 3.0, -20.0) if t < 15 else 15.0 + 0.35 * (t - 15.0),
                 60.0, 0.0, 140.0)
    assert all(c is None for _, c in cmds)


@pytest.mark.parametrize(("twa_deg", "desired_deg"), [(100.0, 130.0), (60.0, 40.0), (44.0, 45.0)])
def test_no_trouble_off_the_wind_luffing_up_or_on_course(twa_deg: float, desired_deg: float) -> None:
    rec = IronsRecovery(IronsConfig(stuck_time_s=5.0), EASED)
    assert all(c is None for _, c in _feed(rec, lambda t: twa_deg, desired_deg, 0.0, 60.0))


def test_a_new_wanted_heading_restarts_the_clock_and_disabled_never_acts() -> None:
    rec = IronsRecovery(IronsConfig(stuck_time_s=30.0), EASED)
    _feed(rec, lambda t: 35.0, 45.0, 0.0, 25.0)
    assert all(c is None for _, c in _feed(rec, lambda t: 35.0, 55.0, 26.0, 50.0))  # new heading at 26 s
    assert _feed(rec, lambda t: 35.0, 55.0, 51.0, 60.0)[-1][1] is not None
    off = IronsRecovery(IronsConfig(enabled=False), EASED)
    assert all(c is None for _, c in _feed(off, lambda t: 35.0, 45.0, 0.0, 200.0))


def test_irons_config_is_part_of_the_pilot_config_and_checked() -> None:
    cfg = PilotConfig.from_dict({"irons": {"stuck_time_s": 45.0, "build_twa_deg": 70.0}})
    assert cfg.irons.stuck_time_s == 45.0 and cfg.irons.build_twa_rad == pytest.approx(math.radians(70.0))
    with pytest.raises(PilotConfigError, match="stuck_time_s"):
        PilotConfig.from_dict({"irons": {"stuck_time_s": 0.0}})


class _Pinned:
    """Ports of a boat pinned at a fixed heading, at rest (a boat in irons: the rudder does nothing)."""

    def __init__(self, yaw_enu_rad: float) -> None:
        self.yaw, self.t, self.sheets = yaw_enu_rad, 0.0, []

    def read_gps(self):
        from sail_msgs_py.readings import GpsReading

        return GpsReading(self.t, 0.0, 0.0, 0.0, 0.0)

    def read_wind(self):
        from sail_msgs_py.readings import WindReading

        return WindReading(self.t, wrap_pi(WIND_FROM - self.yaw), 5.0)  # at rest: apparent = true

    def read_compass(self):
        from sail_msgs_py.readings import ImuReading

        return ImuReading(self.t, self.yaw)

    def set_rudder(self, r: float) -> None:
        pass

    def set_sheet(self, s: float) -> None:
        self.sheets.append((self.t, s))

    def set_sail_set(self, sail_set: int) -> None:
        pass

    def set_reef(self, reef: float) -> None:
        pass


def test_the_pilot_takes_over_a_pinned_boat_for_any_strategy_and_hands_back() -> None:
    from sail_pilot.pilot import Pilot
    from sail_pilot.waypoints import Mark, Origin

    for strategy in ("sealeon", "alves"):
        port = _Pinned(_yaw(30.0))  # port tack, 30 deg off the wind; the mark dead upwind
        cfg = PilotConfig.from_dict({"strategy": strategy, "strategy_params": {"upwind_limit_deg": 45.0}
                                     if strategy == "alves" else {}, "periods": {"gps_s": 1.0, "wind_s": 1.0}})
        pilot = Pilot(cfg, [Mark(0.0, 1000.0, 25.0, "top")], Origin(0.0, 0.0), port, port)
        modes = []
        for k in range(0, 200):
            port.t = 0.5 * k
            pilot.run_due(port.t)
            modes.append((port.t, pilot.mode, pilot.sheet_source))
        rec = [(t, src) for t, m, src in modes if m == "recovery"]
        assert rec, (strategy, modes[-5:])
        t0 = rec[0][0]
        assert 25.0 <= t0 <= 45.0, strategy  # the stuck time (30 s) after the first decision
        assert rec[0][1] == "irons" and dict(port.sheets)[t0] == pytest.approx(math.pi / 2)  # eased right out
        phase = pilot.guidance.irons.phase
        assert _twa_deg(pilot.steer_yaw_enu_rad) == pytest.approx(90.0, abs=1.0) or phase == "build"
        assert _twa_deg(pilot.desired_yaw_enu_rad) == pytest.approx(45.0, abs=3.0)  # guidance's course is kept
        ev = [e for e in pilot.drain_events() if e.kind == "mode" and e.new_mode == "recovery"]
        assert ev and ev[0].reason.startswith("in irons")
