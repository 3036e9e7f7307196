"""What the three pilot nodes share: sensor subscriptions that fill a SensorPort, a sim-time task clock,
and the polar lookup.

Readings arrive as ROS messages and are kept as :mod:`sail_msgs_py.readings`
values, so the pilot core reads exactly what it reads in the in-process engine
and on the virtual microcontroller. Tasks run from a ROS timer on the node's
clock (simulation time under ``use_sim_time``) through the core's
:class:`~sail_pilot.scheduler.TaskScheduler`, so task periods and the watchdog
behave as in paper 2.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from rclpy.node import Node

from sail_msgs_py import msgconv, topics, wire
from sail_msgs_py.lockstep import ack_msg, next_step_k, step_index
from sail_msgs_py.params import ParamSpec
from sail_msgs_py.paths import ConfigNotFoundError, config_dir
from sail_msgs_py.readings import GpsReading, ImuReading, ReadOnce, WindReading
from sail_pilot.errors import PilotConfigError
from sail_pilot.events import WatchdogOverrun
from sail_pilot.polar import Polar
from sail_pilot.scheduler import TaskScheduler

HOST_SPECS = [
    ParamSpec("tick_s", 0.05, "period of the timer that runs due pilot tasks (node clock)", "s", 0.001, 10.0),
    ParamSpec("input_delay_s", 0.1, "pilot tasks run this long after their due time, so that the sensor "
                                    "messages stamped at that time have crossed DDS (one /clock period in "
                                    "simulation; a small actuation latency on a real boat)", "s", 0.0, 5.0),
    ParamSpec("polar", "", "polar for the sail controller and the strategies: a polar folder/CSV path, or a "
                           "boat name (config/polars/<boat>/); empty = no polar (fallback laws)"),
]


def load_polar(ref: str) -> Polar | None:
    """A polar from a path or a boat name; None for an empty reference."""
    if not ref:
        return None
    path = Path(ref).expanduser()
    if not path.exists():
        try:
            path = config_dir() / "polars" / ref
        except ConfigNotFoundError as exc:
            raise PilotConfigError(f"parameter 'polar' = {ref!r}: {exc}") from exc
    if not path.exists():
        raise PilotConfigError(f"parameter 'polar' = {ref!r}: no such polar file or folder ({path})")
    return Polar.load(path)


class SensorInbox:
    """The readings that arrived since the pilot last read them, filled by subscriptions: a read-once
    :class:`sail_pilot.pilot.SensorPort` (the same :class:`~sail_msgs_py.readings.ReadOnce` slots as the
    in-process engine and the virtual MCU).

    A GPS reading pairs ``/gps/fix`` with the ``/gps/vel`` of the same stamp, whichever arrives first.
    """

    def __init__(self) -> None:
        self.gps: ReadOnce[GpsReading] = ReadOnce()
        self.wind: ReadOnce[WindReading] = ReadOnce()
        self.compass: ReadOnce[ImuReading] = ReadOnce()
        self._vel: Any = None
        self._fix: Any = None

    def read_gps(self) -> GpsReading | None:
        return self.gps.take()

    def read_wind(self) -> WindReading | None:
        return self.wind.take()

    def read_compass(self) -> ImuReading | None:
        return self.compass.take()

    def subscribe(self, node: Node, gps: bool = True, wind: bool = True, compass: bool = True) -> None:
        def sub(t: topics.Topic, cb: Any, raw: bool = False) -> None:
            node.create_subscription(t.msg_class(), t.relative, cb, t.qos.to_rclpy(), raw=raw)

        if gps:
            sub(topics.GPS_VEL, self.on_vel)
            sub(topics.GPS_FIX, self.on_fix)
        if wind:
            sub(topics.WIND_APPARENT, self.on_wind)
        if compass:
            sub(topics.IMU_DATA, self.on_imu_cdr, raw=True)  # the fastest sensor: decoded without rclpy messages

    def on_wind(self, msg: Any) -> None:
        self.wind.put(msgconv.wind_reading_from_msg(msg))

    def on_imu_cdr(self, data: bytes) -> None:
        """A serialized ``/imu/data`` message (the fastest sensor: decoded by :mod:`sail_msgs_py.wire`
        without building an rclpy message)."""
        self.compass.put(wire.imu_from_cdr(data))

    def on_vel(self, msg: Any) -> None:
        self._vel = msg
        if self._fix is not None and msg.header.stamp == self._fix.header.stamp:
            self.gps.put(msgconv.gps_reading_from_msgs(self._fix, msg))  # the velocity of that very fix

    def on_fix(self, msg: Any) -> None:
        self._fix = msg
        vel = self._vel
        if vel is not None and abs(msgconv.stamp_to_s(vel.header.stamp) - msgconv.stamp_to_s(msg.header.stamp)) > 5:
            vel = None  # a stale velocity is worse than none
        self.gps.put(msgconv.gps_reading_from_msgs(msg, vel))


def section(values: dict[str, Any], prefix: str) -> dict[str, Any]:
    """The parameters under ``prefix`` (prefix dropped), NaN as None (an optional value left unset)."""
    return {k[len(prefix):]: (None if isinstance(v, float) and math.isnan(v) else v)
            for k, v in values.items() if k.startswith(prefix)}


def now_s(node: Node) -> float:
    """The node's clock in seconds (simulation time under use_sim_time)."""
    return node.get_clock().now().nanoseconds * 1e-9


def task_time_s(node: Node, input_delay_s: float) -> float:
    """The time up to which pilot tasks may run now: the clock less the input delay (see ``input_delay_s``)."""
    return now_s(node) - input_delay_s


def float_msg(value: float) -> Any:
    from std_msgs.msg import Float64

    return Float64(data=float(value) if math.isfinite(value) else 0.0)


class OverrunLog:
    """Logs watchdog overruns as warnings, at most one line per ``every_s`` of wall time (the rest are counted)."""

    def __init__(self, node: Node, every_s: float = 5.0) -> None:
        self.node, self.every_s = node, every_s
        self._last_wall = -math.inf
        self._unlogged = 0

    def __call__(self, events: Sequence[WatchdogOverrun]) -> None:
        for ev in events:
            now = time.monotonic()
            if now - self._last_wall < self.every_s:
                self._unlogged += 1
                continue
            more = f" ({self._unlogged} more since the last report)" if self._unlogged else ""
            self.node.get_logger().warning(
                f"watchdog: task {ev.task} ran {ev.late_s:.2f} s late at t = {ev.stamp_s:.2f} s "
                f"({ev.missed_runs} period(s) missed, {ev.reason}){more}")
            self._last_wall, self._unlogged = now, 0


def start_tasks(node: Node, tasks: Sequence[tuple[str, float, Callable[[float], Any]]], tick_s: float,
                input_delay_s: float, *, lockstep: bool = False) -> TaskScheduler:
    """A :class:`TaskScheduler` with ``(name, period_s, fn)`` tasks, driven by a node-clock timer every ``tick_s``
    that runs what is due up to the clock less ``input_delay_s`` (see :func:`task_time_s`); overruns are logged
    (:class:`OverrunLog`). With ``lockstep`` there is no timer and the tasks start at t = 0: the node runs
    them at each ``/sim/step`` (:class:`LockstepHost`)."""
    scheduler = TaskScheduler(0.0 if lockstep else now_s(node))
    for name, period_s, fn in tasks:
        scheduler.add(name, period_s, fn)
    if lockstep:
        return scheduler
    log = OverrunLog(node)

    def tick() -> None:
        if scheduler.run_due(task_time_s(node, input_delay_s)) and scheduler.overruns:
            log(scheduler.drain_overruns())

    node.create_timer(tick_s, tick)
    return scheduler


def task_report(scheduler: Any) -> str:
    """One line of task statistics (runs and watchdog overruns per task), logged when a node stops."""
    parts = [f"{t.name} {t.runs} runs/{t.overruns} overruns" for t in scheduler.tasks]
    total = sum(t.overruns for t in scheduler.tasks)
    return f"task statistics: {total} overruns in all; " + ", ".join(parts)


LOCKSTEP_AFTER_SPEC = ParamSpec("lockstep_after", "guidance_node",
                                "lock-step: acknowledge each step once this node (the stage upstream) has")


class LockstepHost:
    """A pilot node's side of the lock-step (:mod:`sail_msgs_py.lockstep`).

    At each ``/sim/step`` it calls ``on_step(t)`` (the node's tasks due by t). With ``after`` (the stage
    upstream: guidance for the heading and sail stages) it also waits for that node's acknowledgement of
    t and for ``ready()`` (every message ``after`` published during the step has arrived: the node counts
    them against its own copy of the rudder schedule), whatever order they arrive in; then ``finish(t)``
    (the stage step on those messages) and its own acknowledgement, with ``next_due()`` for the next step.
    """

    def __init__(self, node: Node, dt_s: float, on_step: Callable[[float], Any] | None,
                 next_due: Callable[[], float], after: str = "", ready: Callable[[], bool] | None = None,
                 finish: Callable[[float], None] | None = None) -> None:
        self.node, self.dt_s, self.on_step, self.next_due, self.after = node, dt_s, on_step, next_due, after
        self.ready, self.finish = ready or (lambda: True), finish
        self.t_s = 0.0
        self._stepped: float | None = None
        self._upstream: float | None = None
        self._acked: float | None = None
        self._last_ack: Any = None
        a, st = topics.SIM_STEP_ACK, topics.SIM_STEP
        self.pub = node.create_publisher(a.msg_class(), a.relative, a.qos.to_rclpy())
        node.create_subscription(st.msg_class(), st.relative, self._on_step, st.qos.to_rclpy())
        if after:
            node.create_subscription(a.msg_class(), a.relative, self._on_ack, a.qos.to_rclpy())

    def _on_step(self, msg: Any) -> None:
        t = msgconv.stamp_to_s(msg.clock)
        if t == self._acked and self._last_ack is not None:  # sim_node sent the step again: it missed the ack
            self.pub.publish(self._last_ack)
            return
        self.t_s = t
        if self.on_step is not None:
            self.on_step(self.t_s)
        self._stepped = self.t_s
        self.poke()

    def _on_ack(self, msg: Any) -> None:
        if msg.source == self.after:
            self._upstream = msgconv.stamp_to_s(msg.header.stamp)
            self.poke()

    def poke(self) -> None:
        """Acknowledge the current step if everything it needs is in (called on every input)."""
        t = self._stepped
        if t is None or self._acked == t or (self.after and self._upstream != t) or not self.ready():
            return
        if self.finish is not None:
            self.finish(t)
        self._acked = t
        k = step_index(t, self.dt_s)
        self._last_ack = ack_msg(t, next_step_k(self.next_due(), self.dt_s, k), self.dt_s, self.node.get_name())
        self.pub.publish(self._last_ack)
