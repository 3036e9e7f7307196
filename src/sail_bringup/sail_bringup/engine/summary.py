"""``summary.json``: one builder and one key set for every engine.

Both engines feed a :class:`RunSummary` the same things: a ground-truth row every trajectory period
(:meth:`RunSummary.add_row`, from :class:`sail_msgs_py.msgconv.OdomState` and the true wind: the
in-process engine from the physics through the odometry builder, the graph's monitor from
``/sim/odom``) and the pilot's events (:meth:`RunSummary.add_event`: waypoint, tack, jibe, mode,
watchdog, done; the graph's guidance node reports them on ``/pilot/status``). :meth:`RunSummary.build`
gives the same keys for both; what only one engine knows goes under ``engine_details``, so two
summaries of the same mission and seed compare field for field on everything else
(:func:`shared_fields`). No rclpy import.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sail_bringup.engine.metrics import RunMetrics, cross_track_m, vmg_towards
from sail_bringup.mission import Mission, Outcome
from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.frames import wrap_pi
from sail_pilot.modes import Maneuver

ENGINE_KEYS = ("engine", "engine_details")
"""The keys whose values depend on the engine; every other key is shared."""


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class Row:
    """One trajectory sample as the summary sees it (map frame ENU, SI)."""

    t_s: float
    east_m: float
    north_m: float
    yaw_enu_rad: float
    ve_mps: float
    vn_mps: float
    tws_mps: float
    twa_rad: float
    sog_mps: float
    active_index: int
    dist_to_wp_m: float
    vmg_mps: float
    completed: Maneuver | None
    """A tack or jibe the physics completed at this row (seen in the true wind angle), else None."""


class RunSummary:
    """See the module docstring. ``pilot_config`` is the mission's :class:`sail_pilot.config.PilotConfig`."""

    def __init__(self, mission: Mission, boat_name: str, pilot_config: Any, polar_path: Path | None,
                 dt_s: float) -> None:
        self.mission = mission
        self.boat_name = boat_name
        self.pilot_config = pilot_config
        self.polar_path = polar_path
        self.dt_s = dt_s
        n = len(mission.waypoints)
        self.validated: list[float | None] = [None] * n
        self.leg_xte_m = [0.0] * n
        self.metrics = RunMetrics()
        self.cmd_tacks: list[float] = []
        self.cmd_jibes = 0
        self.min_cmd_tack_interval_s = math.inf
        self.watchdog = 0
        self.events: dict[str, int] = {}
        self.rows = 0

    @property
    def active_index(self) -> int:
        """The first mark not validated yet (``len(marks)`` when all are)."""
        return next((i for i, v in enumerate(self.validated) if v is None), len(self.validated))

    def add_row(self, t_s: float, east_m: float, north_m: float, yaw_enu_rad: float,
                vel_ground_enu_mps: tuple[float, float], true_wind_enu_mps: tuple[float, float]) -> Row:
        """One ground-truth sample (ENU m, rad, m/s); updates distance, VMG, cross-track, maneuvers."""
        m = self.mission
        ve, vn = vel_ground_enu_mps
        we, wn = true_wind_enu_mps
        tws = math.hypot(we, wn)
        twa = wrap_pi(math.atan2(-wn, -we) - yaw_enu_rad) if tws > 0.0 else 0.0
        idx = self.active_index
        if idx < len(m.waypoints):
            wp = m.waypoints[idx]
            dist, vmg = vmg_towards(east_m, north_m, ve, vn, wp.east_m, wp.north_m)
            prev = m.waypoints[idx - 1] if idx > 0 else None
            a = (m.start.east_m, m.start.north_m) if prev is None else (prev.east_m, prev.north_m)
            xte = abs(cross_track_m(east_m, north_m, a, (wp.east_m, wp.north_m)))
            self.leg_xte_m[idx] = max(self.leg_xte_m[idx], xte)
        else:
            dist, vmg = math.nan, math.nan
        sog = math.hypot(ve, vn)
        done = self.metrics.update(t_s, east_m, north_m, sog, vmg, twa)
        if done is not None:
            self._count(f"{done}_completed")
        self.rows += 1
        return Row(t_s, east_m, north_m, yaw_enu_rad, ve, vn, tws, twa, sog, idx, dist, vmg, done)

    def _count(self, kind: str) -> None:
        self.events[kind] = self.events.get(kind, 0) + 1

    def add_event(self, stamp_s: float, kind: str, index: int | None = None) -> None:
        """A pilot event (the ``kind`` of its events.csv row; ``index``: the mark of a ``waypoint``)."""
        self._count(kind)
        if kind == "waypoint" and index is not None and 0 <= index < len(self.validated):
            self.validated[index] = stamp_s
        elif kind == Maneuver.TACK:
            if self.cmd_tacks:
                self.min_cmd_tack_interval_s = min(self.min_cmd_tack_interval_s, stamp_s - self.cmd_tacks[-1])
            self.cmd_tacks.append(stamp_s)
        elif kind == Maneuver.JIBE:
            self.cmd_jibes += 1
        elif kind == "watchdog":
            self.watchdog += 1

    def build(self, engine: str, sim_time_s: float, *, completed: bool, ok: bool = True,
              details: Mapping[str, Any] | None = None, stop_reason: str | None = None) -> dict[str, Any]:
        """The summary: the shared keys, ``engine`` and its ``engine_details``. ``ok`` False (a node died,
        an interrupt) makes the run unsuccessful whatever the marks say; so does a ``stop_reason`` (the run
        stopped before its duration, e.g. a boat left a field file's domain)."""
        m, mt, cfg = self.mission, self.metrics, self.pilot_config
        success = m.success.judge(Outcome(tuple(self.validated), sim_time_s)) and ok and stop_reason is None

        def finite(x: float) -> float | None:
            return None if math.isinf(x) else x

        return {
            "mission": m.name, "mission_file": Path(m.source).name, "engine": engine,
            "engine_details": dict(details or {}),
            "boat": self.boat_name, "pilot": cfg.strategy,
            "strategy_params": dict(m.pilot.get("strategy_params") or {}),
            "periods_s": cfg.periods.as_dict(),
            "polar": None if self.polar_path is None else self.polar_path.name,
            "seed": m.seed, "dt_s": self.dt_s, "duration_s": m.duration_s, "sim_time_s": sim_time_s,
            "completed": completed, "stop_reason": stop_reason, "success_rule": m.success.rule,
            "success": success,
            "waypoints": [
                {"name": wp.name, "east_m": wp.east_m, "north_m": wp.north_m, "radius_m": wp.radius_m,
                 "validated_s": self.validated[i], "max_abs_cross_track_m": self.leg_xte_m[i]}
                for i, wp in enumerate(m.waypoints)
            ],
            "distance_m": mt.distance_m, "tacks": mt.maneuvers.tacks, "jibes": mt.maneuvers.jibes,
            "min_tack_interval_s": finite(mt.min_tack_interval_s),
            "commanded_tacks": len(self.cmd_tacks), "commanded_jibes": self.cmd_jibes,
            "min_commanded_tack_interval_s": finite(self.min_cmd_tack_interval_s),
            "mean_vmg_mps": mt.mean_vmg_mps, "max_sog_mps": mt.max_speed_mps,
            "watchdog_overruns": self.watchdog, "events": dict(sorted(self.events.items())),
            "trajectory_rows": self.rows,
        }


def shared_fields(summary: Mapping[str, Any]) -> dict[str, Any]:
    """A summary without its engine-dependent keys (:data:`ENGINE_KEYS`)."""
    return {k: v for k, v in summary.items() if k not in ENGINE_KEYS}
