"""When to fly the spinnaker: the polar's sail set per cell, turned into a hoist/drop decision with hysteresis.

Pure Python (no rclpy). Angles in rad, speeds in m/s, times in s. The VPP
(``sailbot vpp``) writes in ``polar.json`` (``vpp.sail_set``) which set was fastest
in each (TWS, TWA) cell. :class:`SailSetSchedule` reduces it to one hoist angle
per TWS: the smallest true wind angle from which the spinnaker is fastest at
every larger angle of the grid (``inf``: never). :class:`SailSetDecider` then
hoists when ``|TWA|`` is at least ``hoist + margin`` and drops when it falls
below ``hoist - margin``, and never changes twice within ``min_dwell_s`` (a
hoist or a drop costs speed, so the pilot must not flip-flop in a wind shift).
It returns the set to command on ``/cmd/sail_set`` (0 upwind, 1 spinnaker).

The sail stage of the pilot (:class:`sail_pilot.stages.SailStage`) calls
:meth:`SailSetDecider.update` once per sail request (each guidance rudder run) with the
request's stamp and true wind; its host sends the set on: the graph's
``sail_controller_node`` publishes ``/cmd/sail_set`` when it changes, the in-process
engine calls ``Simulator.request_sail_set``, the virtual MCU keeps it (the HIL wire
carries the rudder and the sheet only).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sail_pilot.polar import Polar

UPWIND, SPINNAKER = 0, 1
"""Sail sets as on ``/cmd/sail_set`` (sail_msgs_py.topics.SAIL_SET_UPWIND / SAIL_SET_SPINNAKER)."""


@dataclass(frozen=True)
class SailSetSchedule:
    """The hoist angle (rad, ``inf`` = never) per true wind speed (m/s) of the polar grid."""

    tws_mps: np.ndarray
    hoist_twa_rad: np.ndarray

    @classmethod
    def from_grid(cls, tws_mps: np.ndarray, twa_rad: np.ndarray, sets: list[list[str]]) -> SailSetSchedule:
        """From the polar's grid and its per-cell set names (``"spinnaker"`` or anything else)."""
        twa = np.asarray(twa_rad, dtype=float)
        order = np.argsort(twa)
        hoist = []
        for row in sets:
            spin = np.array([row[j] == "spinnaker" for j in order])
            h = math.inf
            for k in range(spin.size - 1, -1, -1):  # walk down from dead downwind while the spinnaker wins
                if not spin[k]:
                    break
                h = float(twa[order][k])
            hoist.append(h)
        return cls(np.asarray(tws_mps, dtype=float), np.array(hoist))

    @classmethod
    def from_polar(cls, polar: Polar) -> SailSetSchedule:
        """From a loaded polar (:attr:`Polar.sail_sets`; None means: never hoist)."""
        if polar.sail_sets is None:
            return cls(polar.tws_mps.copy(), np.full(polar.tws_mps.size, math.inf))
        return cls.from_grid(polar.tws_mps, polar.twa_rad, polar.sail_sets)

    @classmethod
    def from_polar_json(cls, path: str | Path) -> SailSetSchedule:
        """From ``polar.json`` (a folder or the file); no ``vpp.sail_set`` in it means: never hoist."""
        p = Path(path)
        p = p / "polar.json" if p.is_dir() else p
        doc = json.loads(p.read_text(encoding="utf-8"))
        tws = np.asarray(doc["tws_mps"], dtype=float)
        twa = np.radians(np.asarray(doc["twa_deg"], dtype=float))
        sets = doc.get("vpp", {}).get("sail_set")
        if sets is None:
            return cls(tws, np.full(tws.size, math.inf))
        return cls.from_grid(tws, twa, sets)

    def hoist_twa(self, tws_mps: float) -> float:
        """Hoist angle at ``tws_mps``: nearest grid row below and above, the larger of the two (conservative)."""
        t = self.tws_mps
        if t.size == 0:
            return math.inf
        i = int(np.searchsorted(t, tws_mps))
        lo = self.hoist_twa_rad[max(i - 1, 0)]
        hi = self.hoist_twa_rad[min(i, t.size - 1)]
        return float(max(lo, hi))


class SailSetDecider:
    """Hoist/drop decision with an angle hysteresis and a minimum dwell time (see the module docstring)."""

    def __init__(self, schedule: SailSetSchedule, margin_rad: float = math.radians(5.0), min_dwell_s: float = 60.0,
                 initial: int = UPWIND) -> None:
        if not (0.0 <= margin_rad < math.radians(45.0)):
            raise ValueError(f"margin_rad {margin_rad!r}: allowed [0, 45) deg in rad")
        if not min_dwell_s >= 0.0:
            raise ValueError(f"min_dwell_s {min_dwell_s!r}: allowed >= 0 s")
        if initial not in (UPWIND, SPINNAKER):
            raise ValueError(f"initial {initial!r}: allowed {UPWIND} (upwind) or {SPINNAKER} (spinnaker)")
        self.schedule = schedule
        self.margin_rad = margin_rad
        self.min_dwell_s = min_dwell_s
        self.current = initial
        self._changed_s = -math.inf

    def update(self, t_s: float, tws_mps: float, twa_rad: float) -> int:
        """The set to fly now, for the true wind speed and angle (either tack; ``|twa|`` is used)."""
        if t_s - self._changed_s < self.min_dwell_s or not (math.isfinite(tws_mps) and math.isfinite(twa_rad)):
            return self.current
        h = self.schedule.hoist_twa(tws_mps)
        a = abs(math.atan2(math.sin(twa_rad), math.cos(twa_rad)))
        want = self.current
        if self.current == UPWIND and a >= h + self.margin_rad:
            want = SPINNAKER
        elif self.current == SPINNAKER and (not math.isfinite(h) or a < h - self.margin_rad):
            want = UPWIND
        if want != self.current:
            self.current = want
            self._changed_s = t_s
        return self.current

    def force(self, t_s: float, sail_set: int) -> int:
        """Fly ``sail_set`` now whatever the dwell and the angle (the drop at the finish)."""
        if sail_set not in (UPWIND, SPINNAKER):
            raise ValueError(f"sail_set {sail_set!r}: allowed {UPWIND} (upwind) or {SPINNAKER} (spinnaker)")
        if sail_set != self.current:
            self.current = sail_set
            self._changed_s = t_s
        return self.current
