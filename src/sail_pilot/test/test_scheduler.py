"""The task scheduler: table-1 periods, timestamps advancing by the period, the watchdog."""

from __future__ import annotations

import math
from collections import Counter

import pytest

from sail_pilot.config import TaskPeriods
from sail_pilot.errors import SchedulerError
from sail_pilot.scheduler import TaskScheduler


def _run_discrete(sched: TaskScheduler, until_s: float) -> list[tuple[float, str]]:
    log = []
    while (t := sched.next_due_s()) <= until_s:
        log += [(r.ran_at_s, r.name) for r in sched.run_due(t)]
    return log


def test_table_1_periods_in_a_discrete_event_loop() -> None:
    sched = TaskScheduler()
    periods = TaskPeriods().as_dict()
    assert periods == {"compass": 0.5, "rudder": 1.0, "gps": 10.0, "wind": 5.0, "course": 60.0, "log": 5.0}
    for name, p in periods.items():
        sched.add(name, p, lambda now: None)
    log = _run_discrete(sched, 120.0)
    counts = Counter(name for _, name in log)
    assert counts == {"compass": 241, "rudder": 121, "gps": 13, "wind": 25, "course": 3, "log": 25}
    compass_times = [t for t, n in log if n == "compass"]
    assert compass_times[:4] == [0.0, 0.5, 1.0, 1.5] and compass_times[-1] == 120.0
    assert [t for t, n in log if n == "course"] == [0.0, 60.0, 120.0]
    assert sched.overruns == []
    # same instant: insertion order (compass before rudder before gps)
    assert [n for t, n in log if t == 10.0] == ["compass", "rudder", "gps", "wind", "log"]


def test_a_fixed_step_host_runs_tasks_when_the_clock_passes_their_timestamp() -> None:
    sched = TaskScheduler()
    sched.add("compass", 0.5, lambda now: None)
    sched.add("rudder", 1.0, lambda now: None)
    ran = Counter()
    for i in range(0, 1001):  # 0.1 s physics steps for 100 s (computed, not accumulated)
        for r in sched.run_due(i * 0.1):
            ran[r.name] += 1
            assert r.ran_at_s - r.due_s < 0.1 + 1e-9
    assert ran == {"compass": 201, "rudder": 101}
    assert sched.overruns == []


def test_no_drift_over_a_long_run() -> None:
    sched = TaskScheduler(start_s=3.0)
    sched.add("compass", 0.1, lambda now: None)
    _run_discrete(sched, 3.0 + 10000.0)
    assert sched.task("compass").runs == 100001
    assert sched.next_due_s() == pytest.approx(3.0 + 10000.1, abs=1e-9)


def test_a_late_task_is_a_watchdog_overrun_and_missed_slots_are_skipped() -> None:
    sched = TaskScheduler()
    calls = []
    sched.add("rudder", 1.0, lambda now: calls.append(now))
    sched.add("course", 60.0, lambda now: None)
    sched.run_due(0.0)
    sched.run_due(1.0)
    sched.run_due(5.5)  # the host stalled: rudder was due at 2.0, found 3.5 s late
    assert calls == [0.0, 1.0, 5.5]  # one run, no burst of catch-up runs
    (ev,) = sched.drain_overruns()
    assert ev.task == "rudder" and ev.reason == "late" and ev.late_s == pytest.approx(3.5)
    assert ev.missed_runs == 3 and ev.stamp_s == 5.5
    assert sched.task("rudder").next_due_s == 6.0  # back on its grid
    sched.run_due(6.2)  # 0.2 s late is not an overrun
    assert sched.drain_overruns() == []


def test_a_run_that_reports_taking_too_long_is_an_overrun() -> None:
    sched = TaskScheduler()
    sched.add("gps", 10.0, lambda now: 12.5)  # the task reports 12.5 s of work
    sched.add("compass", 0.5, lambda now: 0.01, budget_s=0.05)
    sched.run_due(0.0)
    evs = sched.drain_overruns()
    assert [(e.task, e.reason, e.duration_s, e.budget_s) for e in evs] == [("gps", "duration", 12.5, 10.0)]
    assert sched.task("gps").overruns == 1 and sched.task("compass").overruns == 0


def test_trigger_and_set_period() -> None:
    sched = TaskScheduler()
    calls = []
    sched.add("course", 60.0, lambda now: calls.append(now))
    sched.run_due(0.0)
    sched.trigger("course", 17.0)
    assert sched.next_due_s() == 17.0
    sched.run_due(17.0)
    assert sched.next_due_s() == 77.0
    sched.set_period("course", 15.0)
    assert sched.next_due_s() == 77.0
    sched.run_due(77.0)
    assert sched.next_due_s() == 92.0 and calls == [0.0, 17.0, 77.0]


def test_bad_tasks_are_refused() -> None:
    sched = TaskScheduler()
    sched.add("a", 1.0, lambda now: None)
    with pytest.raises(SchedulerError, match="already scheduled"):
        sched.add("a", 1.0, lambda now: None)
    with pytest.raises(SchedulerError, match=r"period_s = 0\.0 must be > 0"):
        sched.add("b", 0.0, lambda now: None)
    with pytest.raises(SchedulerError, match="unknown task 'zz'; known: a"):
        sched.task("zz")
    assert TaskScheduler().next_due_s() == math.inf
