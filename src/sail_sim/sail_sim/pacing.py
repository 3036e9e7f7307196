"""Pacing a simulation against the wall clock at a real-time factor (the core of ``sim_node``'s timer).

Plain Python, no rclpy: the node calls :meth:`Pacer.target` on every tick of a
steady wall-clock timer with the wall time (s) and the simulation time (s), and
steps the physics up to the simulated time it returns.

- **Steady stream.** :func:`tick_period_s` makes one tick last one clock (or
  ground-truth) period of simulated time, between :data:`MIN_TICK_S` and
  :data:`MAX_TICK_S` of wall time, so the graph sees small, evenly spaced steps
  instead of bursts of several periods (a burst wakes every node at once, and to
  a node that was busy it is a jump of simulated time).
- **Catch-up, spread out.** After a late tick the simulator is behind its
  target; it advances at most :data:`CATCH_UP_FACTOR` times the nominal amount
  per tick until it has caught up.
- **Overrun.** Once it is more than ``max_behind_wall_s`` of wall time behind, it
  counts an overrun and drops the backlog (re-anchors) rather than falling ever
  further behind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sail_sim.errors import SimulatorError

MAX_TICK_S = 0.005
"""Longest wall-clock period of the pacing timer, s."""
MIN_TICK_S = 0.001
"""Shortest wall-clock period of the pacing timer, s."""
CATCH_UP_FACTOR = 2.0
"""Behind its target, the simulation advances at most this many times its nominal amount per tick."""


def tick_period_s(real_time_factor: float, period_s: float) -> float:
    """Wall-clock tick period, s: ``period_s`` of simulated time, clamped to [MIN_TICK_S, MAX_TICK_S]."""
    if not (math.isfinite(real_time_factor) and real_time_factor > 0.0):
        raise SimulatorError(f"real_time_factor = {real_time_factor!r} must be > 0")
    if not (math.isfinite(period_s) and period_s > 0.0):
        raise SimulatorError(f"period_s = {period_s!r} must be > 0 s")
    return min(MAX_TICK_S, max(MIN_TICK_S, period_s / real_time_factor))


@dataclass(frozen=True, slots=True)
class PaceStep:
    """What one tick may do: step the simulation up to ``target_s`` (s); ``overrun`` if it had to re-anchor."""

    target_s: float
    overrun: bool
    behind_s: float
    """How far (simulated s) the simulation was behind its wall-clock target at this tick."""


class Pacer:
    """Simulated time per wall-clock time at ``real_time_factor`` (see the module docstring)."""

    def __init__(self, real_time_factor: float, tick_s: float, max_behind_wall_s: float, dt_s: float) -> None:
        if not (math.isfinite(real_time_factor) and real_time_factor > 0.0):
            raise SimulatorError(f"real_time_factor = {real_time_factor!r} must be > 0")
        for name, value in (("tick_s", tick_s), ("max_behind_wall_s", max_behind_wall_s), ("dt_s", dt_s)):
            if not (math.isfinite(value) and value > 0.0):
                raise SimulatorError(f"{name} = {value!r} must be > 0 s")
        self.rtf = float(real_time_factor)
        self.tick_s = float(tick_s)
        self.max_behind_s = float(max_behind_wall_s) * self.rtf
        self.dt_s = float(dt_s)
        self.overruns = 0
        self._wall0 = 0.0
        self._sim0 = 0.0

    @property
    def max_advance_s(self) -> float:
        """The most simulated time one tick may cover, s."""
        return max(CATCH_UP_FACTOR * self.rtf * self.tick_s, self.dt_s)

    def anchor(self, wall_s: float, sim_s: float) -> None:
        """Start (or resume after a pause) from simulated time ``sim_s`` at wall time ``wall_s``."""
        self._wall0, self._sim0 = float(wall_s), float(sim_s)

    def target(self, wall_s: float, sim_s: float) -> PaceStep:
        """How far to step at wall time ``wall_s`` from simulated time ``sim_s``."""
        target_s = self._sim0 + (wall_s - self._wall0) * self.rtf
        behind_s = target_s - sim_s
        overrun = behind_s > self.max_behind_s
        if overrun:
            self.overruns += 1
            self.anchor(wall_s, sim_s)
            target_s = sim_s + self.dt_s
        return PaceStep(min(target_s, sim_s + self.max_advance_s), overrun, behind_s)
