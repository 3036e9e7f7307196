"""Stopping a node between two callbacks: SIGINT and SIGTERM set a flag that the spin loop reads.

rclpy's own handlers shut the context down, and Python raises ``KeyboardInterrupt``, wherever the
signal lands: inside a callback that publishes, rclpy's executor then logs ``[FATAL] Exception in
'timers' callback`` and a traceback for what is a normal stop (seen in 6 of 34 graph runs' logs).
:class:`StopSignals` only records the signal. The node's spin loop
(:func:`sail_msgs_py.rosutil.spin_forever`) returns once the callback in progress has finished, and
the node closes with its context still valid. A second signal while the first is pending raises
``KeyboardInterrupt``, so that a node stuck in a callback still stops (the launcher sends SIGINT,
then SIGTERM, then SIGKILL).

No rclpy import: handlers are plain :mod:`signal` handlers, installed from the main thread only.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType
from typing import Any

SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""The signals that stop a node."""


class StopSignals:
    """A context manager that turns :data:`SIGNALS` into a stop request (:attr:`requested`)."""

    def __init__(self) -> None:
        self.received: int | None = None
        """The first stop signal received (its number), None until then."""
        self._previous: dict[int, Any] = {}

    @property
    def requested(self) -> bool:
        return self.received is not None

    def __enter__(self) -> StopSignals:
        if threading.current_thread() is threading.main_thread():
            for sig in SIGNALS:
                self._previous[sig] = signal.signal(sig, self._on_signal)
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        if self.received is not None:
            raise KeyboardInterrupt  # a second signal: the node did not get back to its loop
        self.received = signum
