"""The MCU's watchdog: a thread that fires when the main loop stops kicking it.

On a real MCU an expired watchdog resets the processor; here it calls ``on_expire(stalled_s)``
once per stall (the MCU centres the rudder and logs it) and counts. Wall-clock seconds. No rclpy.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable


class Watchdog:
    """Call :meth:`kick` at least every ``timeout_s``; otherwise ``on_expire`` runs (from the thread)."""

    def __init__(self, timeout_s: float, on_expire: Callable[[float], None]) -> None:
        if not timeout_s > 0.0:
            raise ValueError(f"watchdog timeout_s = {timeout_s!r}: must be > 0 s")
        self.timeout_s = timeout_s
        self.on_expire = on_expire
        self.expirations = 0
        self._last_kick = time.monotonic()
        self._fired = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="mcu-watchdog", daemon=True)

    def start(self) -> Watchdog:
        self._last_kick = time.monotonic()
        self._thread.start()
        return self

    def kick(self) -> None:
        self._last_kick = time.monotonic()
        self._fired = False

    def _run(self) -> None:
        while not self._stop.wait(self.timeout_s / 4.0):
            stalled = time.monotonic() - self._last_kick
            if stalled > self.timeout_s and not self._fired:
                self._fired = True
                self.expirations += 1
                self.on_expire(stalled)

    def stop(self) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(1.0)
