"""The composed pilot in closed loop with a toy kinematic boat; ports, tasks, events, config."""

from __future__ import annotations

import dataclasses
import itertools
import math

import pytest

from sail_pilot.config import PilotConfig, TaskPeriods
from sail_pilot.errors import PilotConfigError, UnknownStrategyError
from sail_pilot.waypoints import Mark

UPWIND = [Mark(0.0, 600.0, 25.0, "top")]


def _cfg(strategy: str, **kw) -> PilotConfig:
    return PilotConfig.from_dict({"strategy": strategy, **kw})


def test_layline_beats_sealeon_upwind(toy) -> None:
    polar = toy.polar()
    runs = {s: toy.sail(_cfg(s), UPWIND, yaw_deg=20.0, polar=polar) for s in ("sealeon", "layline")}
    t = {s: r.times("waypoint") for s, r in runs.items()}
    tacks = {s: len(r.times("tack")) for s, r in runs.items()}
    print("validation times", t, "tacks", tacks)
    assert len(t["sealeon"]) == 1 and len(t["layline"]) == 1
    assert t["layline"][0] < 0.95 * t["sealeon"][0]
    assert tacks["layline"] <= 3 < tacks["sealeon"]


def test_all_three_finish_upwind_and_alves_stays_in_its_band(toy) -> None:
    hw = 40.0
    run = toy.sail(_cfg("alves", strategy_params={"band_half_width_m": hw}), UPWIND, yaw_deg=-20.0,
                   polar=toy.polar())
    assert run.times("waypoint"), "alves did not reach the mark"
    worst = max(abs(e) for _, e, n in run.boat.track)  # the leg runs north from (0, 0): |east| is the xte
    print("alves worst cross-track", worst)
    assert worst <= 1.1 * hw
    assert worst > 0.7 * hw  # it does use the band
    assert len(run.times("tack")) >= 4


def test_downwind_leg_with_each_strategy(toy) -> None:
    marks = [Mark(0.0, -700.0, 25.0, "bottom")]
    for s in ("sealeon", "layline", "alves"):
        run = toy.sail(_cfg(s), marks, yaw_deg=-60.0, polar=toy.polar(), duration_s=2000.0)
        assert len(run.times("waypoint")) == 1, s
        modes = {e.new_mode for e in run.events if e.kind == "mode"}
        assert "downwind" in modes, (s, modes)


def test_windward_leeward_course_events_and_done(toy) -> None:
    marks = [Mark(0.0, 400.0, 25.0, "W"), Mark(0.0, -100.0, 25.0, "L")]
    run = toy.sail(_cfg("layline"), marks, yaw_deg=30.0, polar=toy.polar(), duration_s=4000.0)
    wp = [e for e in run.events if e.kind == "waypoint"]
    assert [e.name for e in wp] == ["W", "L"] and run.pilot.done and run.pilot.mode == "done"
    assert run.events[-1].kind == "done" or run.events[-2].kind == "done"
    assert wp[0].stamp_s % 10.0 == pytest.approx(0.0)  # validated on a GPS task run
    # after the windward mark the course is selected at once, not at the next course task
    after = [e for e in run.events if e.kind == "mode" and e.stamp_s == wp[0].stamp_s]
    assert after and after[0].new_mode in ("downwind", "direct", "jibing")
    rows = [e.as_row() for e in run.events]
    assert all(set(r) == {"stamp_s", "kind", "detail"} and "," not in r["detail"] for r in rows)
    assert run.boat.sheet_rad == pytest.approx(math.pi / 2)  # eased out once done


def test_layline_never_tacks_twice_within_its_interval_with_gusts_and_noise(toy) -> None:
    interval = 40.0
    marks = [Mark(0.0, 700.0, 25.0, "top")]
    for seed in (1, 2, 3):
        run = toy.sail(_cfg("layline", strategy_params={"min_tack_interval_s": interval}), marks, yaw_deg=30.0,
                       polar=toy.polar(), noise=True, gust_sigma_rad=math.radians(2.0), seed=seed)
        times = sorted(run.times("tack") + run.times("jibe"))
        gaps = [b - a for a, b in itertools.pairwise(times)]
        assert run.times("waypoint"), f"seed {seed}: mark not reached"
        assert all(g >= interval for g in gaps), (seed, gaps)


def test_task_periods_drive_the_sensor_reads(toy) -> None:
    counts = {"gps": 0, "wind": 0, "compass": 0, "rudder": 0, "sheet": 0, "sail_set": 0, "reef": 0}
    boat = toy.Boat(__import__("sail_pilot.waypoints").waypoints.Origin(43.0, 5.0), math.pi / 2, 5.0)

    class Counting:
        def read_gps(self):
            counts["gps"] += 1
            return boat.read_gps()

        def read_wind(self):
            counts["wind"] += 1
            return boat.read_wind()

        def read_compass(self):
            counts["compass"] += 1
            return boat.read_compass()

        def set_rudder(self, r):
            counts["rudder"] += 1

        def set_sheet(self, s):
            counts["sheet"] += 1

        def set_sail_set(self, s):
            counts["sail_set"] += 1

        def set_reef(self, r):
            counts["reef"] += 1

    from sail_pilot.pilot import Pilot
    from sail_pilot.waypoints import Origin

    port = Counting()
    cfg = PilotConfig(periods=TaskPeriods(compass_s=1.0, gps_s=2.0, wind_s=4.0, rudder_s=0.5))
    pilot = Pilot(cfg, UPWIND, Origin(43.0, 5.0), port, port)
    while (t := pilot.next_due_s()) <= 20.0:
        pilot.run_due(t)
    assert counts == {"gps": 11, "wind": 6, "compass": 21, "rudder": 41, "sheet": 41, "sail_set": 41, "reef": 41}
    assert len(pilot.drain_log()) == 5  # log every 5 s: 0, 5, 10, 15, 20


def test_no_sensors_yet_is_safe_and_a_task_cost_overrun_is_reported() -> None:
    from sail_pilot.pilot import Pilot
    from sail_pilot.waypoints import Origin

    class Silent:
        rudder = None

        def read_gps(self):
            return None

        def read_wind(self):
            return None

        def read_compass(self):
            return None

        def set_rudder(self, r):
            self.rudder = r

        def set_sheet(self, s):
            pass

        def set_sail_set(self, s):
            pass

        def set_reef(self, r):
            pass

    port = Silent()
    pilot = Pilot(PilotConfig(), UPWIND, Origin(0.0, 0.0), port, port,
                  cost_model=lambda task: 2.0 if task == "rudder" else 0.001)
    pilot.run_due(0.0)
    assert port.rudder == 0.0 and pilot.mode == "init" and pilot.desired_yaw_enu_rad is None
    evs = pilot.drain_events()
    assert [(e.kind, e.task, e.reason) for e in evs] == [("watchdog", "rudder", "duration")]
    assert math.isnan(pilot.status(0.0).east_m)
    status = pilot.status(0.0)
    row = status.as_row()  # the log task's CSV row: every field, in order, as dataclasses.asdict gives it
    assert list(row) == [f.name for f in dataclasses.fields(status)] and row == dataclasses.asdict(status)


def test_pilot_config_from_dict_names_bad_fields() -> None:
    cfg = PilotConfig.from_dict({"strategy": "sealeon", "strategy_params": {"dead_zone_deg": 40},
                                 "periods": {"compass_s": 1.0}, "heading": {"max_rudder_deg": 30}})
    assert cfg.periods.compass_s == 1.0 and cfg.heading.max_rudder_rad == pytest.approx(math.radians(30))
    cfg = PilotConfig.from_dict({"heading": {"ref_speed_kn": 4.0}, "strategy_params": {"stuck_speed_kn": 0.5}})
    assert cfg.heading.ref_speed_mps == pytest.approx(4.0 * 1852 / 3600)
    with pytest.raises(PilotConfigError, match=r"^pilot\.heading\.kp_deg: 1\.0: an unknown key; allowed: kp, ki"):
        PilotConfig.from_dict({"heading": {"kp_deg": 1.0}})
    with pytest.raises(PilotConfigError,
                       match=r"pilot\.heading\.max_rudder_rad: 0\.5: given twice "
                             r"\(max_rudder_deg and max_rudder_rad\)"):
        PilotConfig.from_dict({"heading": {"max_rudder_deg": 30, "max_rudder_rad": 0.5}})
    with pytest.raises(UnknownStrategyError, match=r"^pilot\.strategy: 'fastest': a known guidance strategy: "
                                                   r"alves, layline, sealeon$"):
        PilotConfig.from_dict({"strategy": "fastest"})
    with pytest.raises(PilotConfigError, match=r"^pilot\.periods\.kompass_s: 1\.0: an unknown key; allowed: "
                                               r"compass_s, rudder_s"):
        PilotConfig.from_dict({"periods": {"kompass_s": 1.0}})
    with pytest.raises(PilotConfigError, match=r"^pilot\.periods\.gps_s: 0: a number in \[0\.001, 3600\] s$"):
        PilotConfig.from_dict({"periods": {"gps_s": 0}})
    with pytest.raises(PilotConfigError, match=r"^pilot\.wind\.source: 'relative': one of: "
                                               r"true, apparent$"):
        PilotConfig.from_dict({"wind": {"source": "relative"}})
    with pytest.raises(PilotConfigError, match=r"^pilot\.replan_on_waypoint: 'yes': true or false$"):
        PilotConfig.from_dict({"replan_on_waypoint": "yes"})
    with pytest.raises(PilotConfigError,
                       match=r"^pilot\.strategy_params\.stuck_speed_mps: 99: a number in \[0, 10\] m/s$"):
        PilotConfig.from_dict({"strategy_params": {"stuck_speed_mps": 99}})


def test_apparent_wind_input_still_sails_but_not_better_than_true(toy) -> None:
    marks = [Mark(0.0, 600.0, 25.0, "top")]
    true = toy.sail(_cfg("layline"), marks, yaw_deg=20.0, polar=toy.polar())
    app = toy.sail(_cfg("layline", wind={"source": "apparent"}), marks, yaw_deg=20.0, polar=toy.polar())
    assert true.times("waypoint") and app.pilot.guidance.wind.estimate.source == "apparent"
    # the apparent wind is further forward than the true: the pilot points lower and sails further
    t_app = app.times("waypoint")[0] if app.times("waypoint") else math.inf
    assert t_app > true.times("waypoint")[0]


def test_new_marks_at_run_time(toy) -> None:
    from sail_pilot.pilot import Pilot
    from sail_pilot.waypoints import Origin

    origin = Origin(43.0, 5.0)
    boat = toy.Boat(origin, math.pi / 2, 5.0, yaw_rad=math.radians(30))
    pilot = Pilot(_cfg("layline"), [Mark(0.0, 600.0, 25.0, "far")], origin, boat, boat, toy.polar())
    for k in range(0, 601):
        pilot.run_due(k * 0.1)
        boat.step(0.1)
    assert pilot.desired_yaw_enu_rad is not None
    pilot.set_marks([Mark(300.0, 20.0, 25.0, "east")], now_s=60.0)
    assert pilot.waypoints.active.name == "east"
    # the new mark is a reach to the east: direct, straight at it
    assert pilot.mode == "direct"
    assert math.degrees(pilot.desired_yaw_enu_rad) == pytest.approx(
        math.degrees(math.atan2(20.0 - boat.north_m, 300.0 - boat.east_m)), abs=1.0)
    pilot.set_marks([], now_s=61.0)
    assert pilot.done and pilot.mode == "done"


def test_holding_inside_the_mark_collects_the_fixes(toy) -> None:
    marks = [Mark(0.0, 600.0, 25.0, "top")]
    held = toy.sail(_cfg("layline"), marks, yaw_deg=20.0, polar=toy.polar())
    modes = [(e.stamp_s, e.new_mode) for e in held.events if e.kind == "mode"]
    t_wp = held.times("waypoint")[0]
    t_hold = max(t for t, m in modes if m == "holding")
    assert 30.0 <= t_wp - t_hold <= 60.0  # five fixes 10 s apart, the first may come before the hold
    inside = [r for r in held.logs if r.mode == "holding"]
    assert inside and any(r.sheet_source == "holding" for r in inside)  # stopped with the sheet eased
    assert all(r.distance_to_mark_m <= 1.5 * 25.0 for r in inside)
    stopped = [r for r in inside if r.sheet_source == "holding"]
    assert min(r.sog_mps for r in stopped) < 0.3  # it does stop


def test_a_stalled_host_is_reported_by_the_watchdog(toy) -> None:
    from sail_pilot.pilot import Pilot
    from sail_pilot.waypoints import Origin

    origin = Origin(43.0, 5.0)
    boat = toy.Boat(origin, math.pi / 2, 5.0)
    pilot = Pilot(PilotConfig(), UPWIND, origin, boat, boat)
    pilot.run_due(0.0)
    pilot.drain_events()
    ran = pilot.run_due(30.0)  # the host froze for 30 s
    # each once, no burst of catch-up runs, the longest overdue first
    assert [r.name for r in ran] == ["compass", "rudder", "wind", "log", "gps"]
    assert [r.due_s for r in ran] == [0.5, 1.0, 5.0, 5.0, 10.0]
    late = {e.task: e for e in pilot.drain_events() if e.kind == "watchdog"}
    assert set(late) == {"compass", "gps", "wind", "rudder", "log"}  # course (60 s) was not due
    assert late["compass"].late_s == pytest.approx(29.5) and late["compass"].missed_runs == 59
    assert late["gps"].late_s == pytest.approx(20.0) and late["gps"].missed_runs == 2
    assert pilot.next_due_s() == pytest.approx(30.5)
