"""Graph discovery shared by the bag recorder and the live view: find topics as they appear.

:class:`TopicDiscovery` polls ``get_topic_names_and_types()`` of an rclpy node
and calls ``subscribe(topic, msgtype, offered_qos)`` once for every selected
topic that has a publisher (a topic with subscribers only is left for later:
the QoS to match is not known yet). A topic whose type cannot be handled
(``subscribe`` raises :class:`UnknownTypeError`) is logged once and skipped.
It also warns once when a best-effort publisher joins a topic that was
subscribed reliable (its messages would not arrive).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

from sail_bringup.bag.errors import UnknownTypeError
from sail_bringup.bag.qos import make_qos


def _duration_ns(d: object) -> int:
    ns = getattr(d, "nanoseconds", None)
    return int(ns) if ns is not None else 2**63 - 1


def offered_qos(profile: Any) -> Any:
    """rclpy's view of a publisher's QoS (``QoSProfile``) -> a rosbags :class:`Qos`."""

    def name(policy: object, fallback: str) -> str:
        n = getattr(policy, "name", fallback).lower()
        return fallback if n in ("unknown", "system_default", "best_available") else n

    return make_qos(
        name(profile.reliability, "reliable"), name(profile.durability, "volatile"),
        depth=profile.depth, history=name(profile.history, "keep_last"),
        deadline_ns=_duration_ns(profile.deadline), lifespan_ns=_duration_ns(profile.lifespan),
        liveliness=name(profile.liveliness, "automatic"),
        liveliness_lease_ns=_duration_ns(profile.liveliness_lease_duration),
    )


def msg_class(msgtype: str) -> type:
    """Import the rclpy class of ``pkg/msg/Name``; UnknownTypeError if this install lacks it."""
    try:
        pkg, kind, cls = msgtype.split("/")
        return getattr(importlib.import_module(f"{pkg}.{kind}"), cls)  # type: ignore[no-any-return]
    except (ValueError, ImportError, AttributeError) as exc:
        raise UnknownTypeError(f"type {msgtype!r} cannot be imported here ({exc})") from None


Subscriber = Callable[[str, str, list[Any]], str]
"""``subscribe(topic, msgtype, offered_qos) -> reliability`` (``"reliable"`` or ``"best_effort"``)."""


class TopicDiscovery:
    """See the module docstring. Call :meth:`poll` from a timer of ``node``."""

    def __init__(self, node: Any, matches: Callable[[str], bool], subscribe: Subscriber, what: str) -> None:
        self.node = node
        self.matches = matches
        self.subscribe = subscribe
        self.what = what
        """What the subscriptions are for, in messages (e.g. ``recorded``)."""
        self.subscribed: dict[str, str] = {}
        """topic -> the reliability it was subscribed with."""
        self._skipped: set[str] = set()
        self._warned: set[str] = set()
        self._pub_counts: dict[str, int] = {}

    def poll(self) -> None:
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self.subscribed:
                self._check_late_publishers(topic)
                continue
            if topic in self._skipped or not self.matches(topic):
                continue
            pubs = self.node.get_publishers_info_by_topic(topic)
            if not pubs:
                continue  # subscribers only so far: the QoS to match is not known yet
            if len(types) > 1:
                self.node.get_logger().warning(f"topic {topic} has several types {types}; using {types[0]}")
            try:
                self.subscribed[topic] = self.subscribe(topic, types[0], [offered_qos(p.qos_profile) for p in pubs])
            except UnknownTypeError as exc:
                self._skipped.add(topic)
                self.node.get_logger().error(f"{topic} is not {self.what}: {exc}")
                continue
            self._pub_counts[topic] = len(pubs)

    def _check_late_publishers(self, topic: str) -> None:
        """Warn once if a publisher that joined later is best effort while we subscribed reliable."""
        if topic in self._warned or self.subscribed.get(topic) != "reliable":
            return
        pubs = self.node.get_publishers_info_by_topic(topic)
        if len(pubs) == self._pub_counts.get(topic, 0):
            return
        self._pub_counts[topic] = len(pubs)
        if any(offered_qos(p.qos_profile).reliability.name == "BEST_EFFORT" for p in pubs):
            self._warned.add(topic)
            self.node.get_logger().warning(
                f"a best-effort publisher joined {topic} after it was subscribed reliable; its messages are not "
                f"{self.what} (restart once all publishers are up)"
            )


DRAIN_MAX = 1000
"""Most messages taken from one subscription per callback before the executor runs again."""


def drain(sub: Any, handle: Callable[[bytes], None], limit: int = DRAIN_MAX) -> int:
    """Take what else is queued on the raw subscription ``sub`` directly, without a trip through the executor;
    returns how many messages were taken (at most ``limit``).

    One executor round trip costs far more than handling a message; taking a burst in one go is what
    lets the recorder and the live view keep up at many thousand messages per second.
    """
    for n in range(limit):
        try:
            with sub.handle:
                taken = sub.handle.take_message(sub.msg_type, True)
        except Exception:  # the subscription is being destroyed: the executor takes over
            return n
        if taken is None:
            return n
        handle(taken[0])
    return limit
