"""Periodic pilot tasks on a host-driven clock, with the watchdog (paper 2, section 2.3).

The scheduler owns no clock: the host calls :meth:`TaskScheduler.run_due` with
its time (simulation seconds, or a microcontroller's tick) and may ask
:meth:`TaskScheduler.next_due_s` to jump straight to the next event
(a discrete-event loop).

Timestamps advance as on the SeaLeon: each task has a timestamp; it runs when
the clock has passed it, and after the run the timestamp is advanced by the
task's period (kept as ``phase + k * period`` so it never drifts).

Watchdog: a task found late by more than its period (the host clock jumped, or
the loop stalled) runs once, its missed slots are skipped (no burst of catch-up
runs), and a :class:`~sail_pilot.events.WatchdogOverrun` is reported. A task
function may return how long its run took (host seconds, e.g. a modelled cost
on a virtual microcontroller); a run longer than the task's budget (default:
its period) is an overrun too.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from operator import attrgetter

from sail_msgs_py.fastinit import fast_frozen_init
from sail_pilot.errors import SchedulerError
from sail_pilot.events import WatchdogOverrun

TaskFn = Callable[[float], "float | None"]
"""A task: called with the host time (s); may return the duration of its run (s)."""


@dataclass
class Task:
    """One periodic task and its bookkeeping."""

    name: str
    period_s: float
    fn: TaskFn
    phase_s: float
    budget_s: float
    k: int = 0
    runs: int = 0
    overruns: int = 0

    @property
    def next_due_s(self) -> float:
        return self.phase_s + self.k * self.period_s


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class TaskRun:
    """What :meth:`TaskScheduler.run_due` ran: the task, its timestamp, and when it actually ran."""

    name: str
    due_s: float
    ran_at_s: float
    duration_s: float | None


_NEXT_DUE = attrgetter("next_due_s")


class TaskScheduler:
    """Runs named periodic tasks when the host's clock passes their timestamps."""

    def __init__(self, start_s: float = 0.0) -> None:
        if not math.isfinite(start_s):
            raise SchedulerError(f"start_s = {start_s!r} must be finite")
        self.start_s = float(start_s)
        self._tasks: dict[str, Task] = {}
        self._order: list[str] = []
        self.overruns: list[WatchdogOverrun] = []

    def add(self, name: str, period_s: float, fn: TaskFn, *, phase_s: float = 0.0,
            budget_s: float | None = None) -> Task:
        """Add a task first due at ``start_s + phase_s``, then every ``period_s``.

        Tasks due at the same instant run in the order they were added.
        """
        if name in self._tasks:
            raise SchedulerError(f"task {name!r} is already scheduled")
        if not (math.isfinite(period_s) and period_s > 0.0):
            raise SchedulerError(f"task {name!r}: period_s = {period_s!r} must be > 0 s")
        if not (math.isfinite(phase_s) and phase_s >= 0.0):
            raise SchedulerError(f"task {name!r}: phase_s = {phase_s!r} must be >= 0 s")
        budget = period_s if budget_s is None else budget_s
        if not budget > 0.0:
            raise SchedulerError(f"task {name!r}: budget_s = {budget_s!r} must be > 0 s")
        task = Task(name, float(period_s), fn, self.start_s + phase_s, float(budget))
        self._tasks[name] = task
        self._order.append(name)
        return task

    def set_period(self, name: str, period_s: float, now_s: float | None = None) -> None:
        """Change a task's period; the next run is at its old timestamp (or ``now_s`` + period)."""
        task = self.task(name)
        if not (math.isfinite(period_s) and period_s > 0.0):
            raise SchedulerError(f"task {name!r}: period_s = {period_s!r} must be > 0 s")
        next_due = task.next_due_s if now_s is None else now_s + period_s
        task.period_s, task.phase_s, task.k = float(period_s), next_due, 0

    def trigger(self, name: str, now_s: float) -> None:
        """Make a task due now (e.g. re-plan the course at once); its period restarts from ``now_s``."""
        task = self.task(name)
        task.phase_s, task.k = now_s, 0

    def reschedule(self, name: str, next_due_s: float) -> None:
        """Move a task's next timestamp to ``next_due_s``; later runs follow every period from there."""
        task = self.task(name)
        task.phase_s, task.k = float(next_due_s), 0

    def task(self, name: str) -> Task:
        try:
            return self._tasks[name]
        except KeyError:
            raise SchedulerError(f"unknown task {name!r}; known: {', '.join(self._order)}") from None

    @property
    def tasks(self) -> tuple[Task, ...]:
        return tuple(self._tasks[n] for n in self._order)

    def next_due_s(self) -> float:
        """The earliest timestamp among the tasks (inf when there are none)."""
        return min([t.phase_s + t.k * t.period_s for t in self._tasks.values()], default=math.inf)

    def run_due(self, now_s: float) -> list[TaskRun]:
        """Run every task whose timestamp is <= ``now_s`` (earliest first), once each; return what ran.

        Overruns found on the way are appended to :attr:`overruns` (see the module docstring).
        """
        due = [t for t in self._tasks.values() if t.phase_s + t.k * t.period_s <= now_s]  # insertion order
        if len(due) > 1:
            due.sort(key=_NEXT_DUE)  # stable: same instant keeps insertion order
        ran: list[TaskRun] = []
        for t in due:
            due_s = t.phase_s + t.k * t.period_s  # Task.next_due_s
            late_s = now_s - due_s
            duration = t.fn(now_s)
            t.runs += 1
            t.k += 1
            missed = 0
            next_s = t.phase_s + t.k * t.period_s
            if next_s <= now_s:
                missed = math.floor((now_s - next_s) / t.period_s) + 1
                t.k += missed
            if missed or late_s > t.period_s:
                self._overrun(WatchdogOverrun(now_s, t.name, "late", late_s, duration or 0.0, t.budget_s, missed))
            if duration is not None and duration > t.budget_s:
                self._overrun(WatchdogOverrun(now_s, t.name, "duration", late_s, duration, t.budget_s, missed))
            ran.append(TaskRun(t.name, due_s, now_s, duration))
        return ran

    def _overrun(self, ev: WatchdogOverrun) -> None:
        self._tasks[ev.task].overruns += 1
        self.overruns.append(ev)

    def drain_overruns(self) -> list[WatchdogOverrun]:
        """The overrun events since the last call."""
        out, self.overruns = self.overruns, []
        return out
