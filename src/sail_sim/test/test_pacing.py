"""The wall-clock pacing core of sim_node: steady ticks, spread-out catch-up, overruns."""

from __future__ import annotations

import pytest

from sail_sim.errors import SimulatorError
from sail_sim.pacing import CATCH_UP_FACTOR, MAX_TICK_S, MIN_TICK_S, Pacer, tick_period_s


def test_one_tick_is_one_clock_period_within_the_limits() -> None:
    assert tick_period_s(50.0, 0.1) == pytest.approx(0.002)
    assert tick_period_s(1.0, 0.1) == MAX_TICK_S  # slow: no busier than 200 Hz
    assert tick_period_s(1000.0, 0.1) == MIN_TICK_S  # fast: no faster than 1 kHz


@pytest.mark.parametrize("rtf, period", [(0.0, 0.1), (-1.0, 0.1), (float("nan"), 0.1), (10.0, 0.0)])
def test_bad_rates_are_refused(rtf: float, period: float) -> None:
    with pytest.raises(SimulatorError, match="must be > 0"):
        tick_period_s(rtf, period)


def test_steady_ticks_advance_by_the_real_time_factor() -> None:
    p = Pacer(50.0, 0.002, 0.5, 0.05)
    p.anchor(100.0, 0.0)
    sim = 0.0
    for k in range(1, 501):  # one wall second of on-time ticks
        step = p.target(100.0 + k * 0.002, sim)
        assert not step.overrun
        sim = step.target_s
    assert sim == pytest.approx(50.0)
    assert p.overruns == 0


def test_a_late_tick_is_caught_up_over_several_ticks_not_in_one_burst() -> None:
    p = Pacer(50.0, 0.002, 0.5, 0.05)
    p.anchor(0.0, 0.0)
    first = p.target(0.030, 0.0)  # 30 ms late: 1.5 s of simulated time due
    assert first.behind_s == pytest.approx(1.5)
    assert first.target_s == pytest.approx(CATCH_UP_FACTOR * 50.0 * 0.002)  # only 0.2 s this tick
    sim, wall, ticks = first.target_s, 0.030, 1
    while p.target(wall, sim).behind_s > 1e-9:
        wall += 0.002
        sim = p.target(wall, sim).target_s
        ticks += 1
    assert 10 <= ticks <= 20  # the 1.5 s backlog took about 15 ticks at twice the nominal rate
    assert p.overruns == 0


def test_falling_too_far_behind_is_an_overrun_and_drops_the_backlog() -> None:
    p = Pacer(10.0, 0.005, 0.5, 0.05)
    p.anchor(0.0, 0.0)
    step = p.target(2.0, 1.0)  # 20 s due, 1 s done: 19 s behind, more than 0.5 s x 10
    assert step.overrun and p.overruns == 1
    assert step.target_s == pytest.approx(1.05)  # one physics step, from a new anchor
    after = p.target(2.1, 1.05)  # paced from the new anchor: 1.0 + 0.1 s x 10 = 2.0 s due
    assert not after.overrun
    assert after.behind_s == pytest.approx(0.95)
    assert after.target_s == pytest.approx(1.05 + CATCH_UP_FACTOR * 10.0 * 0.005)  # spread out again


def test_resuming_after_a_pause_does_not_count_the_pause() -> None:
    p = Pacer(20.0, 0.005, 0.5, 0.05)
    p.anchor(0.0, 0.0)
    assert p.target(0.005, 0.0).target_s == pytest.approx(0.1)
    p.anchor(60.0, 0.1)  # paused for a minute, then resumed
    step = p.target(60.005, 0.1)
    assert not step.overrun and step.target_s == pytest.approx(0.2)


@pytest.mark.parametrize("kw", [{"real_time_factor": 0.0}, {"tick_s": 0.0}, {"max_behind_wall_s": -1.0},
                                {"dt_s": float("inf")}])
def test_bad_pacer_settings_are_refused(kw: dict[str, float]) -> None:
    args = {"real_time_factor": 10.0, "tick_s": 0.005, "max_behind_wall_s": 0.5, "dt_s": 0.05} | kw
    with pytest.raises(SimulatorError, match=next(iter(kw))):
        Pacer(**args)
