"""sail_controller_node: the pilot's sail stage (:class:`sail_pilot.stages.SailStage`) as a ROS node.

Each ``/pilot/sail_request`` (one per guidance rudder run) becomes one sheet
limit on ``/cmd/sail`` (rad, in [0, pi/2]): the request's sheet override
(holding at a mark, out of irons, done), else the polar's best trim for the
request's (TWS, TWA) or the fallback law on its apparent wind angle, with the
bear-away assist when the request allows it. When the stage's sail set (the
polar's spinnaker hoist/drop with hysteresis, :mod:`sail_pilot.sail_set`)
changes, it is published on ``/cmd/sail_set`` (std_msgs/UInt8) first, and so is the stage's reef
(the polar's reef factor with hysteresis, :mod:`sail_pilot.reef`) on ``/cmd/reef`` (std_msgs/Float32,
fraction of full hoist). The node reads no sensor and estimates no wind: guidance does, once.
"""

from __future__ import annotations

import math
import sys
from typing import Any

from rclpy.node import Node

from sail_msgs_py import msgconv, topics
from sail_msgs_py.lockstep import LOCKSTEP_SPECS
from sail_msgs_py.params import declare_params
from sail_msgs_py.rosutil import START_INPUTS_SPEC, spin_node
from sail_pilot.config import SailControllerConfig, TaskPeriods
from sail_pilot.nodes.host import HOST_SPECS, LOCKSTEP_AFTER_SPEC, LockstepHost, float_msg, load_polar, section
from sail_pilot.nodes.pilot_params import specs_from_validated
from sail_pilot.scheduler import TaskScheduler
from sail_pilot.stages import SailRequest, SailStage
from sail_pilot.validation import from_mapping

SPECS = (specs_from_validated(SailControllerConfig, "sail.") + [s for s in HOST_SPECS if s.name == "polar"]
         + [s for s in specs_from_validated(TaskPeriods, "periods.") if s.name == "periods.rudder_s"]
         + LOCKSTEP_SPECS + [LOCKSTEP_AFTER_SPEC, START_INPUTS_SPEC])


class SailControllerNode(Node):
    def __init__(self) -> None:
        super().__init__("sail_controller_node")
        v = declare_params(self, SPECS)
        cfg = from_mapping(SailControllerConfig, section(v, "sail."), "sail")
        self.stage = SailStage(cfg, load_polar(str(v["polar"])))
        self.requests = 0
        self.bad = 0
        r = topics.PILOT_SAIL_REQUEST
        self.create_subscription(r.msg_class(), r.relative, self._on_request, r.qos.to_rclpy())
        self.pub = self.create_publisher(topics.CMD_SAIL.msg_class(), topics.CMD_SAIL.relative,
                                         topics.CMD_SAIL.qos.to_rclpy())
        ss = topics.CMD_SAIL_SET
        self.pub_set = self.create_publisher(ss.msg_class(), ss.relative, ss.qos.to_rclpy())
        self.sail_set_sent = topics.SAIL_SET_UPWIND  # the simulator starts on the upwind set
        rf = topics.CMD_REEF
        self.pub_reef = self.create_publisher(rf.msg_class(), rf.relative, rf.qos.to_rclpy())
        self.reef_sent = 1.0  # and at full hoist
        self.lockstep: LockstepHost | None = None
        if bool(v["lockstep"]):  # no task of its own: a copy of guidance's rudder schedule counts the requests due
            self.rudder_runs = TaskScheduler(0.0)
            self.rudder_runs.add("rudder", float(v["periods.rudder_s"]), self._count_rudder_run)
            self.expected = 0
            self.lockstep = LockstepHost(self, float(v["lockstep_dt_s"]), self.rudder_runs.run_due, lambda: math.inf,
                                         str(v["lockstep_after"]), ready=lambda: self.requests >= self.expected)

    def _count_rudder_run(self, t_s: float) -> None:
        self.expected += 1

    def _on_request(self, msg: Any) -> None:
        try:
            values = msgconv.float_array_from_msg(msg, topics.SAIL_REQUEST_FIELDS, topics.PILOT_SAIL_REQUEST.name)
        except ValueError as exc:
            self.bad += 1
            if self.bad == 1:
                self.get_logger().error(f"ignored: {exc}")
            return
        self.requests += 1
        sheet_rad = self.stage.step(SailRequest.from_values(values)).sheet_rad
        if self.stage.sail_set != self.sail_set_sent:  # a change only (reliable, before the lock-step ack)
            self.sail_set_sent = self.stage.sail_set
            self.pub_set.publish(ss_msg(self.sail_set_sent))
        if self.stage.reef != self.reef_sent:
            self.reef_sent = self.stage.reef
            self.pub_reef.publish(reef_msg(self.reef_sent))
        self.pub.publish(float_msg(sheet_rad))
        if self.lockstep is not None:
            self.lockstep.poke()

    def close(self) -> None:
        print(f"{self.get_name()}: {self.requests} sail requests, {self.bad} malformed", flush=True)


def ss_msg(sail_set: int) -> Any:
    """A ``/cmd/sail_set`` message."""
    msg = topics.CMD_SAIL_SET.msg_class()()
    msg.data = int(sail_set)
    return msg


def reef_msg(reef: float) -> Any:
    """A ``/cmd/reef`` message (fraction of full hoist)."""
    msg = topics.CMD_REEF.msg_class()()
    msg.data = float(reef)
    return msg


def main(args: list[str] | None = None) -> None:
    sys.exit(spin_node(SailControllerNode, args))


if __name__ == "__main__":
    main()
