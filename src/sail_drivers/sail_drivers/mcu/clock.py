"""The virtual MCU's clock: wall time scaled by ``time_scale`` (a physical MCU always runs at 1.0).

``now_s()`` is MCU seconds since the start: ``(wall - wall_at_start) * time_scale``. A simulation
that runs 10x faster than real time is matched by ``time_scale = 10``: each pilot period of 1 MCU
second then lasts 0.1 s of wall time. No rclpy import.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable

from sail_drivers.errors import SailDriversError

MAX_TIME_SCALE = 1000.0


class McuClock:
    """Scaled monotonic time (see the module docstring)."""

    def __init__(self, time_scale: float = 1.0, *, wall: Callable[[], float] = time.monotonic) -> None:
        if not (isinstance(time_scale, int | float) and math.isfinite(time_scale)
                and 0.0 < time_scale <= MAX_TIME_SCALE):
            raise SailDriversError(f"time scale {time_scale!r}: must be in (0, {MAX_TIME_SCALE:g}]")
        self.time_scale = float(time_scale)
        self.wall = wall
        self.wall0_s = wall()

    def now_s(self) -> float:
        """MCU seconds since the start."""
        return (self.wall() - self.wall0_s) * self.time_scale

    def wall_for(self, mcu_s: float) -> float:
        """Wall seconds that ``mcu_s`` MCU seconds take."""
        return mcu_s / self.time_scale

    def sleep_until(self, mcu_s: float, stop: threading.Event | None = None) -> None:
        """Sleep until MCU time ``mcu_s`` (at once if it has passed; early if ``stop`` is set)."""
        wait = self.wall_for(mcu_s - self.now_s())
        if wait > 0.0:
            if stop is not None:
                stop.wait(wait)
            else:
                time.sleep(wait)
