"""Sail controller: the sheet limit (rad, in [0, pi/2]) from the polar's best trim, or a fallback law.

With a polar that has sheet data (``polar.json``), the sheet is the polar's
best trim interpolated at (TWS, |TWA|) (paper 1: "a comparison between the wind
conditions and the sailboat's orientation with the data from the VPP").
Without one, or where the VPP did not converge, the fallback law on the
apparent wind angle is used (ease the sheet as the wind goes aft)::

    sheet = clip(gain * (|awa| - awa_offset), min_sheet, max_sheet)

with gain 0.5 by default: the classic "boom at half the apparent wind angle".

Bear-away assist: while the boat is closer than ``bear_away_max_twa_rad`` (40 deg)
to the wind and must bear away by
more than ``bear_away_ease_rad`` (``|desired twa| - |twa|``), the sheet is
eased right out (source ``"bear away"``). A sail sheeted in near head to wind
gives weather helm that the rudder cannot beat at low speed; easing it is how
a sailor gets out of irons or bears away hard. It is off through a tack: the
sail's drive is what carries the boat round and fills the sail on the new tack
(on the First Class 8 model, easing through the tack makes it 12 s slower and
drops the speed to 0.4 m/s instead of 1.0 m/s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sail_msgs_py.fastinit import fast_frozen_init
from sail_pilot.config import SailControllerConfig
from sail_pilot.modes import SheetSource
from sail_pilot.polar import Polar


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class SheetCommand:
    """A sheet limit (rad) and where it came from."""

    sheet_rad: float
    source: SheetSource


class SailController:
    """See the module docstring."""

    def __init__(self, config: SailControllerConfig | None = None, polar: Polar | None = None) -> None:
        self.config = config or SailControllerConfig()
        self.polar = polar

    def _clip(self, x: float) -> float:
        c = self.config
        return min(max(x, c.min_sheet_rad), c.max_sheet_rad)

    def fallback_rad(self, awa_rad: float) -> float:
        """The fallback law on the apparent wind angle (rad, sign ignored)."""
        c = self.config
        return self._clip(c.fallback_gain * (abs(awa_rad) - c.fallback_awa_offset_rad))

    def command(self, tws_mps: float | None, twa_rad: float | None, awa_rad: float,
                desired_twa_rad: float | None = None, *, assist: bool = True) -> SheetCommand:
        """The sheet for the wind now: TWS m/s and TWA rad (true, may be None) and AWA rad (apparent);
        ``desired_twa_rad`` is the wind angle of the desired heading (for the bear-away assist);
        ``assist=False`` turns the assist off (the pilot does so through a tack)."""
        c = self.config
        if assist and c.bear_away_ease_rad is not None and desired_twa_rad is not None and twa_rad is not None \
                and abs(twa_rad) < c.bear_away_max_twa_rad \
                and abs(desired_twa_rad) - abs(twa_rad) > c.bear_away_ease_rad:
            return SheetCommand(c.max_sheet_rad, SheetSource.BEAR_AWAY)
        if c.use_polar and self.polar is not None and self.polar.has_sheet and tws_mps is not None \
                and twa_rad is not None:
            s = self.polar.sheet_rad(tws_mps, twa_rad)
            if math.isfinite(s):
                return SheetCommand(self._clip(s), SheetSource.POLAR)
        return SheetCommand(self.fallback_rad(awa_rad), SheetSource.FALLBACK)
