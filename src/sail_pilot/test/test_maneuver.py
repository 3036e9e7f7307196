"""The maneuver guard: a started tack is finished, a tack waits for way on, recovery is never held."""

from __future__ import annotations

import math

from sail_msgs_py.frames import wrap_pi
from sail_pilot.config import ManeuverConfig
from sail_pilot.guidance import Decision
from sail_pilot.maneuver import ManeuverGuard

WIND_FROM = math.radians(90.0)  # wind from ENU north


def _d(twa_deg: float, mode: str = "upwind", maneuver: str | None = None) -> Decision:
    return Decision(wrap_pi(WIND_FROM - math.radians(twa_deg)), mode, maneuver)


def _cruise(g: ManeuverGuard, sog: float, t0: float = 0.0, t1: float = 100.0) -> None:
    t = t0
    while t <= t1:
        g.observe(t, sog, steady=True)
        t += 1.0


def test_a_turn_back_during_a_tack_waits_for_the_tack_to_end() -> None:
    g = ManeuverGuard(ManeuverConfig(way_on_fraction=None))
    current = _d(-45.0, "tacking", "tack")  # tacking from port to starboard
    back = _d(45.0, "upwind", "tack")
    assert g.admit(10.0, current, back, WIND_FROM, maneuvering="tack") is None
    assert g.pending is back and g.deferred == 1
    assert g.release(20.0, current, WIND_FROM, maneuvering="tack") is None  # still tacking
    out = g.release(40.0, current, WIND_FROM, maneuvering=None)  # the tack is over: now the turn back
    assert out is not None and out.maneuver == "tack" and g.pending is None
    # a decision for the side the boat is going to replaces the pending one, and is no new maneuver
    assert g.admit(50.0, current, back, WIND_FROM, maneuvering="tack") is None
    same = g.admit(51.0, current, _d(-50.0, "upwind", "tack"), WIND_FROM, maneuvering="tack")
    assert same is not None and same.maneuver is None and g.pending is None


def test_a_tack_waits_for_way_on_at_most_max_wait() -> None:
    g = ManeuverGuard(ManeuverConfig(way_on_fraction=0.8, speed_smoothing_s=0.1, max_wait_s=60.0))
    _cruise(g, 2.0)  # cruising at 2 m/s: the reference
    current, tack = _d(45.0), _d(-45.0, "upwind", "tack")
    g.observe(101.0, 1.0, steady=True)  # slowed down to 1 m/s (a wave, a lull, the last tack)
    assert not g.way_on() and g.admit(101.0, current, tack, WIND_FROM, None) is None
    g.observe(120.0, 1.4, steady=True)  # the reference has decayed to 1.87 m/s: 1.4 is still short
    assert g.release(120.0, current, WIND_FROM, None) is None
    g.observe(130.0, 1.7, steady=True)  # 85 % of the cruising speed: go
    out = g.release(130.0, current, WIND_FROM, None)
    assert out is not None and out.maneuver == "tack"
    # never getting its speed back, it goes after max_wait_s
    g.observe(140.0, 0.5, steady=True)
    assert g.admit(140.0, _d(-45.0), _d(45.0), WIND_FROM, None) is None
    assert g.release(199.0, _d(-45.0), WIND_FROM, None) is None
    assert g.release(201.0, _d(-45.0), WIND_FROM, None) is not None


def test_jibes_and_recovery_are_not_held_for_way_on_and_the_reference_decays() -> None:
    g = ManeuverGuard(ManeuverConfig(way_on_fraction=0.8, speed_smoothing_s=0.1, speed_ref_tau_s=100.0))
    _cruise(g, 2.0)
    g.observe(101.0, 0.5, steady=False)
    jibe = g.admit(101.0, _d(150.0, "downwind"), _d(-150.0, "downwind", "jibe"), WIND_FROM, None)
    assert jibe is not None and jibe.maneuver == "jibe"
    rec = _d(-90.0, "recovery")
    assert g.admit(101.0, _d(45.0), rec, WIND_FROM, maneuvering="tack") is rec
    before = g.speed_ref_mps
    g.observe(201.0, 0.5, steady=False)  # 100 s later: the reference has decayed by 1/e
    assert math.isclose(g.speed_ref_mps, before * math.exp(-1.0), rel_tol=1e-6)


def test_a_slow_cruise_still_needs_a_speed_to_wind_ratio_to_tack() -> None:
    g = ManeuverGuard(ManeuverConfig(way_on_fraction=0.8, min_tws_ratio=0.05, speed_smoothing_s=0.1))
    for k in range(100):  # a small robot cruising at 0.08 m/s in 2 m/s of wind
        g.observe(float(k), 0.08, steady=True, tws_mps=2.0)
    assert not g.way_on()  # 0.08 is its cruise, but below 0.05 * 2 m/s: it would stall head to wind
    assert g.admit(100.0, _d(45.0), _d(-45.0, "upwind", "tack"), WIND_FROM, None) is None
    g.observe(101.0, 0.11, steady=True, tws_mps=2.0)
    assert g.way_on() and g.release(101.0, _d(45.0), WIND_FROM, None) is not None
    off = ManeuverGuard(ManeuverConfig(way_on_fraction=0.8, min_tws_ratio=None, speed_smoothing_s=0.1))
    for k in range(100):
        off.observe(float(k), 0.08, steady=True, tws_mps=2.0)
    assert off.way_on()
