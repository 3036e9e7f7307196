"""The player's clock: where in the bag playback is, and when each message is due on the wall clock.

Bag time is the recorded receive stamp (ns since the epoch). With ``rate`` r,
a message recorded ``dt`` after the first played one is due ``dt / r`` after
playback started (monotonic wall clock, s). ``start_offset_s`` skips the first
seconds of the bag. Pure arithmetic, no rclpy, no sleeping.
"""

from __future__ import annotations

from dataclasses import dataclass

from sail_bringup.bag.errors import BagOptionError

MAX_RATE = 1000.0


@dataclass
class Pacer:
    """Maps bag stamps to wall-clock deadlines for one pass through the bag.

    ``bag_start_ns``: stamp at which this pass starts (the bag's start plus the offset).
    ``wall_start_s``: monotonic time at which that stamp is played. ``rate``: speed factor (> 0).
    """

    bag_start_ns: int
    wall_start_s: float
    rate: float = 1.0

    def __post_init__(self) -> None:
        check_rate(self.rate)

    def due_s(self, t_ns: int) -> float:
        """Monotonic wall time (s) at which the message stamped ``t_ns`` is due."""
        return self.wall_start_s + (t_ns - self.bag_start_ns) * 1e-9 / self.rate

    def bag_time_ns(self, wall_s: float) -> int:
        """Bag stamp (ns) that playback has reached at monotonic wall time ``wall_s`` (for /clock)."""
        return self.bag_start_ns + round((wall_s - self.wall_start_s) * self.rate * 1e9)


def check_rate(rate: float) -> float:
    if not 0.0 < rate <= MAX_RATE:
        raise BagOptionError(f"--rate {rate} is outside (0, {MAX_RATE:g}]")
    return rate


def offset_start_ns(bag_start_ns: int, bag_end_ns: int, start_offset_s: float) -> int:
    """The first stamp to play: the bag start plus ``start_offset_s`` (which must lie in the bag)."""
    if start_offset_s < 0.0:
        raise BagOptionError(f"--start-offset {start_offset_s} s is negative; it must be >= 0")
    duration_s = (bag_end_ns - bag_start_ns) * 1e-9
    if start_offset_s > duration_s:
        raise BagOptionError(f"--start-offset {start_offset_s} s is past the end of the bag ({duration_s:.3f} s long)")
    return bag_start_ns + round(start_offset_s * 1e9)
