"""Pilot events: small timestamped records the host writes to events.csv or /pilot/status.

Each event has ``stamp_s`` (the host clock, s), a ``kind`` and :meth:`PilotEvent.as_row`
for a flat CSV row ``{"stamp_s", "kind", "detail"}``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any, ClassVar


@dataclass(frozen=True, slots=True)
class PilotEvent:
    """Base of all pilot events."""

    stamp_s: float
    kind: ClassVar[str] = "event"

    def detail(self) -> str:
        """A short human-readable description (no commas, so it sits in one CSV cell)."""
        parts = []
        for k, v in asdict(self).items():
            if k == "stamp_s":
                continue
            if isinstance(v, float):
                v = f"{math.degrees(v):.1f}deg" if k.endswith("_rad") else f"{v:.3f}"
            parts.append(f"{k}={v}")
        return " ".join(parts)

    def as_row(self) -> dict[str, Any]:
        """``{"stamp_s": float, "kind": str, "detail": str}``."""
        return {"stamp_s": self.stamp_s, "kind": self.kind, "detail": self.detail()}


@dataclass(frozen=True, slots=True)
class WaypointValidated(PilotEvent):
    """A mark was validated; ``rule`` is ``"fixes"`` (N fixes inside) or ``"line"`` (line crossed)."""

    index: int
    name: str
    east_m: float
    north_m: float
    rule: str
    kind: ClassVar[str] = "waypoint"


@dataclass(frozen=True, slots=True)
class ManeuverStarted(PilotEvent):
    """Guidance commanded a tack or a jibe (a turn of the bow, resp. stern, through the wind)."""

    maneuver: str
    from_yaw_enu_rad: float
    to_yaw_enu_rad: float
    kind: ClassVar[str] = "maneuver"

    def as_row(self) -> dict[str, Any]:
        """The CSV kind is the maneuver itself: ``"tack"`` or ``"jibe"``."""
        return {"stamp_s": self.stamp_s, "kind": self.maneuver, "detail": self.detail()}


@dataclass(frozen=True, slots=True)
class ModeChanged(PilotEvent):
    """The guidance mode changed (``upwind``, ``direct``, ``downwind``, ``tacking``, ``done``, ...)."""

    old_mode: str
    new_mode: str
    reason: str = ""
    kind: ClassVar[str] = "mode"


@dataclass(frozen=True, slots=True)
class WatchdogOverrun(PilotEvent):
    """A task ran late by more than its period, or reported a run longer than its budget."""

    task: str
    reason: str
    late_s: float
    duration_s: float
    budget_s: float
    missed_runs: int = 0
    kind: ClassVar[str] = "watchdog"


@dataclass(frozen=True, slots=True)
class MissionComplete(PilotEvent):
    """The last mark was validated."""

    marks: int
    kind: ClassVar[str] = "done"
