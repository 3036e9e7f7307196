"""The composed pilot: waypoints, wind estimate, guidance, sail and heading control on periodic tasks.

The pilot owns no clock and does no I/O. The host gives it a :class:`SensorPort`
to read from and an :class:`ActuatorPort` to write to, and drives its
:class:`~sail_pilot.scheduler.TaskScheduler` with :meth:`Pilot.run_due` (a
fixed-step loop) or by jumping to :meth:`Pilot.next_due_s` (a discrete-event
loop). The same object runs in the in-process engine, in ROS nodes and in the
virtual microcontroller.

Tasks (periods from :class:`~sail_pilot.config.TaskPeriods`, paper 2 table 1),
in this order when due at the same instant:

=======  ======================================================================
compass  read the heading (and yaw rate)                               0.5 s
gps      read a fix; ENU position via the origin; the waypoint rule     10 s
wind     read the vane; update the wind estimate                         5 s
course   the strategy's full course selection                           60 s
rudder   the strategy's fast check, the heading PID, the sheet           1 s
log      snapshot the state (:meth:`Pilot.drain_log`)                    5 s
=======  ======================================================================

When a mark is validated the course is selected at once (``replan_on_waypoint``).
Because a mark needs N consecutive fixes inside its circle (50 s at the default
GPS period, more than a boat takes to cross a 25 m circle), the pilot holds
inside it (mode ``holding``, :mod:`sail_pilot.holding`): it stops head to wind
near the centre and creeps back when it drifts, until the mark is validated.
Guidance says where to go; two shared layers make the boat get there whatever
the strategy: the maneuver guard (:mod:`sail_pilot.maneuver`: a started tack is
finished before a turn back is steered, and a tack waits for way on) and the
in-irons recovery (:mod:`sail_pilot.irons`: no progress towards the heading near
the wind for 30 s, mode ``recovery``: fall off with the sheet eased, build speed,
hand back). Neither changes a strategy's course selection; through a tack the
sail controller's bear-away easing is off. Between fixes the position is
dead-reckoned with the GPS velocity. Events
(waypoints, tacks and jibes, mode changes, watchdog overruns, mission done)
are collected for :meth:`Pilot.drain_events`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.readings import GpsReading, ImuReading, WindReading
from sail_pilot.config import PilotConfig
from sail_pilot.events import PilotEvent
from sail_pilot.guidance import Situation
from sail_pilot.guidance_stage import GuidanceStage
from sail_pilot.modes import Mode
from sail_pilot.polar import Polar
from sail_pilot.scheduler import TaskRun, TaskScheduler
from sail_pilot.stages import HeadingStage, SailStage
from sail_pilot.waypoints import Mark, Origin

TASK_ORDER = ("compass", "gps", "wind", "course", "rudder", "log")


class SensorPort(Protocol):
    """Where the pilot reads its sensors. The contract is *read-once*: each ``read_*`` call returns the
    newest reading that arrived since the previous call of the same method, or None when none did (a
    reading is never returned twice, so a GPS dropout is seen as no fix, not as the last fix again).
    Every host implements it with :class:`sail_msgs_py.readings.ReadOnce` slots: the in-process engine's
    ``ReadingsPort``, the ROS nodes' ``SensorInbox`` and the virtual MCU's ``SerialSensors``."""

    def read_gps(self) -> GpsReading | None: ...

    def read_wind(self) -> WindReading | None: ...

    def read_compass(self) -> ImuReading | None: ...


class ActuatorPort(Protocol):
    """Where the pilot writes its commands."""

    def set_rudder(self, rudder_rad: float) -> None:
        """Rudder angle, rad, positive turns to port (raises the ENU yaw)."""

    def set_sheet(self, sheet_rad: float) -> None:
        """Sheet limit, rad, in [0, pi/2]."""

    def set_sail_set(self, sail_set: int) -> None:
        """Sail set: 0 main + headsail, 1 main + spinnaker (sail_msgs_py.topics.SAIL_SET_*)."""

    def set_reef(self, reef: float) -> None:
        """Reef: fraction of full hoist in [0, 1], 1 = full sail (sail_msgs_py.topics.CMD_REEF)."""


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class PilotStatus:
    """A snapshot of the pilot (the log task's record; ENU metres, radians, m/s)."""

    stamp_s: float
    mode: str
    active_index: int
    inside_count: int
    east_m: float
    north_m: float
    yaw_enu_rad: float
    desired_yaw_enu_rad: float
    sog_mps: float
    distance_to_mark_m: float
    wind_from_enu_rad: float
    tws_mps: float
    twa_rad: float
    rudder_rad: float
    sheet_rad: float
    sheet_source: str

    def as_row(self) -> dict[str, Any]:
        """The fields by name, in order (what ``dataclasses.asdict`` gives for these flat values, without
        its deep copy)."""
        return {name: getattr(self, name) for name in self.__slots__}


class Pilot:
    """See the module docstring: the three stages (:attr:`guidance`, :attr:`heading`, :attr:`sail`) on one
    task scheduler. Each task reads its sensor once and hands the reading to every stage that uses it;
    the rudder task passes the guidance output to the two control stages, as the ROS graph does on
    ``/pilot/desired_heading`` and ``/pilot/sail_request``."""

    def __init__(self, config: PilotConfig, mission_marks: Sequence[Mark], origin: Origin,
                 sensors: SensorPort, actuators: ActuatorPort, polar: Polar | None = None, *,
                 start_s: float = 0.0, cost_model: Callable[[str], float | None] | None = None) -> None:
        self.config = config
        self.origin = origin
        self.sensors = sensors
        self.actuators = actuators
        self.polar = polar
        self.cost_model = cost_model
        self.guidance = GuidanceStage(config, mission_marks, origin, polar)
        self.heading = HeadingStage(config.heading)
        self.sail = SailStage(config.sail, polar)
        self.scheduler = TaskScheduler(start_s)
        periods = config.periods.as_dict()
        for name in TASK_ORDER:
            self.scheduler.add(name, periods[name], self._task(name))
        self._log: list[PilotStatus] = []

    # -- hosting ----------------------------------------------------------------------------------
    def _task(self, name: str) -> Callable[[float], float | None]:
        body = getattr(self, f"_run_{name}")

        def run(now_s: float) -> float | None:
            body(now_s)
            return self.cost_model(name) if self.cost_model is not None else None

        return run

    def run_due(self, now_s: float) -> list[TaskRun]:
        """Run the tasks due at host time ``now_s``; returns what ran (see the scheduler)."""
        ran = self.scheduler.run_due(now_s)
        self.guidance.events += self.scheduler.drain_overruns()
        return ran

    def next_due_s(self) -> float:
        """The next host time at which a task is due."""
        return self.scheduler.next_due_s()

    def drain_events(self) -> list[PilotEvent]:
        """The events since the last call, in time order."""
        out, self.guidance.events = self.guidance.events, []
        return out

    def drain_log(self) -> list[PilotStatus]:
        """The log task's records since the last call."""
        out, self._log = self._log, []
        return out

    def set_marks(self, marks: Sequence[Mark], now_s: float, start_index: int = 0) -> None:
        """A new mark list at run time: the strategy starts afresh and the course is selected at once."""
        self.guidance.set_marks(marks, now_s, start_index)

    # -- state (read from the stages) ---------------------------------------------------------------
    @property
    def done(self) -> bool:
        return self.guidance.done

    @property
    def mode(self) -> Mode:
        return self.guidance.mode

    @property
    def waypoints(self) -> Any:
        return self.guidance.waypoints

    @property
    def desired_yaw_enu_rad(self) -> float | None:
        return self.guidance.desired_yaw_enu_rad

    @property
    def steer_yaw_enu_rad(self) -> float | None:
        return self.guidance.steer_yaw_enu_rad

    @property
    def rudder_rad(self) -> float:
        return self.heading.rudder_rad

    @property
    def sheet_rad(self) -> float:
        return self.sail.sheet_rad

    @property
    def sheet_source(self) -> str:
        return self.sail.command.source

    def situation(self, now_s: float) -> Situation | None:
        return self.guidance.situation(now_s)

    def status(self, now_s: float) -> PilotStatus:
        """A snapshot of the pilot now."""
        g = self.guidance
        pos = g.position_enu_m(now_s) or (math.nan, math.nan)
        mark, w, yaw = g.waypoints.active, g.wind_estimate, g.yaw_enu_rad
        tws, twa = g.wind_speed_angle()
        return PilotStatus(
            now_s, g.mode, g.waypoints.active_index, g.waypoints.inside_count, pos[0], pos[1],
            math.nan if yaw is None else yaw,
            math.nan if g.desired_yaw_enu_rad is None else g.desired_yaw_enu_rad,
            math.nan if g.fix is None else g.fix.sog_mps,
            math.nan if mark is None else mark.distance_m(*pos),
            math.nan if w is None else w.from_enu_rad, tws, twa,
            self.rudder_rad, self.sheet_rad, str(self.sheet_source))

    # -- tasks ------------------------------------------------------------------------------------
    def _run_compass(self, now_s: float) -> None:
        r = self.sensors.read_compass()
        self.guidance.observe_compass(r)
        self.heading.observe_compass(r)

    def _run_gps(self, now_s: float) -> None:
        r = self.sensors.read_gps()
        self.heading.observe_gps(r)
        if self.guidance.observe_gps(now_s, r):
            self.scheduler.reschedule("course", now_s + self.scheduler.task("course").period_s)

    def _run_wind(self, now_s: float) -> None:
        self.guidance.observe_wind(self.sensors.read_wind())

    def _run_course(self, now_s: float) -> None:
        self.guidance.select_course(now_s, "course task")

    def _run_rudder(self, now_s: float) -> None:
        out = self.guidance.rudder(now_s)
        self.actuators.set_rudder(self.heading.step(now_s, out.steer_yaw_enu_rad))
        self.actuators.set_sheet(self.sail.step(out.sail).sheet_rad)
        self.actuators.set_sail_set(self.sail.sail_set)
        self.actuators.set_reef(self.sail.reef)

    def _run_log(self, now_s: float) -> None:
        self._log.append(self.status(now_s))
