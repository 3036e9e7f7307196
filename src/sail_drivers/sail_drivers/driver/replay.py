"""Capture files: a time for every line, and paced replay at the capture's own or a given rate.

Captures (``$..`` lines, ``#`` comments, no timestamps of their own) carry time only in some
sentences: RMC (date and time) and GGA (time of day). :func:`capture_times` gives every line a
time, UTC seconds since the epoch: lines with a time keep it, lines between two of them are
spread evenly in between (the instruments talk continuously), lines before the first or after
the last are extrapolated with the typical line interval. GGA times take the date of the
nearest RMC; a capture with no RMC date at all is dated ``fallback_date``; one with no time
at all gets ``1 / default_lines_per_s`` between lines. Times never go backwards.

:class:`Replayer` yields ``(time, line)`` and sleeps so that the lines come out at the capture's
own rate times ``rate`` (0: as fast as possible), or at a fixed ``lines_per_s``. No rclpy.
"""

from __future__ import annotations

import datetime as dt
import itertools
import statistics
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from sail_drivers.errors import NmeaError, SailDriversError
from sail_drivers.nmea import Gga, Rmc, parse, read_capture_lines
from sail_drivers.nmea.framing import RECEIVER_MAX_LEN

DEFAULT_LINES_PER_S = 10.0
MAX_JUMP_S = 3600.0
"""A time mark more than this after the previous one is taken as a glitch and not used for pacing."""


@dataclass(frozen=True, slots=True)
class CaptureLine:
    number: int
    """Line number in the file (1-based)."""
    text: str
    t_s: float
    """UTC seconds since the epoch (see :func:`capture_times`)."""


def _marks(lines: Sequence[str]) -> tuple[list[tuple[int, dt.date | None, dt.time]], dt.date | None]:
    marks: list[tuple[int, dt.date | None, dt.time]] = []
    first_date = None
    for i, text in enumerate(lines):
        if "RMC," not in text[:7] and "GGA," not in text[:7]:
            continue
        try:
            s = parse(text, max_len=RECEIVER_MAX_LEN)
        except NmeaError:
            continue
        if isinstance(s, Rmc) and s.time_utc is not None:
            marks.append((i, s.date, s.time_utc))
            first_date = first_date or s.date
        elif isinstance(s, Gga) and s.time_utc is not None:
            marks.append((i, None, s.time_utc))
    return marks, first_date


def capture_times(lines: Sequence[str], *, fallback_date: dt.date = dt.date(2000, 1, 1),
                  default_lines_per_s: float = DEFAULT_LINES_PER_S) -> list[float]:
    """A time (UTC s since the epoch) for each line (see the module docstring)."""
    n = len(lines)
    if n == 0:
        return []
    marks, first_date = _marks(lines)
    date = first_date or fallback_date
    stamped: list[tuple[int, float]] = []
    for i, d, t in marks:
        if d is not None:
            date = d
        moment = dt.datetime.combine(date, t.replace(tzinfo=None), tzinfo=dt.UTC).timestamp()
        if stamped and moment < stamped[-1][1] - 43200.0:  # a time of day that wrapped past midnight
            moment += 86400.0
        if stamped and not (stamped[-1][1] <= moment <= stamped[-1][1] + MAX_JUMP_S):
            continue  # backwards or a glitch: interpolate over it
        if stamped and stamped[-1][0] == i:
            continue
        stamped.append((i, moment))
    if not stamped:
        t0 = dt.datetime.combine(fallback_date, dt.time(), tzinfo=dt.UTC).timestamp()
        return [t0 + k / default_lines_per_s for k in range(n)]
    gaps = [(t1 - t0) / (i1 - i0) for (i0, t0), (i1, t1) in itertools.pairwise(stamped) if i1 > i0]
    dt_line = statistics.median(gaps) if gaps and statistics.median(gaps) > 0 else 1.0 / default_lines_per_s
    out = [0.0] * n
    first_i, first_t = stamped[0]
    for k in range(first_i + 1):
        out[k] = first_t - (first_i - k) * dt_line
    for (i0, t0), (i1, t1) in itertools.pairwise(stamped):
        for k in range(i0, i1 + 1):
            out[k] = t0 + (t1 - t0) * (k - i0) / (i1 - i0)
    last_i, last_t = stamped[-1]
    for k in range(last_i, n):
        out[k] = last_t + (k - last_i) * dt_line
    return out


def load_capture(path: str | Path, **kw: object) -> list[CaptureLine]:
    """Every sentence line of a capture with its time (:class:`SailDriversError` naming an unreadable file)."""
    numbered = list(read_capture_lines(path))
    if not numbered:
        raise SailDriversError(f"NMEA capture {path}: no sentence lines (only comments or blanks)")
    times = capture_times([t for _, t in numbered], **kw)  # type: ignore[arg-type]
    return [CaptureLine(n, t, s) for (n, t), s in zip(numbered, times, strict=True)]


class Replayer:
    """Paced replay of capture lines (see the module docstring)."""

    def __init__(self, lines: Sequence[CaptureLine], *, rate: float = 1.0, lines_per_s: float = 0.0,
                 loop: bool = False, clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        if rate < 0.0 or lines_per_s < 0.0:
            raise SailDriversError(f"replay rate {rate} and lines_per_s {lines_per_s} must be >= 0")
        self.lines = list(lines)
        self.rate = rate
        self.lines_per_s = lines_per_s
        self.loop = loop
        self.clock = clock
        self.sleep = sleep
        self.sent = 0
        self.passes = 0

    def _offset_s(self, k: int, line: CaptureLine) -> float | None:
        """Wall seconds after the start of a pass at which line ``k`` is due (None: at once)."""
        if self.lines_per_s > 0.0:
            return k / self.lines_per_s
        if self.rate == 0.0:
            return None
        return (line.t_s - self.lines[0].t_s) / self.rate

    def __iter__(self) -> Iterator[CaptureLine]:
        while True:
            start = self.clock()
            for k, line in enumerate(self.lines):
                due = self._offset_s(k, line)
                if due is not None:
                    wait = start + due - self.clock()
                    if wait > 0.0:
                        self.sleep(wait)
                self.sent += 1
                yield line
            self.passes += 1
            if not self.loop:
                return
