"""sim_node: the physics and environment core as a ROS node.

It steps :class:`sail_sim.simulator.Simulator` at ``dt_s``, paced against the
wall clock by ``real_time_factor``, publishes ``/clock`` (at t = 0, then at
``k * clock_period_s + clock_phase_s`` of simulated time), the ground truth ``/sim/accel``,
``/sim/true_wind``, ``/sim/current``, ``/sim/joint_states`` and ``/sim/odom`` (every
``publish_period_s``, in that order), and applies the latest ``/cmd/rudder`` and ``/cmd/sail``.
A diverging integration (:mod:`sail_sim.divergence`) stops the node with the simulated time,
the state and the input most likely at fault, exit code 2. A boat leaving a field file's area
(:class:`~sail_sim.fields.errors.OutOfDomainError`) stops the simulation, never holding the edge value:
the node publishes the reason on ``/sim/stopped`` (latched, stamped with the first instant whose state
cannot be sampled) and stays paused; the launcher ends the run with that reason in its summary.
It can start paused; the std_srvs/SetBool service ``/sim/pause`` pauses
(``True``) and resumes (``False``); with ``start_readers`` (``'topic=count'`` entries, set by the
launcher) the first start is refused, naming what is missing, until those topics have that many
matched subscriptions. Pacing runs on the steady wall clock, so the
node works with ``use_sim_time`` like every other node. The pacing
(:mod:`sail_sim.pacing`) ticks once per clock period (1 to 5 ms of wall time),
so the graph sees a steady stream of small steps, and spreads the backlog of a
late tick over the next ticks. If it falls more than ``max_catch_up_s`` behind
it counts an overrun, logs it (rate-limited), and drops the backlog rather than
falling ever further behind. With ``lockstep`` it is not paced: it advances to
the next step only when every node named in ``lockstep_sensors`` and
``lockstep_pilots`` has acknowledged the current one (:mod:`sail_msgs_py.lockstep`).
"""

from __future__ import annotations

import math
import sys
import time
from typing import Any

from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.node import Node

from sail_msgs_py import msgconv, topics, wire
from sail_msgs_py.lockstep import Barrier, ack_from_msg, step_time_s
from sail_msgs_py.params import declare_params
from sail_msgs_py.rosutil import spin_node
from sail_sim.boat import load_boat
from sail_sim.divergence import DivergenceGuard
from sail_sim.environment import environment_from_config
from sail_sim.fields.errors import OutOfDomainError
from sail_sim.nodes.sim_params import SPECS, environment_from_params, field_site, start_readers
from sail_sim.pacing import Pacer, tick_period_s
from sail_sim.sensors.truth import published_truth
from sail_sim.simulator import Simulator

JOINTS = (topics.JOINT_RUDDER, topics.JOINT_SAIL)
"""The joints of ``/sim/joint_states``, in order."""

LOCKSTEP_RESEND_S = 2.0
"""Lock-step: wall seconds a phase may wait for acknowledgements before its messages are sent again."""


def next_clock_s(t_s: float, period_s: float, phase_s: float) -> float:
    """The first instant ``k * period_s + phase_s`` (k integer) after ``t_s`` (s), with a billionth of a period
    of slack for a ``t_s`` summed from steps (with ``phase_s`` 0 and ``t_s`` on the grid: ``t_s + period_s``)."""
    k = math.floor((t_s - phase_s) / period_s + 1e-9) + 1
    return k * period_s + phase_s


STOP_ACK_TIMEOUT_S = 3.0
"""How long :meth:`SimNode._stop` waits for the readers of ``/sim/stopped`` to acknowledge the reason, s."""


class SimNode(Node):
    """See the module docstring."""

    def __init__(self) -> None:
        super().__init__("sim_node")
        v = declare_params(self, SPECS)
        self.values = v
        env_cfg, base_dir, env_source = environment_from_params(v)
        env = environment_from_config(env_cfg, seed=int(v["seed"]), base_dir=base_dir, site=field_site(v),
                                      source=env_source, path="environment" if v["environment_file"] else "")
        self.boat = load_boat(str(v["boat"]))
        self.sim = Simulator(self.boat, env, n_boats=1, dt_s=float(v["dt_s"]))
        self.sim.reset(east_m=v["start_east_m"], north_m=v["start_north_m"], yaw_enu_rad=v["start_yaw_enu_rad"],
                       u_mps=v["start_speed_mps"])
        self.guard = DivergenceGuard(self.sim)
        self.rtf = float(v["real_time_factor"])
        self.rudder_cmd_rad = 0.0
        self.sheet_cmd_rad = 0.0
        self.paused = bool(v["paused"])
        self.steps = 0
        self._next_clock_s = 0.0
        self._next_pub_s = 0.0
        self._last_overrun_log = -math.inf
        self._last_tick_wall: float | None = None
        self.max_tick_gap_s = 0.0

        def pub(t: topics.Topic) -> Any:
            return self.create_publisher(t.msg_class(), t.relative, t.qos.to_rclpy())

        self.pub_clock = pub(topics.CLOCK)
        self.pub_odom = pub(topics.SIM_ODOM)
        self.pub_wind = pub(topics.SIM_TRUE_WIND)
        self.pub_current = pub(topics.SIM_CURRENT)
        self.pub_accel = pub(topics.SIM_ACCEL)
        self.pub_joints = pub(topics.SIM_JOINT_STATES)
        self.pub_stopped = pub(topics.SIM_STOPPED)
        pubs = {t.relative: p for t, p in (
            (topics.CLOCK, self.pub_clock), (topics.SIM_ODOM, self.pub_odom), (topics.SIM_TRUE_WIND, self.pub_wind),
            (topics.SIM_CURRENT, self.pub_current), (topics.SIM_ACCEL, self.pub_accel),
            (topics.SIM_JOINT_STATES, self.pub_joints), (topics.SIM_STOPPED, self.pub_stopped))}
        self._start_readers = [(name, pubs[name], n)
                               for name, n in start_readers(list(v["start_readers"]), tuple(pubs)).items()]
        self.stop_reason: str | None = None
        """Why the simulation stopped for good (a boat left a field file's area); None while it can run."""
        for t, attr in ((topics.CMD_RUDDER, "rudder_cmd_rad"), (topics.CMD_SAIL, "sheet_cmd_rad")):
            self.create_subscription(t.msg_class(), t.relative, self._setter(attr), t.qos.to_rclpy())
        t = topics.CMD_SAIL_SET
        self.create_subscription(t.msg_class(), t.relative, self._on_sail_set, t.qos.to_rclpy())
        t = topics.CMD_REEF
        self.create_subscription(t.msg_class(), t.relative, self._on_reef, t.qos.to_rclpy())
        from std_srvs.srv import SetBool

        self.create_service(SetBool, topics.SIM_PAUSE_SERVICE.lstrip("/"), self._on_pause)
        tick_s = tick_period_s(self.rtf, min(float(v["clock_period_s"]), float(v["publish_period_s"])))
        self.pacer = Pacer(self.rtf, tick_s, float(v["max_catch_up_s"]), self.sim.dt_s)
        self.pacer.anchor(time.monotonic(), self.sim.t_s)
        self.barrier: Barrier | None = None
        if bool(v["lockstep"]):
            self._setup_lockstep(v)
        else:
            self.create_timer(tick_s, self._tick, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.sim.warm_up()  # the first step is not a stall of ~10 ms (numba loads its kernels at first call)
        self._publish_clock()
        if self.barrier is None:
            self._publish_truth()  # lock-step publishes the truth of step 0 when it starts, once
        self.get_logger().info(
            f"boat {self.boat.name}, dt {self.sim.dt_s} s, "
            f"{'lock-step' if self.barrier is not None else f'real-time factor {self.rtf:g}'}, "
            f"{'paused' if self.paused else 'running'}")

    def _setter(self, attr: str) -> Any:
        def set_value(msg: Any) -> None:
            if math.isfinite(msg.data):
                setattr(self, attr, float(msg.data))
        return set_value

    def _on_sail_set(self, msg: Any) -> None:
        """A sail-set command: a boat without a spinnaker ignores it; an unknown value is logged and dropped."""
        if int(msg.data) not in (topics.SAIL_SET_UPWIND, topics.SAIL_SET_SPINNAKER):
            self.get_logger().warning(f"/cmd/sail_set {msg.data}: unknown; allowed: 0 (upwind), 1 (spinnaker)")
            return
        if self.sim.request_sail_set(int(msg.data)):
            self.get_logger().info(f"sail set -> {int(msg.data)} (change takes "
                                   f"{self.boat.sail_plan.hoist_time_s if self.boat.sail_plan else 0:g} s)")

    def _on_reef(self, msg: Any) -> None:
        """A reef command (fraction of full hoist): saturated by the boat; out of [0, 1] is logged and dropped."""
        r = float(msg.data)
        if not (math.isfinite(r) and 0.0 <= r <= 1.0):
            self.get_logger().warning(f"/cmd/reef {msg.data}: out of range; allowed: a fraction of full hoist "
                                      "in [0, 1]")
            return
        if self.sim.request_reef(r):
            self.get_logger().info(f"reef -> {self.sim.reef_target:.2f} (now {self.sim.reef:.2f})")

    @property
    def overruns(self) -> int:
        """How often the simulator fell too far behind and dropped its backlog."""
        return self.pacer.overruns

    def _on_pause(self, request: Any, response: Any) -> Any:
        missing = self.missing_readers() if not request.data and self.paused and self.steps == 0 else []
        if missing:
            # the start: a node whose /clock (or truth) reader has not matched yet would start late and
            # see its first tasks overdue; the launcher asks again until every link it expects is matched
            response.success = False
            response.message = f"not started: waiting for matched subscriptions: {', '.join(missing)}"
            return response
        self.set_paused(bool(request.data))
        response.success = self.stop_reason is None or bool(request.data)
        response.message = f"{'paused' if self.paused else 'running'} at t = {self.sim.t_s:.3f} s"
        return response

    def missing_readers(self) -> list[str]:
        """The ``start_readers`` entries not met yet, as ``'topic have of want'``."""
        out = []
        for name, pub, want in self._start_readers:
            have = pub.get_subscription_count()
            if have < want:
                out.append(f"/{name} {have} of {want}")
        return out

    def set_paused(self, paused: bool) -> None:
        if self.stop_reason is not None and not paused:
            self.get_logger().warning(f"not resumed: the simulation stopped at t = {self.sim.t_s:.3f} s "
                                      f"({self.stop_reason})")
            return
        if self.paused and not paused:
            self.pacer.anchor(time.monotonic(), self.sim.t_s)
            self._last_tick_wall = None
        self.paused = paused
        self.get_logger().info(f"{'paused' if paused else 'running'} at t = {self.sim.t_s:.3f} s")
        if self.barrier is None and not paused and self.steps == 0:
            self._publish_truth()  # the start once more, now that the graph is connected (the bag gets t = 0)
        b = self.barrier
        if b is not None and not paused:
            if b.phase == "idle" and not self._lockstep_started:
                self._lockstep_started = True
                self._lockstep_begin(0)
            elif b.phase == "idle":
                self._lockstep_advance()

    # -- lock-step (sail_msgs_py.lockstep) ----------------------------------------------------------------
    def _setup_lockstep(self, v: dict[str, Any]) -> None:
        names = [[str(x) for x in v[key] if str(x)] for key in ("lockstep_sensors", "lockstep_pilots")]
        dt = self.sim.dt_s
        self.barrier = Barrier(frozenset(names[0]), frozenset(names[1]), dt,
                               max(1, round(float(v["lockstep_row_period_s"]) / dt)),
                               math.ceil(float(v["lockstep_end_s"]) / dt - 1e-9))
        self._lockstep_started = False
        self.pub_step = self.create_publisher(topics.SIM_STEP.msg_class(), topics.SIM_STEP.relative,
                                              topics.SIM_STEP.qos.to_rclpy())
        a = topics.SIM_STEP_ACK
        self.create_subscription(a.msg_class(), a.relative, self._on_ack, a.qos.to_rclpy())
        self._phase_wall = time.monotonic()
        self._stall_logged = -math.inf
        self.create_timer(0.5, self._check_stall, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _check_stall(self) -> None:
        """A phase waiting more than LOCKSTEP_RESEND_S of wall time: say for whom, and send its messages again
        (a node whose link came up late missed them; nodes take a step they have handled once only)."""
        b = self.barrier
        now = time.monotonic()
        if b is None or self.paused or b.phase == "idle" or now - self._phase_wall < LOCKSTEP_RESEND_S:
            return
        if now - self._stall_logged > 10.0:
            self._stall_logged = now
            self.get_logger().warning(f"lock-step: step t = {step_time_s(b.k, self.sim.dt_s):.2f} s waits "
                                      f"{now - self._phase_wall:.1f} s for {', '.join(sorted(b.waiting))}; resending")
        self._phase_wall = now
        if b.phase == "sensors":
            self._publish_truth(step_time_s(b.k, self.sim.dt_s))
        else:
            self._publish_step()

    def _lockstep_begin(self, k: int) -> None:
        """Step ``k``: its truth out, then wait for the sensors' acknowledgements."""
        assert self.barrier is not None
        self.barrier.begin(k)
        self._phase_wall = time.monotonic()
        self._publish_truth(step_time_s(k, self.sim.dt_s))
        if not self.barrier.sensors:
            self._on_phase("sensors")

    def _on_ack(self, msg: Any) -> None:
        assert self.barrier is not None
        phase = self.barrier.ack(ack_from_msg(msg))
        if phase is not None:
            self._on_phase(phase)

    def _publish_step(self) -> None:
        assert self.barrier is not None
        clock = wire.clock_cdr(step_time_s(self.barrier.k, self.sim.dt_s))
        self.pub_clock.publish(clock)
        self.pub_step.publish(clock)

    def _on_phase(self, phase: str) -> None:
        assert self.barrier is not None
        if phase == "sensors":
            self._phase_wall = time.monotonic()
            self._publish_step()
            if not self.barrier.pilots:
                self.barrier.phase = "idle"
                self._on_phase("pilots")
        elif not self.paused:
            self._lockstep_advance()

    def _lockstep_advance(self) -> None:
        assert self.barrier is not None
        k_next = self.barrier.following_k()
        if k_next is None:
            return  # the mission's end: hold here until stopped
        try:
            while self.steps < k_next:
                self.sim.step(self.rudder_cmd_rad, self.sheet_cmd_rad)
                self.guard.check()  # DivergenceError: spin_node prints it and exits with code 2
                self.steps += 1
            self._lockstep_begin(k_next)
        except OutOfDomainError as exc:
            self._stop(exc)

    def _tick(self) -> None:
        if self.paused:
            return
        now = time.monotonic()
        if self._last_tick_wall is not None:
            self.max_tick_gap_s = max(self.max_tick_gap_s, now - self._last_tick_wall)
        self._last_tick_wall = now
        step = self.pacer.target(now, self.sim.t_s)
        if step.overrun and now - self._last_overrun_log > 5.0:
            self._last_overrun_log = now
            self.get_logger().warning(
                f"overrun: {step.behind_s:.2f} s of simulated time behind at real-time factor "
                f"{self.rtf:g} ({self.overruns} overruns); dropping the backlog")
        target_s = step.target_s
        try:
            while self.sim.t_s + 0.5 * self.sim.dt_s <= target_s:
                self.sim.step(self.rudder_cmd_rad, self.sheet_cmd_rad)
                self.guard.check()  # DivergenceError: spin_node prints it and exits with code 2
                self.steps += 1
                if self.sim.t_s + 1e-9 >= self._next_clock_s:
                    self._publish_clock()
                if self.sim.t_s + 1e-9 >= self._next_pub_s:
                    self._publish_truth()
        except OutOfDomainError as exc:
            self._stop(exc)

    def _stop(self, exc: OutOfDomainError) -> None:
        """Never hold the edge value: the simulation stops for good at the first instant whose state cannot
        be sampled (a boat outside a field file's area), as the in-process engine's loop does; no truth of
        that instant exists, so the last published truth is the last trajectory row. The reason goes out
        latched on ``/sim/stopped``, stamped with that instant."""
        self.stop_reason = str(exc)
        self.paused = True
        self.get_logger().error(f"simulation stopped at t = {self.sim.t_s:.3f} s: {exc}")
        self.pub_stopped.publish(msgconv.stopped_msg(self.sim.t_s, self.stop_reason))
        # The launcher stops the graph when its monitor reads this, and the recorder after this node: wait
        # until every reader (the recorder's included) holds the reason, so that the bag has it too.
        if not self.pub_stopped.wait_for_all_acked(Duration(seconds=STOP_ACK_TIMEOUT_S)):
            self.get_logger().warning(f"not every reader of {topics.SIM_STOPPED.name} acknowledged the stop "
                                      f"within {STOP_ACK_TIMEOUT_S} s")

    def _publish_clock(self) -> None:
        t = self.sim.t_s
        self.pub_clock.publish(wire.clock_cdr(t))
        self._next_clock_s = next_clock_s(t, float(self.values["clock_period_s"]),
                                          float(self.values["clock_phase_s"]))

    def _publish_truth(self, t_s: float | None = None) -> None:
        """The ground truth now, stamped ``t_s`` (default: the simulator's clock) with
        :func:`sail_sim.sensors.truth.published_truth` (whose builder the in-process engine calls); the vectors go
        first and the odometry last, so that a node handling ``/sim/odom`` at t already has the wind,
        current and acceleration of t. They go out as CDR bytes written by :mod:`sail_msgs_py.wire`
        (building rclpy messages cost most of this node's time at 50x real time)."""
        o = self.sim.outputs()
        truth = published_truth(o, 0, o.t_s if t_s is None else t_s)
        t = truth.odom.t_s
        self.pub_accel.publish(wire.accel_stamped_cdr(t, *truth.accel_flu_mps2))
        self.pub_wind.publish(wire.vector3_stamped_cdr(t, *truth.true_wind_enu_mps))
        self.pub_current.publish(wire.vector3_stamped_cdr(t, *truth.current_enu_mps))
        self.pub_joints.publish(wire.joint_state_cdr(t, JOINTS, (float(o.rudder_rad[0]), float(o.sail_rad[0]))))
        self.pub_odom.publish(wire.odometry_cdr(truth.odom))
        self._next_pub_s = o.t_s + float(self.values["publish_period_s"])

    def close(self) -> None:
        print(stop_report(self.steps, self.sim.t_s, self.overruns, self.rtf, self.max_tick_gap_s), flush=True)


def stop_report(steps: int, t_s: float, overruns: int, rtf: float, max_tick_gap_s: float) -> str:
    """The line sim_node prints as it stops: physics steps, simulated time (s), pacing overruns, the
    real-time factor and the longest pause between two pacing ticks (wall s); launchers read the overruns
    from it (:mod:`sail_bringup.graph.overruns`)."""
    return (f"sim_node: {steps} steps, t = {t_s:.2f} s, {overruns} overruns at real-time factor {rtf:g}; "
            f"longest pause between pacing ticks {1e3 * max_tick_gap_s:.1f} ms")


def main(args: list[str] | None = None) -> None:
    sys.exit(spin_node(SimNode, args))


if __name__ == "__main__":
    main()
