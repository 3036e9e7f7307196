"""The one place where sailbot nodes start and stop rclpy (this module imports rclpy lazily).

Jazzy's ``rclpy.init()`` is not yet a context manager, so :func:`ros_session`
gives the ros2/examples shape on Jazzy too::

    def main(args=None):
        return spin_node(SimNode, args)

:func:`spin_node` builds the node, spins it, turns Ctrl-C, SIGTERM and an
external shutdown into a clean exit (code 0; a signal stops the node between two
callbacks, :mod:`sail_msgs_py.stopsignals`), and a :class:`~sail_msgs_py.errors.SailbotError`
raised while building the node (a bad parameter, a missing boat file) into a
one-line error on stderr and exit code 2; so does one raised by a callback while the
node spins (the node stops). Once the node is built it logs
``node ready`` (:data:`READY_MESSAGE`), which launchers wait for.

Nodes spin on rclpy's C++ ``EventsExecutor`` (about three times less CPU per
callback than the Python ``SingleThreadedExecutor``; that is what lets the
whole graph run at high real-time factors on two cores). ``SAILBOT_EXECUTOR=single``
(:data:`EXECUTOR_ENV`) selects the Python executor instead.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from sail_msgs_py.errors import SailbotError
from sail_msgs_py.params import ParamSpec, topic_counts

EXIT_BAD_PARAMETER = 2
READY_MESSAGE = "node ready"
"""Logged by :func:`spin_node` once the node is built; launchers wait for it."""
READY_PATTERN = r"\bnode ready\b"
CLOCK_MATCHED_MESSAGE = "clock matched"
"""Logged by :func:`spin_node` on sim time, once the node's ``/clock`` subscription has matched a publisher
(and each of its ``start_inputs`` as many as it names: :func:`watch_clock`)."""
CLOCK_MATCHED_PATTERN = r"\bclock matched\b"
CLOCK_WATCH_PERIOD_S = 0.01
"""How often (steady wall time, s) a node on sim time looks whether its ``/clock`` reader has matched."""
EXECUTOR_ENV = "SAILBOT_EXECUTOR"
EXECUTORS = ("events", "single")
"""Allowed values of :data:`EXECUTOR_ENV`: rclpy's C++ EventsExecutor (default) or SingleThreadedExecutor."""
START_INPUTS_SPEC = ParamSpec(
    "start_inputs", [""], "log 'clock matched' (which the launcher waits for before it starts the clock) only once "
    "each of these subscriptions of this node has matched at least this many publishers, as 'topic=count' "
    "(relative names; the launcher sets one entry per input link from the node registry)", element="string")
"""The start handshake's reader side for the pilot nodes (:func:`watch_clock`)."""
SPIN_TIMEOUT_S = 0.1
"""Longest wait of one ``spin_once``, s: how soon a node notices a stop signal or a shut-down context."""


class ExecutorChoiceError(SailbotError):
    """:data:`EXECUTOR_ENV` names no known executor."""


def executor_name(value: str | None = None) -> str:
    """The executor to spin nodes on: ``value``, else :data:`EXECUTOR_ENV`, else ``events``."""
    import os

    name = (value if value is not None else os.environ.get(EXECUTOR_ENV, "")).strip().lower() or EXECUTORS[0]
    if name not in EXECUTORS:
        raise ExecutorChoiceError(f"{EXECUTOR_ENV} = {name!r}: allowed: {', '.join(EXECUTORS)}")
    return name


def make_executor(name: str | None = None) -> Any:
    """A new executor (see :func:`executor_name`); create it inside a ROS session."""
    if executor_name(name) == "events":
        from rclpy.experimental.events_executor import EventsExecutor

        return EventsExecutor()
    from rclpy.executors import SingleThreadedExecutor

    return SingleThreadedExecutor()


def spin_forever(node: Any, executor: Any, stop_requested: Callable[[], bool] = lambda: False) -> None:
    """Spin ``node`` on ``executor`` until the context shuts down or ``stop_requested()`` is true.

    A ``spin_once`` loop, not ``executor.spin()``: Jazzy's EventsExecutor.spin() neither returns
    nor lets go of the CPU once a callback raises or a signal shuts the context down, while
    ``spin_once`` hands both back to Python (the exception propagates). :func:`spin_node` stops on
    :class:`~sail_msgs_py.stopsignals.StopSignals`, checked between two callbacks.
    """
    executor.add_node(node)
    try:
        while node.context.ok() and not stop_requested():
            executor.spin_once(timeout_sec=SPIN_TIMEOUT_S)
    finally:
        executor.remove_node(node)


@contextlib.contextmanager
def ros_session(args: Sequence[str] | None = None, signals: bool = True) -> Iterator[None]:
    """``rclpy.init(args)`` on entry and ``rclpy.try_shutdown()`` on exit; with ``signals`` False rclpy
    installs no SIGINT/SIGTERM handlers (the caller handles them: :func:`spin_node`)."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    from rclpy.utilities import try_shutdown

    rclpy.init(args=None if args is None else list(args),
               signal_handler_options=None if signals else SignalHandlerOptions.NO)
    try:
        yield
    finally:
        # A signal may already have shut the context down (rclpy's handler and KeyboardInterrupt race).
        with contextlib.suppress(Exception):
            try_shutdown()


def watch_clock(node: Any) -> None:
    """On sim time, log :data:`CLOCK_MATCHED_MESSAGE` once the node's ``/clock`` subscription (rclpy's time
    source) has matched a publisher, and each subscription its ``start_inputs`` parameter names (if it has
    one: :data:`START_INPUTS_SPEC`) as many publishers as it says; a launcher waits for it before it starts
    the clock.

    The launcher's own view of the graph shows that both ends of a link exist, not that this reader has
    matched that writer: a node whose ``/clock`` reader matched later would start with its first tasks
    overdue (seen: a pilot's first run 4 s of simulated time late at 50x), and in lock-step a controller
    whose reader of guidance's messages or acknowledgements matched after step 0 waited for them for ever
    (seen once in a loaded test run). The publisher's side (``sim_node`` ``start_readers``) counts its
    matched readers; this is the reader's side. An entry naming a topic the node does not subscribe to
    raises :class:`~sail_msgs_py.params.ParameterError`.
    """
    from rclpy.clock import Clock
    from rclpy.clock_type import ClockType

    inputs = _start_inputs(node)  # checked on or off sim time
    subs = [s for s in node.subscriptions if s.topic_name == "/clock"]
    if not subs:
        return
    timer: Any = None

    def check() -> None:
        if subs[0].get_publisher_count() > 0 and all(
                max(s.get_publisher_count() for s in group) >= n for group, n in inputs):
            timer.cancel()
            node.get_logger().info(CLOCK_MATCHED_MESSAGE)

    timer = node.create_timer(CLOCK_WATCH_PERIOD_S, check, clock=Clock(clock_type=ClockType.STEADY_TIME))


def _start_inputs(node: Any) -> list[tuple[list[Any], int]]:
    """The node's ``start_inputs`` as (its subscriptions on that topic, the publisher count to wait for)."""
    if not node.has_parameter(START_INPUTS_SPEC.name):
        return []
    ns = node.get_namespace().rstrip("/") + "/"
    by_topic: dict[str, list[Any]] = {}
    for sub in node.subscriptions:
        name = str(sub.topic_name)
        by_topic.setdefault(name[len(ns):] if name.startswith(ns) else name.lstrip("/"), []).append(sub)
    entries = list(node.get_parameter(START_INPUTS_SPEC.name).value or [])
    wanted = topic_counts(START_INPUTS_SPEC.name, entries, tuple(sorted(by_topic)))
    return [(by_topic[t], n) for t, n in wanted.items()]


def freeze_heap() -> None:
    """Collect once, then move every object alive into the collector's permanent generation (``gc.freeze``).

    A node's heap after start-up (rclpy, numpy, message classes, its configuration) never becomes garbage;
    without this, each full collection walks all of it again: in sim_node (135,000 objects) one took
    86-114 ms, against 0.01 ms after the freeze; at 50x real time a pilot period is 10 ms of wall
    time. Objects made later are collected as usual.
    """
    import gc

    gc.collect()
    gc.freeze()


def spin_node(factory: Callable[[], Any], args: Sequence[str] | None = None) -> int:
    """Create a node with ``factory()`` inside a ROS session and spin it until shutdown.

    SIGINT and SIGTERM stop it between two callbacks (:class:`~sail_msgs_py.stopsignals.StopSignals`):
    no callback is interrupted, and the node closes with its context valid; exit code 0."""
    import os

    from rclpy.executors import ExternalShutdownException
    from rclpy.utilities import ok

    from sail_msgs_py.stopsignals import StopSignals

    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    node = None
    try:
        with StopSignals() as stop, ros_session(args, signals=False):
            try:
                executor = make_executor()
                node = factory()
                watch_clock(node)
            except SailbotError as exc:
                print(f"error: {exc}", file=sys.stderr, flush=True)
                return EXIT_BAD_PARAMETER
            node.get_logger().info(READY_MESSAGE)
            freeze_heap()
            try:
                spin_forever(node, executor, lambda: stop.requested)
            except SailbotError as exc:  # a callback met bad input or a bad state (e.g. a diverging simulation)
                print(f"error: {exc}", file=sys.stderr, flush=True)
                return EXIT_BAD_PARAMETER
            except Exception:
                if ok():
                    raise
                # the context was shut down under a callback (by something other than our signals):
                # that is a normal stop, not a crash
            finally:
                _close_node(node)  # while the context is valid: a node may still publish as it closes
                node = None
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            _close_node(node)
    return 0


def _close_node(node: Any) -> None:
    """The node's own ``close()`` if it has one, then ``destroy_node()``; errors are not raised. A node run
    at a lower priority (an observer) gets its session's default share back first, so that it finishes
    (a bag) and exits promptly on a busy machine (:func:`sail_msgs_py.lifeline.restore_priority`)."""
    from sail_msgs_py.lifeline import restore_priority

    restore_priority()
    with contextlib.suppress(Exception):
        close = getattr(node, "close", None)
        if callable(close):
            close()
        node.destroy_node()


class Probe:
    """An in-process rclpy node for tests and tools: publish, collect messages, spin until a condition.

    Use inside :func:`ros_session`::

        with ros_session([]):
            probe = Probe("probe")
            fixes = probe.collect(topics.GPS_FIX)
            assert probe.spin_until(lambda: len(fixes) >= 3, timeout_s=10)
            probe.close()
    """

    def __init__(self, name: str = "sailbot_probe") -> None:
        import rclpy

        self.node: Any = rclpy.create_node(name)
        self.executor = make_executor()
        self.executor.add_node(self.node)

    def publisher(self, topic: Any, qos: Any = None) -> Any:
        """A publisher for a :class:`sail_msgs_py.topics.Topic` (its contract QoS unless ``qos`` is given)."""
        return self.node.create_publisher(topic.msg_class(), topic.relative, qos or topic.qos.to_rclpy())

    def collect(self, topic: Any, qos: Any = None) -> list[Any]:
        """Subscribe to ``topic`` and return the (live) list its messages are appended to."""
        got: list[Any] = []
        self.node.create_subscription(topic.msg_class(), topic.relative, got.append, qos or topic.qos.to_rclpy())
        return got

    def spin_until(self, predicate: Callable[[], bool], timeout_s: float, step_s: float = 0.02) -> bool:
        """Spin until ``predicate()`` is true (returns True) or ``timeout_s`` passes (returns False)."""
        import time

        deadline = time.monotonic() + timeout_s
        while not predicate():
            if time.monotonic() > deadline:
                return False
            self.executor.spin_once(timeout_sec=step_s)
        return True

    def spin_for(self, duration_s: float) -> None:
        """Spin for ``duration_s`` seconds."""
        self.spin_until(lambda: False, duration_s)

    def close(self) -> None:
        """Destroy the node and shut its executor down.

        The shutdown matters: Jazzy's EventsExecutor keeps the node's entities alive in DDS (a latched
        publisher goes on serving its last message to later sessions of the same process) until it is shut
        down, even after ``remove_node`` and ``destroy_node``.
        """
        with contextlib.suppress(Exception):
            self.executor.remove_node(self.node)
        with contextlib.suppress(Exception):
            self.executor.shutdown()
        self.node.destroy_node()
