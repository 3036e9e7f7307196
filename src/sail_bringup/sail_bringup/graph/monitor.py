"""The launcher's eye on a running graph: an in-process rclpy node that watches the mission.

With a microcontroller as the pilot (HIL) there is no guidance_node to report
validations, so a referee applies the mission's waypoint rule to the emulated
``/gps/fix`` (the fixes the MCU is sent).

It follows the simulated time (the stamps of ``/sim/odom``), ``/pilot/mode``, ``/pilot/status``
(the pilot's events as guidance_node reports them: validations, tacks, jibes,
modes, watchdog) and the ground truth ``/sim/odom`` + ``/sim/true_wind``
(distance sailed, VMG, speed, tacks and jibes from the physics), and feeds
them to the in-process engine's summary builder
(:class:`~sail_bringup.engine.summary.RunSummary`) and events.csv writer. It also checks that the graph
is connected and unpauses the simulator.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sail_bringup.engine.outputs import EventWriter
from sail_bringup.engine.summary import RunSummary
from sail_bringup.errors import BringupError
from sail_bringup.graph.specs import MONITOR_NODE
from sail_msgs_py import msgconv, topics, wire
from sail_msgs_py.cdr import header_stamp_s
from sail_msgs_py.errors import CdrError
from sail_msgs_py.lockstep import ack_msg
from sail_msgs_py.msgconv import s_to_ns
from sail_msgs_py.rosutil import Probe
from sail_pilot.modes import Mode

TRAJECTORY_PERIOD_S = 1.0
WINDS_KEPT = 16
"""True winds kept by stamp (the latest): enough for a row's odometry to find its own."""


@dataclass(frozen=True)
class LockstepRows:
    """Lock-step: the instants of the trajectory rows (every ``row_period_s`` on the grid, and the end)."""

    row_period_s: float
    end_s: float
    stop_when_done: bool = True

    def is_row(self, t_s: float) -> bool:
        ns = s_to_ns(t_s)
        return ns % s_to_ns(self.row_period_s) == 0 or ns == s_to_ns(self.end_s)




class GraphMonitor:
    """See the module docstring. Create inside a :func:`sail_msgs_py.rosutil.ros_session`."""

    def __init__(self, summary: RunSummary, namespace: str = "", referee: Any = None, origin: Any = None,
                 events: EventWriter | None = None, lockstep: LockstepRows | None = None) -> None:
        self.probe = Probe(MONITOR_NODE)
        self.ns = namespace.strip("/")
        self.summary = summary
        self.marks = [(w.east_m, w.north_m) for w in summary.mission.waypoints]
        self.events = events
        self.sim_time_s = 0.0
        self.mode: str = Mode.INIT if referee is None else Mode.MCU
        self.status: dict[str, str] = {}
        self.true_wind: tuple[float, float] = (0.0, 0.0)
        self.lockstep = lockstep
        self.done_s: float | None = None
        """Lock-step: the instant the last mark was validated (the run's end, as in the in-process engine)."""
        self._last_odom: tuple[bytes, bytes | None] | None = None
        self._pending_row: tuple[bytes, bytes | None] | None = None
        if lockstep is not None:
            self._lock_t: list[float | None] = [None, None]  # the last /sim/step, the last guidance acknowledgement
            self._ack_pub = self.probe.node.create_publisher(topics.SIM_STEP_ACK.msg_class(),
                                                             self.name(topics.SIM_STEP_ACK),
                                                             topics.SIM_STEP_ACK.qos.to_rclpy())
            self._subscribe(topics.SIM_STEP, lambda m: self._lock_ack(0, msgconv.stamp_to_s(m.clock)))
            self._subscribe(topics.SIM_STEP_ACK, lambda m: self._lock_ack(1, msgconv.stamp_to_s(m.header.stamp))
                            if m.source == "guidance_node" else None)
        self.position_enu_m: tuple[float, float] | None = None
        self._next_row_s = 0.0
        node = self.probe.node
        sub = self._subscribe
        # the simulated time comes from the odometry's stamps (published with every /clock tick), not from a
        # /clock subscription: one reader fewer for sim_node to serve at every tick
        sub(topics.PILOT_MODE, lambda m: setattr(self, "mode", str(m.data)))
        sub(topics.PILOT_STATUS, self._on_status)
        # ground truth arrives serialized and is deserialized once per trajectory row (1 s), not at 10 Hz
        self._wind_bytes: bytes | None = None
        self._winds: dict[float, bytes] = {}
        """The last true winds by stamp, s: a row pairs its odometry with the wind of the same stamp (DDS does
        not order messages across topics)."""
        sub(topics.SIM_TRUE_WIND, self._on_wind_bytes, raw=True)
        sub(topics.SIM_ODOM, self._on_odom_bytes, raw=True)
        self.stop_reason: str | None = None
        """sim_node's ``/sim/stopped``: why the simulation stopped before the mission's end (None: it did not)."""
        self.stop_s: float | None = None
        sub(topics.SIM_STOPPED, self._on_stopped)
        self.referee, self.origin = referee, origin
        if referee is not None:
            sub(topics.GPS_FIX, self._on_fix)
        self.node = node

    def name(self, topic: topics.Topic) -> str:
        return f"/{self.ns}{topic.name}" if self.ns else topic.name

    def _subscribe(self, topic: topics.Topic, cb: Any, raw: bool = False) -> None:
        self.probe.node.create_subscription(topic.msg_class(), self.name(topic), cb, topic.qos.to_rclpy(), raw=raw)

    def _on_odom_bytes(self, data: bytes) -> None:
        try:
            stamp_s: float | None = header_stamp_s(data)
        except CdrError:
            stamp_s = None  # bytes it cannot peek into: decode them all (the time then comes from the message)
        if stamp_s is not None:
            self.sim_time_s = max(self.sim_time_s, stamp_s)
        if self.lockstep is not None:
            self._on_lockstep_odom(data)
            return
        if stamp_s is not None and stamp_s + 1e-9 < self._next_row_s:
            return
        self._deserialize_row(data, self._wind_bytes, force=False)

    def _on_wind_bytes(self, data: bytes) -> None:
        self._wind_bytes = data
        try:
            self._winds[header_stamp_s(data)] = data
        except CdrError:
            return
        while len(self._winds) > WINDS_KEPT:
            del self._winds[min(self._winds)]

    def _deserialize_row(self, data: bytes, wind: bytes | None, force: bool = True) -> None:
        """Decode the odometry and the true wind of its stamp (else ``wind``, the latest when the odometry
        came) with :mod:`sail_msgs_py.wire`."""
        with contextlib.suppress(CdrError):
            wind = self._winds.get(header_stamp_s(data), wind)
        if wind is not None:
            _, w = wire.vector3_from_cdr(wind)
            self.true_wind = (w[0], w[1])
        self._on_odom(wire.odometry_from_cdr(data), force=force)

    def _on_lockstep_odom(self, data: bytes) -> None:
        """Lock-step: a row at every row instant and at the end (the in-process engine's rows), none after done.
        The row of step t is taken once the next step's truth arrives (or at done, or at the end), so that
        it sees the pilot's events of t, as the in-process engine's row does."""
        if self.done_s is not None:
            return
        if self._last_odom is not None and header_stamp_s(self._last_odom[0]) == header_stamp_s(data):
            return  # the same step's truth sent again (sim_node missed an acknowledgement)
        self.flush_row()
        self._last_odom = (data, self._wind_bytes)
        if self.lockstep is not None and self.lockstep.is_row(header_stamp_s(data)):
            self._pending_row = self._last_odom

    def _lock_ack(self, which: int, t_s: float) -> None:
        """Lock-step: acknowledge step t once it began and guidance acknowledged it (its events are in)."""
        self._lock_t[which] = t_s
        if self._lock_t[0] == t_s and self._lock_t[1] == t_s:
            self._ack_pub.publish(ack_msg(t_s, None, 1.0, MONITOR_NODE))

    def flush_row(self) -> None:
        """Lock-step: take the pending row (see :meth:`_on_lockstep_odom`)."""
        row, self._pending_row = self._pending_row, None
        if row is not None:
            self._deserialize_row(*row)

    def _finish_at(self, stamp_s: float) -> None:
        """Lock-step, the last mark validated at ``stamp_s``: the final row (the in-process engine's last)."""
        last = self._last_odom
        if self._pending_row is None and last is not None and header_stamp_s(last[0]) == stamp_s:
            self._pending_row = last
        self.flush_row()
        self.done_s = stamp_s

    def _on_stopped(self, msg: Any) -> None:
        self.stop_s, self.stop_reason = msgconv.stopped_from_msg(msg)

    def _on_fix(self, msg: Any) -> None:
        """Referee (HIL: the pilot is a microcontroller): the mission's waypoint rule on the emulated fixes."""
        fix = msgconv.gps_reading_from_msgs(msg)
        if not fix.valid:
            return
        ev = self.referee.update(fix.stamp_s, *self.origin.to_enu(fix.lat_deg, fix.lon_deg))
        if ev is not None:
            self._event(ev.stamp_s, ev.kind, ev.index, ev.detail())

    def _event(self, stamp_s: float, kind: str, index: int | None, detail: str) -> None:
        if self.done_s is not None and stamp_s > self.done_s:
            return  # lock-step: the run ended at done_s
        self.summary.add_event(stamp_s, kind, index)
        if self.events is not None:
            self.events.write(stamp_s, kind, detail)
        if kind == "done" and self.lockstep is not None and self.lockstep.stop_when_done and self.done_s is None:
            self._finish_at(stamp_s)

    def _on_status(self, msg: Any) -> None:
        if self.referee is not None:
            return
        for st in msg.status:
            kv = {k.key: k.value for k in st.values}
            if st.name == topics.PILOT_EVENT_STATUS:
                index = int(kv["index"]) if kv.get("index", "").isdigit() else None
                self._event(float(kv["stamp_s"]), kv["kind"], index, kv.get("detail", ""))
            elif st.name == "guidance":
                self.status = kv

    def _on_odom(self, s: msgconv.OdomState, force: bool = False) -> None:
        self.sim_time_s = max(self.sim_time_s, s.t_s)
        if s.t_s + 1e-9 < self._next_row_s and not force:
            return
        self._next_row_s = s.t_s + TRAJECTORY_PERIOD_S
        yaw = s.rpy_rad[2]
        ve, vn = s.vel_ground_enu_mps
        r = self.summary.add_row(s.t_s, s.east_m, s.north_m, yaw, (ve, vn), self.true_wind)
        if r.completed is not None and self.events is not None:
            self.events.write(s.t_s, f"{r.completed}_completed", f"twa={math.degrees(r.twa_rad):.1f}deg")
        self.position_enu_m = (s.east_m, s.north_m)

    @property
    def validated(self) -> list[float | None]:
        return self.summary.validated

    @property
    def active_index(self) -> int | None:
        i = self.summary.active_index
        return i if i < len(self.marks) else None

    @property
    def distance_to_active_m(self) -> float:
        """Ground-truth distance from the boat to the active mark, m (NaN before the first odometry)."""
        i, pos = self.active_index, self.position_enu_m
        if i is None or pos is None:
            return math.nan
        return math.hypot(self.marks[i][0] - pos[0], self.marks[i][1] - pos[1])

    @property
    def done(self) -> bool:
        return self.mode == Mode.DONE or (bool(self.marks) and self.active_index is None)

    @property
    def ros_ok(self) -> bool:
        """False once the ROS context is shut down (Ctrl-C reaches rclpy's handler in this process too)."""
        return bool(self.probe.node.context.ok())

    def spin(self, duration_s: float) -> None:
        self.probe.spin_for(duration_s)

    # -- start-up -----------------------------------------------------------------------------------------
    def wait_connected(self, expect: Sequence[tuple[topics.Topic, Sequence[str], Sequence[str]]],
                       timeout_s: float) -> None:
        """Wait until each topic has the named publisher and subscriber nodes; raise naming what is missing."""
        def missing() -> list[str]:
            out = []
            node = self.probe.node
            for topic, pubs, subs in expect:
                name = self.name(topic)
                have_p = {i.node_name for i in node.get_publishers_info_by_topic(name)}
                have_s = {i.node_name for i in node.get_subscriptions_info_by_topic(name)}
                out += [f"{p} -> {name}" for p in pubs if p not in have_p]
                out += [f"{name} -> {s}" for s in subs if s not in have_s]
            return out

        if not self.probe.spin_until(lambda: not missing(), timeout_s, step_s=0.1):
            raise BringupError(f"graph not connected after {timeout_s:.0f} s; missing: {', '.join(missing())}")

    def publish_marks(self) -> None:
        """Publish the mission's marks, latched, on ``/mission/waypoints`` (the bag and the plots get them)."""
        t = topics.MISSION_WAYPOINTS
        self._marks_pub = self.probe.node.create_publisher(t.msg_class(), self.name(t), t.qos.to_rclpy())
        self._marks_pub.publish(msgconv.path_msg(self.sim_time_s, self.marks))

    def set_paused(self, paused: bool, timeout_s: float = 20.0) -> None:
        from std_srvs.srv import SetBool

        name = f"/{self.ns}{topics.SIM_PAUSE_SERVICE}" if self.ns else topics.SIM_PAUSE_SERVICE
        cli = self.probe.node.create_client(SetBool, name)
        if not self.probe.spin_until(cli.service_is_ready, timeout_s):
            raise BringupError(f"service {name} not available after {timeout_s:.0f} s")
        # a start is refused until every link the simulator waits for has matched (sim_node start_readers):
        # ask again, and say what was still missing at the deadline
        deadline = time.monotonic() + timeout_s
        answer = "no answer"
        while True:
            fut = cli.call_async(SetBool.Request(data=paused))
            if self.probe.spin_until(fut.done, max(deadline - time.monotonic(), 0.0)):
                if fut.result().success:
                    return
                answer = fut.result().message
            if time.monotonic() >= deadline:
                raise BringupError(f"service {name} did not {'pause' if paused else 'start'} the simulator after "
                                   f"{timeout_s:.0f} s: {answer}")
            self.probe.spin_for(0.02)

    def close(self) -> None:
        self.probe.close()
