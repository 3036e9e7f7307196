"""When to reef: the polar's reef factor per cell, turned into a reef command with hysteresis and a dwell.

Pure Python (no rclpy). Speeds in m/s, angles in rad, times in s, reef as a
fraction of full hoist (1 = full sail). The VPP (``sailbot vpp``) writes the
fastest reef factor of each (TWS, TWA) cell in ``polar.json`` (``vpp.reef``,
:attr:`sail_pilot.polar.Polar.reef`). Reefing takes the crew time and a gust is
not a breeze, so :class:`ReefDecider` does not follow the polar's value at the
wind of the moment: with ``reef(tws)`` the polar's factor at the current true
wind angle (it does not grow with the wind),

- it reefs deeper only when the polar asks for it even ``margin`` below the wind
  now (``reef(tws - margin) < current``), to that value;
- it shakes a reef out only when the polar asks for more sail even ``margin``
  above the wind now (``reef(tws + margin) > current``), to that value;
- and it never changes twice within ``min_dwell_s``.

Between the two it holds (a dead band of twice the margin). The sail stage
(:class:`sail_pilot.stages.SailStage`) calls :meth:`ReefDecider.update` once per
sail request; its host sends the result on: ``sail_controller_node`` publishes
``/cmd/reef`` (std_msgs/Float32) when it changes, the in-process engine calls
``Simulator.request_reef``, the virtual MCU keeps it (the HIL wire carries the
rudder and the sheet only). The simulated boat reaches it as a ramp.
"""

from __future__ import annotations

import math

from sail_pilot.polar import Polar

FULL_HOIST = 1.0
"""The reef factor of full sail (``/cmd/reef`` = 1)."""


class ReefDecider:
    """Reef command with a wind-speed dead band and a minimum dwell (see the module docstring)."""

    def __init__(self, polar: Polar, margin_mps: float = 1.0, min_dwell_s: float = 30.0,
                 initial: float = FULL_HOIST) -> None:
        if polar.reef is None:
            raise ValueError(f"{polar.source}: the polar has no reef grid (vpp.reef)")
        if not (math.isfinite(margin_mps) and 0.0 <= margin_mps <= 10.0):
            raise ValueError(f"margin_mps {margin_mps!r}: allowed [0, 10] m/s")
        if not min_dwell_s >= 0.0:
            raise ValueError(f"min_dwell_s {min_dwell_s!r}: allowed >= 0 s")
        if not 0.0 < initial <= 1.0:
            raise ValueError(f"initial {initial!r}: allowed a fraction of full hoist in (0, 1]")
        self.polar = polar
        self.margin_mps = margin_mps
        self.min_dwell_s = min_dwell_s
        self.current = float(initial)
        self._changed_s = -math.inf

    def polar_reef(self, tws_mps: float, twa_rad: float) -> float:
        """The polar's reef factor at (TWS, TWA), full hoist where the polar has none (unconverged cells)."""
        r = self.polar.reef_fraction(max(tws_mps, 0.0), twa_rad)
        return FULL_HOIST if not math.isfinite(r) else min(max(r, 0.0), FULL_HOIST)

    def update(self, t_s: float, tws_mps: float, twa_rad: float) -> float:
        """The reef factor to command now, for the true wind speed and angle (either tack)."""
        if t_s - self._changed_s < self.min_dwell_s or not (math.isfinite(tws_mps) and math.isfinite(twa_rad)):
            return self.current
        deeper = self.polar_reef(tws_mps - self.margin_mps, twa_rad)
        lighter = self.polar_reef(tws_mps + self.margin_mps, twa_rad)
        want = self.current
        if deeper < self.current - 1e-6:
            want = deeper
        elif lighter > self.current + 1e-6:
            want = lighter
        if want != self.current:
            self.current = round(want, 4)
            self._changed_s = t_s
        return self.current

    def force(self, t_s: float, reef: float) -> float:
        """Command ``reef`` now whatever the dwell (e.g. full hoist before a spinnaker goes up)."""
        if abs(reef - self.current) > 1e-6:
            self.current = float(reef)
            self._changed_s = t_s
        return self.current
