"""Raw subscriptions that no executor wakes up for: taken in bursts, on a timer, by the node that owns them.

A node that forwards or stores every message of many topics (the live view)
pays more for the executor's trip per message than for the message itself:
each arrival is an event, a ``spin_once`` round and a Python callback. A
:class:`RawInbox` holds its subscriptions on a second, private rclpy node
that is never added to an executor. DDS keeps what arrives in each
subscription's history (its ``depth``, KEEP_LAST); :meth:`RawInbox.poll`,
called from a timer of the host node, takes everything queued on every
subscription, in topic order, and hands each message's CDR bytes to the
topic's handler. The cost is then one Python call per message and one timer
event per poll, whatever the message rate.

What a subscription cannot hold between two polls is lost (KEEP_LAST keeps
the newest): size ``depth`` for the highest rate times the poll period, with
room for a stall. The live view may drop, so it uses this; the bag recorder
must not, and keeps one callback per arrival.

No executor, no guard condition: everything runs on the host's executor
thread, inside :meth:`poll`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sail_bringup.bag.discovery import drain

Handler = Callable[[bytes], None]
INBOX_SUFFIX = "_inbox"
"""An inbox node is named after its host plus this (``foxglove_node_inbox``); it has no parameters."""


@dataclass
class _Entry:
    sub: Any
    handle: Handler
    taken: int = 0


class RawInbox:
    """See the module docstring. ``context`` is the host node's rclpy context."""

    def __init__(self, name: str, context: Any = None) -> None:
        from rclpy.node import Node

        # a node-local __node remap: the launcher's global one (-r __node:=<host>) would rename it to its host
        self.node = Node(name, context=context, cli_args=["--ros-args", "-r", f"__node:={name}"],
                         start_parameter_services=False, enable_rosout=False)
        self._entries: dict[str, _Entry] = {}

    def open(self, topic: str, msg_type: type, qos: Any, handle: Handler) -> None:
        """Subscribe (raw) to ``topic`` with ``qos``; each message taken goes to ``handle`` (CDR bytes)."""
        if topic in self._entries:
            return
        sub = self.node.create_subscription(msg_type, topic, _never_called, qos, raw=True)
        self._entries[topic] = _Entry(sub, handle)

    def close(self, topic: str) -> None:
        entry = self._entries.pop(topic, None)
        if entry is not None:
            self.node.destroy_subscription(entry.sub)

    def __contains__(self, topic: str) -> bool:
        return topic in self._entries

    @property
    def topics(self) -> list[str]:
        return list(self._entries)

    def taken(self, topic: str) -> int:
        """Messages taken from ``topic`` so far."""
        entry = self._entries.get(topic)
        return 0 if entry is None else entry.taken

    def poll(self, limit: int = 10_000) -> int:
        """Take what is queued on every subscription (at most ``limit`` per topic); returns how many."""
        n = 0
        for entry in list(self._entries.values()):
            k = drain(entry.sub, entry.handle, limit)
            entry.taken += k
            n += k
        return n

    def destroy(self) -> None:
        for topic in list(self._entries):
            self.close(topic)
        self.node.destroy_node()


def _never_called(data: bytes) -> None:  # the inbox's node is never spun
    raise AssertionError("a RawInbox subscription callback ran: its node was added to an executor")
