"""heading_controller_node: the pilot's heading stage (:class:`sail_pilot.stages.HeadingStage`) as a ROS node.

Compass task (``periods.compass_s``) and GPS task (``periods.gps_s``), as in the
composed pilot: the newest unread ``/imu/data`` (heading, yaw rate) and
``/gps/fix``+``/gps/vel`` (the speed for gain scheduling), from a read-once inbox.
Each ``/pilot/desired_heading`` (one per guidance rudder run) runs the due tasks
and one PID step, and publishes ``/cmd/rudder`` (rad, positive turns to port).
Until a heading to steer arrives (NaN: none yet) the rudder stays at neutral.
"""

from __future__ import annotations

import math
import sys
from typing import Any

from rclpy.node import Node

from sail_msgs_py import topics
from sail_msgs_py.lockstep import LOCKSTEP_SPECS
from sail_msgs_py.params import declare_params
from sail_msgs_py.rosutil import START_INPUTS_SPEC, spin_node
from sail_pilot.config import HeadingControllerConfig, TaskPeriods
from sail_pilot.nodes.host import (
    HOST_SPECS,
    LOCKSTEP_AFTER_SPEC,
    LockstepHost,
    SensorInbox,
    float_msg,
    start_tasks,
    task_report,
    task_time_s,
)
from sail_pilot.nodes.pilot_params import specs_from_validated
from sail_pilot.stages import HeadingStage
from sail_pilot.validation import from_mapping

TASKS = ("periods.compass_s", "periods.gps_s", "periods.rudder_s")
SPECS = (specs_from_validated(HeadingControllerConfig, "heading.")
         + [s for s in specs_from_validated(TaskPeriods, "periods.") if s.name in TASKS]
         + HOST_SPECS[:2] + LOCKSTEP_SPECS + [LOCKSTEP_AFTER_SPEC, START_INPUTS_SPEC])


class HeadingControllerNode(Node):
    def __init__(self) -> None:
        super().__init__("heading_controller_node")
        v = declare_params(self, SPECS)
        self.values = v
        cfg = from_mapping(HeadingControllerConfig, {k.split(".", 1)[1]: v[k] for k in v if k.startswith("heading.")},
                           "heading")
        self.stage = HeadingStage(cfg)
        self.inbox = SensorInbox()
        self.inbox.subscribe(self, gps=True, wind=False, compass=True)
        d = topics.PILOT_DESIRED_HEADING
        self.create_subscription(d.msg_class(), d.relative, self._on_desired, d.qos.to_rclpy())
        self.pub = self.create_publisher(topics.CMD_RUDDER.msg_class(), topics.CMD_RUDDER.relative,
                                         topics.CMD_RUDDER.qos.to_rclpy())
        lockstep = bool(v["lockstep"])
        tasks = [("compass", float(v["periods.compass_s"]), lambda t: self.stage.observe_compass(
                      self.inbox.read_compass())),
                 ("gps", float(v["periods.gps_s"]), lambda t: self.stage.observe_gps(self.inbox.read_gps()))]
        self.expected = 0
        """Lock-step: the guidance rudder runs so far (one /pilot/desired_heading each)."""
        if lockstep:
            tasks.append(("rudder", float(v["periods.rudder_s"]), self._count_rudder_run))
        self.scheduler = start_tasks(self, tasks, float(v["tick_s"]), float(v["input_delay_s"]), lockstep=lockstep)
        self.pending: list[float | None] = []
        self.handled = 0
        self.lockstep: LockstepHost | None = None
        if lockstep:
            self.lockstep = LockstepHost(self, float(v["lockstep_dt_s"]), self.scheduler.run_due,
                                         self.scheduler.next_due_s, str(v["lockstep_after"]),
                                         ready=lambda: self.handled + len(self.pending) >= self.expected,
                                         finish=self._steer_pending)

    def _count_rudder_run(self, t_s: float) -> None:
        self.expected += 1

    def _on_desired(self, msg: Any) -> None:
        steer = float(msg.data) if math.isfinite(msg.data) else None
        if self.lockstep is not None:  # steered once the step's own tasks have run (LockstepHost)
            self.pending.append(steer)
            self.lockstep.poke()
            return
        t = task_time_s(self, float(self.values["input_delay_s"]))
        self.scheduler.run_due(t)  # the compass and GPS tasks due by now run first, as in the composed pilot
        self.pub.publish(float_msg(self.stage.step(t, steer)))

    def _steer_pending(self, t_s: float) -> None:
        for steer in self.pending:
            self.pub.publish(float_msg(self.stage.step(t_s, steer)))
            self.handled += 1
        self.pending.clear()

    def close(self) -> None:
        print(f"{self.get_name()}: {task_report(self.scheduler)}", flush=True)


def main(args: list[str] | None = None) -> None:
    sys.exit(spin_node(HeadingControllerNode, args))


if __name__ == "__main__":
    main()
