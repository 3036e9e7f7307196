"""Holding inside the active mark's circle until the waypoint rule validates it.

Paper 2's rule wants N consecutive GPS fixes inside the radius (5 fixes 10 s
apart: some 40-50 s), longer than a boat takes to sail through a 25 m circle,
so the pilot stops and hovers there:

- **entry**: once the dead-reckoned position is within ``entry_fraction`` of the
  radius. A boat arriving off the wind (``|twa| > 90 deg``) also waits until it
  is ``offwind_pass_fraction`` of the radius *downwind* of the mark, because
  rounding up from a run carries a keelboat some 15-20 m back upwind before it
  stops (measured on the First Class 8 model);
- **stop** (mode ``holding``): inside ``core_fraction`` of the radius, luff at
  ``hold_twa_rad`` (10 deg: nearly head to wind, on the side the boat arrived on,
  so that the bow does not swing through the wind) with the sheet eased right out;
- **creep back**: between the core and ``exit_fraction`` of the radius (a boat
  in irons drifts backwards), steer for the centre, or close-hauled at
  ``creep_twa_rad`` on the holding side when the centre is closer to the wind
  than that, with the normal trim, depowered above ``creep_speed_mps``
  (sheet eased forward of the beam, sheeted in abaft it);
- **exit**: beyond ``exit_fraction`` of the radius, guidance takes over again.

Positions ENU metres; angles rad (``twa = wrap_pi(wind_from - yaw)``); speeds m/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sail_msgs_py.frames import wrap_pi
from sail_pilot.config import HoldConfig
from sail_pilot.waypoints import Mark


@dataclass(frozen=True, slots=True)
class HoldCommand:
    """What holding wants now: a heading (ENU yaw, rad), a sheet (rad, None = the normal trim), why."""

    desired_yaw_enu_rad: float
    sheet_rad: float | None
    phase: str
    """``"stop"`` or ``"creep"``."""


class MarkHolder:
    """See the module docstring. ``update`` once per rudder task run."""

    def __init__(self, config: HoldConfig | None = None, eased_sheet_rad: float = math.pi / 2,
                 tight_sheet_rad: float = 0.0) -> None:
        self.config = config or HoldConfig()
        self.eased_sheet_rad = eased_sheet_rad
        self.tight_sheet_rad = tight_sheet_rad
        self.active = False
        self.side = 1.0

    def reset(self) -> None:
        self.active = False

    def entry(self, mark: Mark, east_m: float, north_m: float, wind_from_enu_rad: float, yaw_enu_rad: float) -> bool:
        """Whether a boat here (not yet holding) should start holding."""
        c = self.config
        if mark.distance_m(east_m, north_m) > c.entry_fraction * mark.radius_m:
            return False
        if abs(wrap_pi(wind_from_enu_rad - yaw_enu_rad)) <= math.pi / 2:
            return True
        to_e, to_n = -math.cos(wind_from_enu_rad), -math.sin(wind_from_enu_rad)  # where the wind goes
        downwind_m = (east_m - mark.east_m) * to_e + (north_m - mark.north_m) * to_n
        return downwind_m >= c.offwind_pass_fraction * mark.radius_m

    def update(self, mark: Mark | None, east_m: float, north_m: float, wind_from_enu_rad: float,
               yaw_enu_rad: float, sog_mps: float) -> HoldCommand | None:
        """The hold command for now, or None when not holding (entry and exit as in the module docstring)."""
        c = self.config
        if not c.enabled or mark is None:
            self.active = False
            return None
        d = mark.distance_m(east_m, north_m)
        twa = wrap_pi(wind_from_enu_rad - yaw_enu_rad)
        if self.active:
            self.active = d <= c.exit_fraction * mark.radius_m
        else:
            self.active = self.entry(mark, east_m, north_m, wind_from_enu_rad, yaw_enu_rad)
            self.side = 1.0 if twa >= 0.0 else -1.0  # the side it arrived on: holding never tacks
        if not self.active:
            return None
        if d <= c.core_fraction * mark.radius_m:
            return HoldCommand(wrap_pi(wind_from_enu_rad - self.side * c.hold_twa_rad), self.eased_sheet_rad, "stop")
        bearing = math.atan2(mark.north_m - north_m, mark.east_m - east_m)
        twa_b = wrap_pi(wind_from_enu_rad - bearing)
        if abs(twa_b) >= c.creep_twa_rad:  # the centre is sailable: straight at it
            twa_h = twa_b
        else:  # in the no-go zone: close-hauled on the side it holds on
            twa_h = self.side * c.creep_twa_rad
        sheet = None
        if sog_mps > c.creep_speed_mps:
            sheet = self.eased_sheet_rad if abs(twa) < math.pi / 2 else self.tight_sheet_rad
        return HoldCommand(wrap_pi(wind_from_enu_rad - twa_h), sheet, "creep")
