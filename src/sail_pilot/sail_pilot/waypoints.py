"""Marks, the mission origin, and the waypoint manager (the validation rule).

Positions are local ENU metres (east, north) around the mission origin; the
origin converts lat/lon with :func:`sail_msgs_py.geo.latlon_to_enu`.

Validation (paper 2): a mark is complete after ``fixes_required`` (default 5)
*consecutive* valid GPS fixes inside its radius. A fix outside resets the count;
an invalid fix (no position) is skipped and neither counts nor resets.
Optionally (``line_crossing``) the mark is also validated when the boat crosses
the line through the mark perpendicular to the leg (leg = previous mark, or the
position where the leg began, to this mark), within ``line_half_length_m`` of it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from sail_msgs_py.geo import Model, latlon_to_enu
from sail_pilot.config import WaypointConfig
from sail_pilot.errors import WaypointError
from sail_pilot.events import WaypointValidated


@dataclass(frozen=True, slots=True)
class Origin:
    """The mission origin: the ENU ``map`` frame's (0, 0), WGS-84 degrees."""

    lat_deg: float
    lon_deg: float
    model: Model = "wgs84"

    def to_enu(self, lat_deg: float, lon_deg: float) -> tuple[float, float]:
        """Latitude/longitude (deg) to local (east_m, north_m)."""
        e, n = latlon_to_enu(lat_deg, lon_deg, self.lat_deg, self.lon_deg, self.model)
        return float(e), float(n)


@dataclass(frozen=True, slots=True)
class Mark:
    """A waypoint in local ENU metres with its validation radius."""

    east_m: float
    north_m: float
    radius_m: float = 25.0
    name: str = ""

    def __post_init__(self) -> None:
        label = self.name or f"({self.east_m}, {self.north_m})"
        if not (math.isfinite(self.east_m) and math.isfinite(self.north_m)):
            raise WaypointError(f"mark {label}: position must be finite, got ({self.east_m}, {self.north_m}) m")
        if not (math.isfinite(self.radius_m) and self.radius_m > 0.0):
            raise WaypointError(f"mark {label}: radius_m = {self.radius_m!r} must be > 0 m")

    @classmethod
    def from_latlon(cls, lat_deg: float, lon_deg: float, origin: Origin, radius_m: float = 25.0,
                    name: str = "") -> Mark:
        """A mark from WGS-84 degrees, placed in the origin's ENU frame."""
        e, n = origin.to_enu(lat_deg, lon_deg)
        return cls(e, n, radius_m, name)

    def distance_m(self, east_m: float, north_m: float) -> float:
        """Distance from a local position to the mark centre, m."""
        return math.hypot(east_m - self.east_m, north_m - self.north_m)


class WaypointManager:
    """An ordered list of marks, the active one, and the validation rule (see the module docstring).

    ``update`` is called once per GPS fix. ``set_marks`` replaces the list at run time.
    """

    def __init__(self, marks: Sequence[Mark], config: WaypointConfig | None = None) -> None:
        self.config = config or WaypointConfig()
        self._marks: list[Mark] = []
        self._index = 0
        self._inside = 0
        self._leg_start: tuple[float, float] | None = None
        self._last_pos: tuple[float, float] | None = None
        self._prev_along_m: float | None = None
        self.validated: list[WaypointValidated] = []
        self.set_marks(marks)

    # -- the list ---------------------------------------------------------------------------------
    def set_marks(self, marks: Sequence[Mark], start_index: int = 0) -> None:
        """Replace the mark list (e.g. a new mission at run time) and make ``start_index`` active.

        The consecutive-fix count restarts, and the new leg starts at the last known position.
        """
        marks = list(marks)
        for i, m in enumerate(marks):
            if not isinstance(m, Mark):
                raise WaypointError(f"marks[{i}] must be a Mark, got {type(m).__name__}")
        if not 0 <= start_index <= len(marks):
            raise WaypointError(f"start_index = {start_index} is outside [0, {len(marks)}]")
        self._marks = marks
        self._index = start_index
        self._inside = 0
        self._prev_along_m = None
        if start_index > 0:
            prev = marks[start_index - 1]
            self._leg_start = (prev.east_m, prev.north_m)
        else:
            self._leg_start = self._last_pos

    @property
    def marks(self) -> tuple[Mark, ...]:
        return tuple(self._marks)

    @property
    def active_index(self) -> int:
        """Index of the active mark (== len(marks) when done)."""
        return self._index

    @property
    def active(self) -> Mark | None:
        """The mark being sailed to, or None when every mark is validated."""
        return self._marks[self._index] if self._index < len(self._marks) else None

    @property
    def done(self) -> bool:
        return self._index >= len(self._marks)

    @property
    def leg_start(self) -> tuple[float, float] | None:
        """Start of the current leg (previous mark, or where the leg began), ENU m; None before any fix."""
        return self._leg_start

    @property
    def inside_count(self) -> int:
        """Consecutive valid fixes inside the active mark's radius so far."""
        return self._inside

    # -- the rule ---------------------------------------------------------------------------------
    def update(self, stamp_s: float, east_m: float, north_m: float, valid: bool = True) -> WaypointValidated | None:
        """Feed one GPS fix (local ENU m). Returns the validation event when this fix completes a mark."""
        if not valid or not (math.isfinite(east_m) and math.isfinite(north_m)):
            return None
        self._last_pos = (east_m, north_m)
        if self._leg_start is None:
            self._leg_start = (east_m, north_m)
        mark = self.active
        if mark is None:
            return None
        if mark.distance_m(east_m, north_m) <= mark.radius_m:
            self._inside += 1
        else:
            self._inside = 0
        if self._inside >= self.config.fixes_required:
            return self._validate(stamp_s, mark, "fixes")
        if self.config.line_crossing and self._crossed_line(mark, east_m, north_m):
            return self._validate(stamp_s, mark, "line")
        return None

    def _crossed_line(self, mark: Mark, east_m: float, north_m: float) -> bool:
        sx, sy = self._leg_start  # type: ignore[misc]
        lx, ly = mark.east_m - sx, mark.north_m - sy
        length = math.hypot(lx, ly)
        if length < 1e-6:
            return False
        ux, uy = lx / length, ly / length
        dx, dy = east_m - mark.east_m, north_m - mark.north_m
        along = dx * ux + dy * uy  # < 0 before the line, >= 0 past it
        across = abs(-dx * uy + dy * ux)
        prev, self._prev_along_m = self._prev_along_m, along
        return prev is not None and prev < 0.0 <= along and across <= self.config.line_half_length_m

    def _validate(self, stamp_s: float, mark: Mark, rule: str) -> WaypointValidated:
        ev = WaypointValidated(stamp_s, self._index, mark.name or f"wp{self._index + 1}", mark.east_m,
                               mark.north_m, rule)
        self.validated.append(ev)
        self._index += 1
        self._inside = 0
        self._prev_along_m = None
        self._leg_start = (mark.east_m, mark.north_m)
        return ev
