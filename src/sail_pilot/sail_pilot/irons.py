"""Getting out of irons: the shared layer that makes the boat reach the heading its strategy asks for.

A sailboat that has lost its way near the wind cannot steer: the rudder needs
flow, and a sheeted sail gives weather helm that pins the bow some 20-35 deg
off the wind (measured on the First Class 8 model: from rest at 35 deg TWA, full
bear-away rudder and any drawing trim, it rounds up to 22 deg and stays there;
with the sheet eased right out it falls off to 85-90 deg in under a minute).
The same trap catches a tack that runs out of way before the bow is through the
wind (it swings back and forth on the old tack), or one that gets through but
stalls before the sail fills on the new one.

**Detection** (guidance-agnostic: only the wanted and the actual heading): the
boat is in irons when, closer to the wind than ``max_twa`` and either closer to
the wind than the heading it wants or wanting the other tack, its heading error
has not shrunk by ``progress`` for ``stuck_time_s``. A slow but steady tack (a
small robot in light air may need two minutes) keeps making progress and is
left alone; a jump of the wanted heading restarts the clock.

**Recovery**, on the side the boat is on (never through the wind):

1. ``fall off``: steer for ``fall_off_twa`` with the sheet eased right out,
   until within ``fall_off_tol`` of it (or after ``fall_off_max_s``);
2. ``build``: sail at ``build_twa`` with the normal trim for ``build_time_s``,
   to get the way on that the next tack or the beat needs;

then the strategy's heading again (a tack it still wants is now tried with
way on). The strategy's course selection is untouched: only the steering and
the sheet are overridden while recovering.

Angles rad (``twa = wrap_pi(wind_from - yaw)``, + = wind over port), times s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sail_msgs_py.frames import wrap_pi
from sail_pilot.config import IronsConfig


@dataclass(frozen=True, slots=True)
class IronsCommand:
    """What the recovery wants now: a heading (ENU yaw, rad), a sheet (rad, None = normal trim), a phase."""

    desired_yaw_enu_rad: float
    sheet_rad: float | None
    phase: str
    """``"fall off"`` or ``"build"``."""
    reason: str = ""


def _side(twa_rad: float, default: float) -> float:
    return 1.0 if twa_rad > 1e-9 else -1.0 if twa_rad < -1e-9 else default


class IronsRecovery:
    """See the module docstring. ``update`` once per rudder task run; ``reset`` while something else steers."""

    def __init__(self, config: IronsConfig | None = None, eased_sheet_rad: float = math.pi / 2) -> None:
        self.config = config or IronsConfig()
        self.eased_sheet_rad = eased_sheet_rad
        self.recoveries = 0
        """How many recoveries were started (for logs and tests)."""
        self.reset()

    def reset(self) -> None:
        """Forget the progress history and any recovery in progress."""
        self.phase: str | None = None
        self.side = 1.0
        self.phase_start_s = 0.0
        self._best_err_rad: float | None = None
        self._best_s = 0.0
        self._wanted_rad: float | None = None

    @property
    def active(self) -> bool:
        return self.phase is not None

    def trouble(self, twa_rad: float, desired_twa_rad: float) -> bool:
        """Whether this pair of wind angles is the kind of heading error irons cause: near the wind and
        either wanting to bear away on this tack or wanting the other tack."""
        c = self.config
        if abs(twa_rad) >= c.max_twa_rad:
            return False
        other_tack = twa_rad * desired_twa_rad < 0.0 and abs(twa_rad) + abs(desired_twa_rad) <= math.pi
        return other_tack or abs(desired_twa_rad) - abs(twa_rad) > c.error_tol_rad

    def update(self, now_s: float, yaw_enu_rad: float, desired_yaw_enu_rad: float,
               wind_from_enu_rad: float) -> IronsCommand | None:
        """The recovery command for now, or None when guidance should steer (see the module docstring)."""
        c = self.config
        if not c.enabled:
            return None
        twa = wrap_pi(wind_from_enu_rad - yaw_enu_rad)
        if self.phase is not None:
            return self._recover(now_s, twa, wind_from_enu_rad)
        desired_twa = wrap_pi(wind_from_enu_rad - desired_yaw_enu_rad)
        err = abs(wrap_pi(desired_yaw_enu_rad - yaw_enu_rad))
        jumped = self._wanted_rad is None or abs(wrap_pi(desired_yaw_enu_rad - self._wanted_rad)) > c.progress_rad
        if jumped:
            self._wanted_rad = desired_yaw_enu_rad
        if err < c.error_tol_rad or not self.trouble(twa, desired_twa):
            self._best_err_rad = None
            return None
        if jumped or self._best_err_rad is None or err < self._best_err_rad - c.progress_rad:
            self._best_err_rad, self._best_s = err, now_s
            return None
        if now_s - self._best_s < c.stuck_time_s:
            return None
        self.recoveries += 1
        self.side = _side(twa, _side(desired_twa, 1.0))
        self.phase, self.phase_start_s = "fall off", now_s
        return self._command(wind_from_enu_rad, f"in irons: no progress for {now_s - self._best_s:.0f} s")

    def _recover(self, now_s: float, twa_rad: float, wind_from_enu_rad: float) -> IronsCommand | None:
        c = self.config
        elapsed = now_s - self.phase_start_s
        if self.phase == "fall off" and (abs(twa_rad) >= c.fall_off_twa_rad - c.fall_off_tol_rad
                                         or elapsed >= c.fall_off_max_s):
            self.phase, self.phase_start_s = "build", now_s
            return self._command(wind_from_enu_rad, "fallen off")
        if self.phase == "build" and elapsed >= c.build_time_s:
            self.reset()
            return None
        return self._command(wind_from_enu_rad)

    def _command(self, wind_from_enu_rad: float, reason: str = "") -> IronsCommand:
        c = self.config
        if self.phase == "fall off":
            twa, sheet = c.fall_off_twa_rad, self.eased_sheet_rad
        else:
            twa, sheet = c.build_twa_rad, None
        return IronsCommand(wrap_pi(wind_from_enu_rad - self.side * twa), sheet, self.phase or "", reason)
