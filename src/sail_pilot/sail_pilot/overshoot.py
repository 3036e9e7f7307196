"""A fresh course selection once the boat has sailed past the active mark without validating it.

A strategy that holds its course between course tasks (SeaLeon, paper 2: every 60 s) steers for
where the mark bore at the last selection. Set by the current, leeway and a gust shift, a course
picked 100-150 m out passes the mark 30-40 m off, outside its 25 m circle, and is then held for the
rest of the period: the boat sails a course period past the mark, turns back on the next selection,
misses again and rounds the mark in circles (seen on the default course with ``sealeon``).

:class:`OvershootWatch` sees it from the GPS fixes and asks the guidance stage for a fresh course
selection (reason ``passed the mark``, the host restarts its course period):

- **homing**: at every fix within ``homing_radii`` mark radii of the active mark (the last 75 m
  are sailed on a course no older than a fix, as a helmsman steers for a buoy);
- **passed**: once the boat has come within ``range_radii`` radii, closer by at least
  ``margin_radii`` radii than where it was at the last course selection (it really approached),
  and the distance has grown ``margin_radii`` radii past its closest approach.
Away from the marks the strategies are untouched (SeaLeon still overstands its laylines by up to a
course period, the weakness paper 2 describes). Distances in metres. No rclpy import.
"""

from __future__ import annotations

import math

from sail_pilot.config import OvershootConfig


class OvershootWatch:
    """See the module docstring: :meth:`update` once per fix (not while holding in the circle), :meth:`reset`
    at every course selection and new leg."""

    def __init__(self, config: OvershootConfig | None = None) -> None:
        self.config = config or OvershootConfig()
        self.reset()

    def reset(self) -> None:
        """A new course was selected (or a new leg began): watch the next approach."""
        self._start_m = math.nan
        self._closest_m = math.inf

    def update(self, distance_m: float, radius_m: float) -> bool:
        """Whether the boat, ``distance_m`` from the active mark of radius ``radius_m``, has just passed it."""
        c = self.config
        if not c.enabled or not math.isfinite(distance_m):
            return False
        if distance_m <= c.homing_radii * radius_m:
            return True
        if math.isnan(self._start_m):
            self._start_m = distance_m
        self._closest_m = min(self._closest_m, distance_m)
        margin = c.margin_radii * radius_m
        approached = self._closest_m <= min(c.range_radii * radius_m, self._start_m - margin)
        return approached and distance_m >= self._closest_m + margin
