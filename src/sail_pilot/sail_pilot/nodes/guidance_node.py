"""guidance_node: the pilot's guidance stage (:class:`sail_pilot.guidance_stage.GuidanceStage`) as a ROS node.

It runs the guidance's tasks at their periods (paper 2 table 1: compass, gps,
wind, course, rudder), fed by ``/gps/fix``+``/gps/vel``, ``/wind/apparent`` and
``/imu/data`` through a read-once inbox. At each rudder run it publishes what
the two control stages get: the heading to steer on ``/pilot/desired_heading``
(ENU yaw, rad; NaN before there is one) and the sail request on
``/pilot/sail_request`` (the wind for the sheet law, or a sheet override while
holding at a mark, out of irons or done). It also publishes the sailing mode on
``/pilot/mode`` and ``/pilot/status`` (a DiagnosticArray for people and logs:
active mark, distance to it, validation times, wind estimate, tack and jibe
counts; and each pilot event as a status named ``event``, from which the
launcher builds events.csv and summary.json). It computes no rudder and no sheet.

Marks come from the ``waypoints_enu_m`` parameter (``[east, north, ...]`` in the
``map`` frame, with ``waypoint_radii_m``) or from the latched
``/mission/waypoints``, which replaces them at run time.
"""

from __future__ import annotations

import math
import sys
from typing import Any

from rclpy.node import Node

from sail_msgs_py import msgconv, topics
from sail_msgs_py.lockstep import LOCKSTEP_SPECS
from sail_msgs_py.params import ParamSpec, declare_params
from sail_msgs_py.rosutil import START_INPUTS_SPEC, spin_node
from sail_pilot.errors import PilotConfigError
from sail_pilot.events import ManeuverStarted, PilotEvent, WaypointValidated
from sail_pilot.guidance_stage import GuidanceStage
from sail_pilot.modes import Maneuver, Mode
from sail_pilot.nodes.host import (
    HOST_SPECS,
    LockstepHost,
    OverrunLog,
    SensorInbox,
    load_polar,
    now_s,
    task_report,
    task_time_s,
)
from sail_pilot.nodes.pilot_params import pilot_config, pilot_specs
from sail_pilot.scheduler import TaskScheduler
from sail_pilot.waypoints import Mark, Origin

GUIDANCE_TASKS = ("compass", "gps", "wind", "course", "rudder")
"""The guidance's tasks, in the composed pilot's order (:data:`sail_pilot.pilot.TASK_ORDER` less ``log``)."""

NODE_SPECS = [
    ParamSpec("origin_lat_deg", 0.0, "mission origin latitude (the map frame's origin)", "deg", -90.0, 90.0),
    ParamSpec("origin_lon_deg", 0.0, "mission origin longitude", "deg", -180.0, 180.0),
    ParamSpec("geo_model", "wgs84", "lat/lon <-> map conversion", choices=("wgs84", "sphere")),
    ParamSpec("waypoints_enu_m", [], "marks as a flat list [east, north, east, north, ...] in the map frame "
                                     "(empty: wait for /mission/waypoints)", "m", -1e7, 1e7),
    ParamSpec("waypoint_radii_m", [25.0], "validation radius of each mark (one value applies to all)", "m",
              0.1, 1e5),
    ParamSpec("status_period_s", 1.0, "time between /pilot/status messages (node clock)", "s", 0.05, 600.0),
]
SPECS = pilot_specs() + HOST_SPECS + NODE_SPECS + LOCKSTEP_SPECS + [START_INPUTS_SPEC]


def marks_from_values(flat: list[float], radii: list[float]) -> list[Mark]:
    """Marks from ``[e, n, e, n, ...]`` and radii (one per mark, or one for all)."""
    if len(flat) % 2:
        raise PilotConfigError(f"parameter 'waypoints_enu_m' has {len(flat)} numbers; it needs east, north pairs")
    n = len(flat) // 2
    if len(radii) not in (1, n):
        raise PilotConfigError(f"parameter 'waypoint_radii_m' has {len(radii)} values; allowed: 1 or {n}")
    r = radii * n if len(radii) == 1 else radii
    return [Mark(flat[2 * i], flat[2 * i + 1], r[i], f"WP{i + 1}") for i in range(n)]


class GuidanceNode(Node):
    def __init__(self) -> None:
        super().__init__("guidance_node")
        v = declare_params(self, SPECS)
        self.values = v
        self.radii = [float(x) for x in v["waypoint_radii_m"]]
        marks = marks_from_values([float(x) for x in v["waypoints_enu_m"]], self.radii)
        self.inbox = SensorInbox()
        self.inbox.subscribe(self)
        origin = Origin(float(v["origin_lat_deg"]), float(v["origin_lon_deg"]), str(v["geo_model"]))  # type: ignore[arg-type]
        config = pilot_config(v, f"{self.get_fully_qualified_name()} parameters")
        self.guidance = GuidanceStage(config, marks, origin, load_polar(str(v["polar"])))
        lockstep = bool(v["lockstep"])
        self.scheduler = TaskScheduler(0.0 if lockstep else now_s(self))
        periods = config.periods.as_dict()
        for name in GUIDANCE_TASKS:
            self.scheduler.add(name, periods[name], getattr(self, f"_run_{name}"))
        self.validated: list[tuple[int, float]] = []
        self.tacks = self.jibes = 0
        self.last_mode = ""
        self.overrun_log = OverrunLog(self)

        def pub(t: topics.Topic) -> Any:
            return self.create_publisher(t.msg_class(), t.relative, t.qos.to_rclpy())

        self.pub_heading = pub(topics.PILOT_DESIRED_HEADING)
        self.pub_sail = pub(topics.PILOT_SAIL_REQUEST)
        self.pub_mode = pub(topics.PILOT_MODE)
        self.pub_status = pub(topics.PILOT_STATUS)
        w = topics.MISSION_WAYPOINTS
        self.create_subscription(w.msg_class(), w.relative, self._on_waypoints, w.qos.to_rclpy())
        if lockstep:  # the tasks run at each /sim/step instead of on a timer
            self.lockstep = LockstepHost(self, float(v["lockstep_dt_s"]), self._run_tasks, self.scheduler.next_due_s)
        else:
            self.create_timer(float(v["tick_s"]), self._tick)
        self.create_timer(float(v["status_period_s"]), self._publish_status)

    def _on_waypoints(self, msg: Any) -> None:
        pts = msgconv.marks_from_path(msg)
        if [(m.east_m, m.north_m) for m in self.guidance.waypoints.marks] == pts:
            return  # the same mission (e.g. the launcher's latched copy of our parameters): keep the progress
        r = self.radii * len(pts) if len(self.radii) == 1 else self.radii
        if len(r) != len(pts):
            r = [self.radii[0]] * len(pts)
        self.guidance.set_marks([Mark(e, n, r[i], f"WP{i + 1}") for i, (e, n) in enumerate(pts)], now_s(self))
        self.validated.clear()
        self.get_logger().info(f"new mission from {topics.MISSION_WAYPOINTS.name}: {len(pts)} marks")

    # -- tasks (the composed pilot's, less the control stages) ----------------------------------------
    def _run_compass(self, now: float) -> None:
        self.guidance.observe_compass(self.inbox.read_compass())

    def _run_gps(self, now: float) -> None:
        if self.guidance.observe_gps(now, self.inbox.read_gps()):
            self.scheduler.reschedule("course", now + self.scheduler.task("course").period_s)

    def _run_wind(self, now: float) -> None:
        self.guidance.observe_wind(self.inbox.read_wind())

    def _run_course(self, now: float) -> None:
        self.guidance.select_course(now, "course task")

    def _run_rudder(self, now: float) -> None:
        from std_msgs.msg import Float64

        out = self.guidance.rudder(now)
        steer = out.steer_yaw_enu_rad
        self.pub_heading.publish(Float64(data=math.nan if steer is None else float(steer)))
        self.pub_sail.publish(msgconv.float_array_msg(topics.SAIL_REQUEST_FIELDS, out.sail.values()))

    def _tick(self) -> None:
        self._run_tasks(task_time_s(self, float(self.values["input_delay_s"])))

    def _run_tasks(self, t: float) -> None:
        """Run the tasks due by host time ``t``; report events and mode changes."""
        if not self.scheduler.run_due(t):
            return
        events, self.guidance.events = self.guidance.events, []
        overruns = self.scheduler.drain_overruns()
        if overruns:
            self.overrun_log(overruns)
        events += overruns
        for ev in events:
            if isinstance(ev, WaypointValidated):
                self.validated.append((ev.index, ev.stamp_s))
                self.get_logger().info(f"mark {ev.index + 1} validated at t = {ev.stamp_s:.1f} s ({ev.rule})")
            elif isinstance(ev, ManeuverStarted):
                self.tacks += ev.maneuver == Maneuver.TACK
                self.jibes += ev.maneuver == Maneuver.JIBE
        if events:
            self._publish_events(sorted(events, key=lambda e: e.stamp_s))
        mode = Mode.DONE if self.guidance.done else self.guidance.mode
        if mode != self.last_mode:
            from std_msgs.msg import String

            self.pub_mode.publish(String(data=str(mode)))
            self.last_mode = mode
            if mode == Mode.DONE:
                self._publish_status()

    def _publish_events(self, events: list[PilotEvent]) -> None:
        """The pilot's events on ``/pilot/status`` (one status named ``event`` each: ``stamp_s``, ``kind``,
        ``index``, ``detail``), for the launcher's summary and events.csv; no stage reads them."""
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

        arr = DiagnosticArray()
        arr.header.stamp = msgconv.time_msg(now_s(self))
        for ev in events:
            row = ev.as_row()
            values = {"stamp_s": repr(float(ev.stamp_s)), "kind": str(row["kind"]),
                      "index": str(getattr(ev, "index", "")), "detail": str(row["detail"])}
            arr.status.append(DiagnosticStatus(level=DiagnosticStatus.OK, name=topics.PILOT_EVENT_STATUS,
                                               hardware_id=self.get_fully_qualified_name(), message=str(row["kind"]),
                                               values=[KeyValue(key=k, value=v) for k, v in values.items()]))
        self.pub_status.publish(arr)

    def _publish_status(self) -> None:
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        from std_msgs.msg import String

        t = now_s(self)
        g = self.guidance
        pos = g.position_enu_m(t) or (math.nan, math.nan)
        mark = g.waypoints.active
        tws, twa = g.wind_speed_angle()
        kv = {
            "mode": str(g.mode), "active_index": g.waypoints.active_index, "marks": len(g.waypoints.marks),
            "validated": len(self.validated), "done": g.done, "inside_count": g.waypoints.inside_count,
            "distance_to_mark_m": math.nan if mark is None else mark.distance_m(*pos),
            "east_m": pos[0], "north_m": pos[1], "tws_mps": tws, "twa_rad": twa,
            "tacks": self.tacks, "jibes": self.jibes,
            "watchdog_overruns": sum(t.overruns for t in self.scheduler.tasks),
        }
        marks = g.waypoints.marks
        if 0 <= g.waypoints.active_index < len(marks):  # the active mark itself, so a viewer sees a new mission
            am = marks[g.waypoints.active_index]
            kv.update(active_mark=am.name, active_mark_east_m=am.east_m, active_mark_north_m=am.north_m)
        for i, ts in self.validated:
            kv[f"wp{i + 1}_validated_s"] = ts
        s = DiagnosticStatus(level=DiagnosticStatus.OK, name="guidance", hardware_id=self.get_fully_qualified_name(),
                             message=f"{g.mode}: mark {g.waypoints.active_index + 1}/{len(g.waypoints.marks)}")
        s.values = [KeyValue(key=k, value=(f"{x:.3f}" if isinstance(x, float) and math.isfinite(x) else str(x)))
                    for k, x in kv.items()]
        arr = DiagnosticArray(status=[s])
        arr.header.stamp = msgconv.time_msg(t)
        self.pub_status.publish(arr)
        if self.last_mode:
            self.pub_mode.publish(String(data=self.last_mode))  # re-sent so late joiners see it

    def close(self) -> None:
        print(f"{self.get_name()}: {task_report(self.scheduler)}", flush=True)


def main(args: list[str] | None = None) -> None:
    sys.exit(spin_node(GuidanceNode, args))


if __name__ == "__main__":
    main()
