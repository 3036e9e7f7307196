"""Run outputs streamed to disk: ``trajectory.csv``, ``events.csv``, ``pilot_log.csv`` (the pilot's own
log task, paper 2's data logging) and the byte-stable ``summary.json``.

Rows are formatted with fixed precision, so that the same seed and mission give the same bytes,
and written through a buffered file (memory stays flat however long the run). No rclpy import.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TextIO

TRAJECTORY_COLUMNS: tuple[tuple[str, str], ...] = (
    ("t_s", "{:.2f}"),
    ("east_m", "{:.3f}"),
    ("north_m", "{:.3f}"),
    ("yaw_enu_rad", "{:.5f}"),
    ("u_water_mps", "{:.4f}"),
    ("v_water_mps", "{:.4f}"),
    ("sog_mps", "{:.4f}"),
    ("cog_enu_rad", "{:.5f}"),
    ("yaw_rate_radps", "{:.5f}"),
    ("roll_rad", "{:.5f}"),
    ("rudder_rad", "{:.5f}"),
    ("sheet_rad", "{:.5f}"),
    ("tws_mps", "{:.3f}"),
    ("twa_rad", "{:.5f}"),
    ("desired_yaw_enu_rad", "{:.5f}"),
    ("mode", "{}"),
    ("wp_index", "{:d}"),
    ("dist_to_wp_m", "{:.2f}"),
    ("vmg_mps", "{:.4f}"),
)
"""Columns of ``trajectory.csv`` (map frame ENU, SI; ``twa_rad`` is where the true wind comes from,
counter-clockwise from the bow; ``vmg_mps`` is the velocity over ground made good towards the active mark)."""

EVENT_COLUMNS = ("stamp_s", "kind", "detail")


def _fmt(fmt: str, v: Any) -> str:
    if isinstance(v, float) and not math.isfinite(v):
        return "nan"
    return fmt.format(v)


class TrajectoryWriter:
    """Streams trajectory rows (mappings with the :data:`TRAJECTORY_COLUMNS` keys) to a CSV file."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self._f: TextIO = self.path.open("w", newline="", buffering=1 << 16)
        self._names = [c for c, _ in TRAJECTORY_COLUMNS]
        self._fmts = [f for _, f in TRAJECTORY_COLUMNS]
        self._line = ",".join(self._fmts) + "\n"
        self._f.write(",".join(self._names) + "\n")
        self.rows = 0

    def write(self, row: Mapping[str, Any]) -> None:
        """One row. Python already formats a NaN as ``nan``, so a row is one ``str.format``; one with an
        infinity (``nan`` here, as :func:`_fmt` writes it) or a value its format rejects goes field by field."""
        try:
            line = self._line.format(*[row[n] for n in self._names])
            whole = "inf" not in line
        except (TypeError, ValueError):
            whole = False
        if not whole:
            line = ",".join(_fmt(f, row[n]) for n, f in zip(self._names, self._fmts, strict=True)) + "\n"
        self._f.write(line)
        self.rows += 1

    def close(self) -> None:
        self._f.close()


class EventWriter:
    """Streams events (``stamp_s``, ``kind``, ``detail``) to a CSV file and counts them by kind."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self._f: TextIO = self.path.open("w", newline="", buffering=1 << 14)
        self._f.write(",".join(EVENT_COLUMNS) + "\n")
        self.counts: dict[str, int] = {}

    def write(self, stamp_s: float, kind: str, detail: str = "") -> None:
        detail = detail.replace(",", ";").replace("\n", " ")
        self._f.write(f"{stamp_s:.2f},{kind},{detail}\n")
        self.counts[kind] = self.counts.get(kind, 0) + 1

    def close(self) -> None:
        self._f.close()


class RecordWriter:
    """Streams flat records (mappings of str/int/float/bool) to a CSV file; the first record's keys are
    the columns. Floats get 7 significant digits (byte-stable)."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self._f: TextIO = self.path.open("w", newline="", buffering=1 << 16)
        self._cols: list[str] | None = None
        self.rows = 0

    @staticmethod
    def _cell(v: Any) -> str:
        if isinstance(v, bool):
            return "1" if v else "0"
        if isinstance(v, float):
            return "nan" if not math.isfinite(v) else f"{v:.7g}"
        return str(v).replace(",", ";")

    def write(self, record: Mapping[str, Any]) -> None:
        if self._cols is None:
            self._cols = list(record)
            self._f.write(",".join(self._cols) + "\n")
        self._f.write(",".join(self._cell(record[c]) for c in self._cols) + "\n")
        self.rows += 1

    def close(self) -> None:
        self._f.close()


def _stable(v: Any, digits: int) -> Any:
    if isinstance(v, float):
        if not math.isfinite(v):
            return None
        r = round(v, digits)
        return 0.0 if r == 0.0 else r
    if isinstance(v, Mapping):
        return {str(k): _stable(x, digits) for k, x in v.items()}
    if isinstance(v, Sequence) and not isinstance(v, str):
        return [_stable(x, digits) for x in v]
    return v


def write_summary(path: Path, summary: Mapping[str, Any], digits: int = 3) -> None:
    """Write ``summary`` as sorted, indented JSON with floats rounded to ``digits`` (byte-stable)."""
    text = json.dumps(_stable(summary, digits), indent=2, sort_keys=True, allow_nan=False)
    Path(path).write_text(text + "\n")
