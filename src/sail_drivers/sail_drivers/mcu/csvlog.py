"""The MCU's CSV log: one row per pilot log-task record (every 5 s of MCU time by default).

Columns: ``wall_time_s`` (seconds since the epoch when the row was written), then the fields of
:class:`sail_pilot.pilot.PilotStatus` (MCU seconds, ENU metres, radians, m/s). Each batch is
flushed at once, so a killed MCU loses nothing that was logged. No rclpy import.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from sail_drivers.errors import SailDriversError
from sail_pilot.pilot import PilotStatus

COLUMNS = ("wall_time_s", *(f.name for f in dataclasses.fields(PilotStatus)))


class CsvLog:
    """Append :class:`PilotStatus` rows to ``path`` (created, with its folder; an existing file is replaced)."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._f = self.path.open("w", newline="")
        except OSError as err:
            raise SailDriversError(f"MCU log {self.path}: cannot create it ({err.strerror or err})") from err
        self._w = csv.writer(self._f)
        self._w.writerow(COLUMNS)
        self._f.flush()
        self.rows = 0

    def write(self, records: Iterable[PilotStatus]) -> int:
        """Write and flush ``records``; return how many."""
        n = 0
        now = time.time()
        for r in records:
            self._w.writerow([f"{now:.3f}", *(_fmt(v) for v in dataclasses.astuple(r))])
            n += 1
        if n:
            self._f.flush()
            self.rows += n
        return n

    def close(self) -> None:
        self._f.close()


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.6g}"
    return str(v)
