"""``foxglove_node``: the live view. A Foxglove WebSocket server fed by every topic of the graph.

- Topics: every topic that has a publisher (``exclude_regex`` aside) is
  advertised as it appears (the recorder's discovery,
  :class:`sail_bringup.bag.discovery.TopicDiscovery`), with the ros2msg
  schema the bag writer uses; a raw rclpy subscription is opened when the
  first client subscribes to it and closed when the last one leaves, and its
  CDR bytes go to the clients untouched. The subscriptions sit in a
  :class:`~sail_bringup.bag.inbox.RawInbox` (a private node no executor
  wakes up for) and are emptied every ``forward_period_s`` of wall time (40 ms:
  25 updates a second, as smooth as a viewer needs): the cost is one Python
  call per message, not one executor round and wake-up, whatever the rates.
- Time: with ``sim_time`` (the default) the node reads ``/clock`` itself, in
  its inbox (not through rclpy's time source, which would wake the executor
  at every tick), and the latest clock is broadcast after each take, so
  Foxglove's clock follows the simulation at any real-time factor; messages
  are logged with it. Without ``sim_time``: the wall clock.
  The node itself runs without ``use_sim_time`` (its timers are on wall time).
- From clients: a ``nav_msgs/Path`` on ``/mission/waypoints`` is published
  (latched) for the pilot; every ROS service of the graph (``/sim/pause``...)
  is offered as a Foxglove service; parameters are read and set through the
  nodes' ``rcl_interfaces`` services (``/node.param``); anything else is
  refused with a status message (:mod:`sail_bringup.live.server`).
- The scene: with ``scene`` true the node also publishes ``/viz/scene``
  (:class:`sail_bringup.viz.node.SceneAdapter`).

A client that reads slowly or not at all never slows the graph: the SDK
drops its oldest messages (``message_backlog`` per client). At the end the
node prints what it forwarded (messages, bytes, bytes per wall second) and the
outbox-full reports.
"""

from __future__ import annotations

import re
import sys
import time
from typing import Any

from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from sail_bringup.bag.discovery import TopicDiscovery, msg_class
from sail_bringup.bag.inbox import INBOX_SUFFIX, RawInbox
from sail_bringup.bag.qos import recording_choice
from sail_bringup.live.calls import IGNORED_SERVICE_PREFIXES, NodeCalls, ParameterCaller, ServiceCaller
from sail_bringup.live.server import DEFAULT_HOST, DEFAULT_PORT, WRITABLE, ClientGate, LiveServer
from sail_bringup.viz.node import SCENE_SPECS, SCENE_TOPICS, SceneAdapter
from sail_msgs_py import topics
from sail_msgs_py.cdr import header_stamp_ns
from sail_msgs_py.errors import CdrError
from sail_msgs_py.params import ParamSpec, declare_params
from sail_msgs_py.rosutil import spin_node

NODE_NAME = "foxglove_node"
LIVE_SPECS = [
    ParamSpec("host", DEFAULT_HOST, "address the WebSocket server binds to (127.0.0.1: this machine only)"),
    ParamSpec("port", DEFAULT_PORT, "TCP port of the WebSocket server (0: any free port)", "", 0, 65535),
    ParamSpec("message_backlog", 1024, "messages buffered per client before its oldest are dropped", "", 16,
              1_000_000),
    ParamSpec("exclude_regex", "^/clock$", "topics not forwarded (regular expression; /clock is sent as "
              "server time instead)"),
    ParamSpec("discovery_period_s", 0.5, "wall time between two looks at the graph for new topics and services",
              "s", 0.05, 60.0),
    ParamSpec("forward_period_s", 0.04, "wall time between two takes of what arrived on the forwarded topics, "
              "each followed by a broadcast of the time (the added latency; each take is a wake-up of this "
              "process, about 0.3 ms of CPU on this kind of machine)", "s", 0.001, 1.0),
    ParamSpec("queue_depth", 100, "depth of each forwarding subscription: the messages of one topic kept between "
              "two takes (older ones are dropped)", "", 1, 100000),
    ParamSpec("scene", True, "also publish the scene on /viz/scene"),
    ParamSpec("sim_time", True, "stamp and broadcast the latest /clock (read by this node; false: the wall "
              "clock). Leave use_sim_time false: this node follows /clock without rclpy's time source"),
]
SPECS = LIVE_SPECS + SCENE_SPECS


class FoxgloveNode(Node):
    """See the module docstring."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        v = declare_params(self, SPECS)
        self.values = v
        try:
            exclude = re.compile(str(v["exclude_regex"]))
        except re.error as exc:
            from sail_msgs_py.params import ParameterError

            raise ParameterError(f"{self.get_fully_qualified_name()}: parameter 'exclude_regex' = "
                                 f"{v['exclude_regex']!r} is not a regular expression ({exc})") from None
        self.calls = NodeCalls(self)
        self.param_caller = ParameterCaller(self.calls, skip_nodes=(self.get_fully_qualified_name(),))
        self.service_caller = ServiceCaller(self.calls)
        self._types: dict[str, str] = {}
        self._offered: dict[str, list[Any]] = {}
        self._pubs = {t: self.create_publisher(msg_class(m), t.lstrip("/"), topics.LATCHED_QOS.to_rclpy())
                      for t, m in WRITABLE.items()}
        self._clock = self.get_clock()
        self.server = LiveServer(self._gate(), str(v["host"]), int(v["port"]), int(v["message_backlog"]))
        self.inbox = RawInbox(NODE_NAME + INBOX_SUFFIX, self.context)
        self.discovery = TopicDiscovery(self, lambda t: not exclude.search(t), self._advertise, "forwarded")
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(float(v["forward_period_s"]), self._forward, clock=wall)
        self.create_timer(float(v["discovery_period_s"]), self._discover, clock=wall)
        self.scene = SceneAdapter(self, v, subscribe=False) if v["scene"] else None
        self._scene_topics = {t.name for t in SCENE_TOPICS} if self.scene is not None else set()
        """Topics this node subscribes to whatever the clients do: what the scene reads."""
        self._t0 = time.monotonic()
        self._last_time_ns = -1
        self._clock_ns = 0
        """The latest /clock (ns; 0 before the first)."""
        self._sim_time = bool(v["sim_time"])
        if self._sim_time:
            self.inbox.open(topics.CLOCK.name, topics.CLOCK.msg_class(), topics.CLOCK.qos.to_rclpy(), self._on_clock)
        self._discover()
        from sail_bringup.graph.live import live_url

        print(f"{NODE_NAME}: {live_url(self.server.port, self.server.host)}", flush=True)

    def _gate(self) -> ClientGate:
        from rclpy.serialization import deserialize_message

        def set_parameters(params: list[tuple[str, Any]]) -> list[tuple[str, Any]]:
            values, refused = self.param_caller.set(params)
            if refused:
                self.server.refuse("parameters not set: " + "; ".join(refused))
            return values

        return ClientGate(
            publish=lambda topic, data: self._pubs[topic].publish(data),
            decode=lambda msgtype, data: deserialize_message(data, msg_class(msgtype)),
            subscribed=lambda topic: self.calls.post(lambda: self._open(topic)),
            unsubscribed=lambda topic: self.calls.post(lambda: self._close(topic)),
            get_parameters=self.param_caller.get,
            set_parameters=set_parameters,
        )

    # -- topics ----------------------------------------------------------------------------------
    def _advertise(self, topic: str, msgtype: str, offered: list[Any]) -> str:
        msg_class(msgtype)  # UnknownTypeError: not forwarded
        self.server.add_topic(topic, msgtype)  # UnknownTypeError if it has no ros2msg definition
        self._types[topic], self._offered[topic] = msgtype, offered
        spec = recording_choice(offered, int(self.values["queue_depth"]))
        self.get_logger().info(f"advertised {topic} [{msgtype}]")
        self._open(topic)
        return spec.reliability

    def _wanted(self, topic: str) -> bool:
        return bool(self.server.subscribers(topic)) or topic in self._scene_topics

    def _open(self, topic: str) -> None:
        if topic in self.inbox or topic not in self._types or not self._wanted(topic):
            return
        spec = recording_choice(self._offered[topic], int(self.values["queue_depth"]))
        server, now_ns = self.server, self.now_ns
        scene = self.scene if topic in self._scene_topics else None

        def one(data: bytes) -> None:
            if scene is not None:
                scene.feed(topic, data)
            if server.subscribers(topic):
                server.forward(topic, data, now_ns())

        self.inbox.open(topic, msg_class(self._types[topic]), spec.to_rclpy(), one)

    def _close(self, topic: str) -> None:
        if not self._wanted(topic):
            self.inbox.close(topic)

    def _discover(self) -> None:
        self.discovery.poll()
        for name, types in self.get_service_names_and_types():
            if name in self.server.services or not types or types[0].startswith(IGNORED_SERVICE_PREFIXES):
                continue
            try:
                self.server.add_service(name, types[0], self.service_caller.handler(name, types[0]))
                self.get_logger().info(f"offered service {name} [{types[0]}]")
            except Exception as exc:  # a service type this install cannot describe: not offered
                self.get_logger().warning(f"service {name} [{types[0]}] not offered: {exc}")
                self.server.skip_service(name)

    def _on_clock(self, data: bytes) -> None:
        try:
            self._clock_ns = header_stamp_ns(data)
        except CdrError as exc:
            self.get_logger().warning(f"/clock message not decoded: {exc}", throttle_duration_sec=5.0)
            return
        if self.server.subscribers(topics.CLOCK.name):  # forwarded too if exclude_regex lets it through
            self.server.forward(topics.CLOCK.name, data, self._clock_ns)

    def now_ns(self) -> int:
        """The latest /clock with ``sim_time``, else the node's (wall) clock, ns."""
        return self._clock_ns if self._sim_time else self._clock.now().nanoseconds

    def _forward(self) -> None:
        self.inbox.poll()
        self._broadcast_time()

    def _broadcast_time(self) -> None:
        now = self.now_ns()
        if now != self._last_time_ns and now > 0:
            self.server.broadcast_time(now)
            self._last_time_ns = now

    # -- end ---------------------------------------------------------------------------------------
    def report(self) -> str:
        st, wall = self.server.stats, max(1e-9, time.monotonic() - self._t0)
        return (f"{NODE_NAME}: forwarded {st.messages} messages, {st.bytes} bytes in {wall:.1f} s "
                f"({st.bytes / wall:.0f} B/s) on {len(self.server.channels)} channels; "
                f"{st.refused} client messages refused; slow-client outbox-full reports: {self.server.drops.total}")

    def close(self) -> None:
        print(self.report(), flush=True)
        self.server.stop()
        self.inbox.destroy()


def main(args: list[str] | None = None) -> None:
    sys.exit(spin_node(FoxgloveNode, args))


if __name__ == "__main__":
    main()
