"""The guidance stage: waypoints, the wind estimate, the strategy, holding, irons and the maneuver guard.

It is fed sensor readings by its host's tasks (:meth:`GuidanceStage.observe_compass`,
:meth:`~GuidanceStage.observe_gps`, :meth:`~GuidanceStage.observe_wind`, :meth:`~GuidanceStage.select_course`)
and at each rudder run (:meth:`GuidanceStage.rudder`) it says what the two control stages get
(:class:`~sail_pilot.stages.GuidanceOutput`: the steer heading and the sail request). It owns the
pilot's one :class:`~sail_pilot.wind_estimator.WindEstimator`; it runs no PID and no sheet law.
See :mod:`sail_pilot.pilot` for the task table. No rclpy import.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from sail_msgs_py.frames import wrap_pi
from sail_msgs_py.readings import GpsReading, ImuReading, WindReading
from sail_pilot.config import PilotConfig
from sail_pilot.events import ManeuverStarted, MissionComplete, ModeChanged, PilotEvent
from sail_pilot.guidance import Decision, GuidanceStrategy, Situation, get_strategy
from sail_pilot.holding import HoldCommand, MarkHolder
from sail_pilot.irons import IronsCommand, IronsRecovery
from sail_pilot.maneuver import ManeuverGuard
from sail_pilot.modes import MANEUVER_MODES, Maneuver, Mode, SheetSource
from sail_pilot.overshoot import OvershootWatch
from sail_pilot.polar import Polar
from sail_pilot.stages import GuidanceOutput, SailRequest
from sail_pilot.waypoints import Mark, Origin, WaypointManager
from sail_pilot.wind_estimator import WindEstimate, WindEstimator


class GuidanceStage:
    """See the module docstring. Components are public (tests and status reports read them)."""

    def __init__(self, config: PilotConfig, mission_marks: Sequence[Mark], origin: Origin,
                 polar: Polar | None = None) -> None:
        self.config = config
        self.origin = origin
        self.waypoints = WaypointManager(mission_marks, config.waypoints)
        self.wind = WindEstimator(config.wind)
        self.strategy: GuidanceStrategy = get_strategy(config.strategy, config.strategy_params, polar)
        self.holder = MarkHolder(config.hold, config.sail.done_sheet_rad, config.sail.min_sheet_rad)
        self.irons = IronsRecovery(config.irons, config.sail.max_sheet_rad)
        self.guard = ManeuverGuard(config.maneuver)
        self.overshoot = OvershootWatch(config.overshoot)
        self.yaw_enu_rad: float | None = None
        self.fix: GpsReading | None = None
        self.fix_enu_m: tuple[float, float] | None = None
        self.wind_estimate: WindEstimate | None = None
        self.decision: Decision | None = None
        self.mode: Mode = Mode.INIT
        self.strategy_mode: Mode = Mode.INIT
        self.maneuvering: Maneuver | None = None
        self.steer_yaw_enu_rad: float | None = None
        """The heading the last rudder run asked to steer (the strategy's, holding's or the recovery's)."""
        self.events: list[PilotEvent] = []

    @property
    def done(self) -> bool:
        return self.waypoints.done

    @property
    def desired_yaw_enu_rad(self) -> float | None:
        return self.decision.desired_yaw_enu_rad if self.decision is not None else None

    def set_marks(self, marks: Sequence[Mark], now_s: float, start_index: int = 0) -> None:
        """A new mark list at run time: the strategy starts afresh and the course is selected at once."""
        self.waypoints.set_marks(marks, start_index)
        self.strategy.reset()
        self.guard.reset()
        if self.waypoints.done:
            self._set_mode(now_s, Mode.DONE, "empty mark list")
        else:
            self.select_course(now_s, "new marks")

    # -- state ------------------------------------------------------------------------------------
    def position_enu_m(self, now_s: float) -> tuple[float, float] | None:
        """The last fix, dead-reckoned with its velocity for at most ``dead_reckoning_max_s``."""
        if self.fix is None or self.fix_enu_m is None:
            return None
        age = min(max(now_s - self.fix.stamp_s, 0.0), self.config.dead_reckoning_max_s)
        ve, vn = self.fix.vel_enu_mps
        return self.fix_enu_m[0] + ve * age, self.fix_enu_m[1] + vn * age

    def situation(self, now_s: float) -> Situation | None:
        """What the strategy sees now, or None until the heading, a fix and a wind estimate exist."""
        mark, pos, w = self.waypoints.active, self.position_enu_m(now_s), self.wind_estimate
        if mark is None or pos is None or w is None or self.yaw_enu_rad is None or self.fix is None:
            return None
        leg_start = self.waypoints.leg_start or pos
        return Situation(now_s, pos[0], pos[1], self.yaw_enu_rad, self.fix.sog_mps, self.fix.cog_enu_rad,
                         w.from_enu_rad, w.speed_mps, mark, leg_start, self.waypoints.active_index)

    # -- inputs (the host's sensor tasks) -----------------------------------------------------------
    def observe_compass(self, r: ImuReading | None) -> None:
        if r is not None:
            self.yaw_enu_rad = r.yaw_enu_rad

    def observe_gps(self, now_s: float, r: GpsReading | None) -> bool:
        """A fix: ENU position via the origin, the waypoint rule. True when the course was selected anew
        (a mark validated, ``replan_on_waypoint``): the host then restarts its course task's period."""
        if r is None or not r.valid:
            return False
        self.fix = r
        self.fix_enu_m = self.origin.to_enu(r.lat_deg, r.lon_deg)
        ev = self.waypoints.update(now_s, *self.fix_enu_m)
        if ev is None:
            mark = self.waypoints.active
            if mark is not None and not self.holder.active and self.overshoot.update(
                    math.hypot(self.fix_enu_m[0] - mark.east_m, self.fix_enu_m[1] - mark.north_m), mark.radius_m):
                self.select_course(now_s, "passed the mark")
                return True
            return False
        self.events.append(ev)
        self.holder.reset()
        self.overshoot.reset()
        self.guard.reset()  # a new leg from a standstill in the mark: no tack waits for the old leg's speed
        if self.waypoints.done:
            self.events.append(MissionComplete(now_s, len(self.waypoints.marks)))
            self._set_mode(now_s, Mode.DONE, "last mark validated")
            return False
        self.strategy.new_leg(now_s)
        if self.config.replan_on_waypoint:
            self.select_course(now_s, "waypoint validated")
            return True
        return False

    def observe_wind(self, r: WindReading | None) -> None:
        if r is None or self.yaw_enu_rad is None:
            return
        vel = self.fix.vel_enu_mps if self.fix is not None else None
        stamp = self.fix.stamp_s if self.fix is not None else None
        self.wind_estimate = self.wind.update(r, self.yaw_enu_rad, vel, stamp)

    def select_course(self, now_s: float, reason: str = "course task") -> None:
        """The strategy's full course selection."""
        self.overshoot.reset()
        sit = self.situation(now_s)
        if sit is not None:
            self._apply(now_s, self.strategy.decide(sit))

    # -- the rudder run ----------------------------------------------------------------------------
    def rudder(self, now_s: float) -> GuidanceOutput:
        """The strategy's fast check, holding, irons and the guard; what the control stages get now."""
        hold = self._hold(now_s)
        if not self.done and hold is None:
            sit = self.situation(now_s)
            d = self.strategy.monitor(sit) if sit is not None else None
            if d is not None:
                self._apply(now_s, d)
        yaw = self.yaw_enu_rad
        desired = self.desired_yaw_enu_rad if self.decision is not None else yaw
        if hold is not None:
            desired = hold.desired_yaw_enu_rad
        irons = self._irons(now_s, hold, desired)
        steer = irons.desired_yaw_enu_rad if irons is not None else desired
        self.steer_yaw_enu_rad = steer
        if yaw is not None and steer is not None and desired is not None and self.maneuvering \
                and abs(wrap_pi(desired - yaw)) < self.config.maneuver_done_tol_rad:
            self.maneuvering = None
            if hold is None and irons is None:
                self._set_mode(now_s, self.strategy_mode, "maneuver done")
        self._release(now_s, hold is None and irons is None)
        return GuidanceOutput(steer if yaw is not None else None, self._sail_request(now_s, hold, irons, desired))

    def _sail_request(self, now_s: float, hold: HoldCommand | None, irons: IronsCommand | None,
                      desired: float | None) -> SailRequest:
        """What the sail stage gets from this rudder run at host time ``now_s`` (its ``stamp_s``)."""
        if self.done:
            return SailRequest(override_sheet_rad=self.config.sail.done_sheet_rad, override_source=SheetSource.DONE,
                               stamp_s=now_s)
        if hold is not None and hold.sheet_rad is not None:
            return SailRequest(override_sheet_rad=hold.sheet_rad, override_source=SheetSource.HOLDING, stamp_s=now_s)
        if irons is not None and irons.sheet_rad is not None:
            return SailRequest(override_sheet_rad=irons.sheet_rad, override_source=SheetSource.IRONS, stamp_s=now_s)
        w, yaw = self.wind_estimate, self.yaw_enu_rad
        if w is None or yaw is None:
            return SailRequest(stamp_s=now_s)
        # no bear-away easing through a tack (the sail's drive carries the boat round and fills it on the
        # new tack), nor while recovering from irons (the recovery eases the sheet itself), nor once the
        # boat has lost its way (eased right out it would stop dead: it needs the drive to steer again)
        frac = self.config.sail.bear_away_min_speed_fraction
        way_on = frac is None or self.guard.sog_mps >= frac * self.guard.speed_ref_mps
        return SailRequest(w.speed_mps, w.twa_rad(yaw), w.awa_rad,
                           w.twa_rad(desired) if desired is not None else None,
                           assist=self.maneuvering != Maneuver.TACK and irons is None and way_on, stamp_s=now_s)

    def _release(self, now_s: float, steady: bool) -> None:
        """Feed the maneuver guard the speed; steer a held-back decision once it may be."""
        if self.fix is not None:
            tws = self.wind_estimate.speed_mps if self.wind_estimate is not None else None
            self.guard.observe(now_s, self.fix.sog_mps, steady and not self.maneuvering, tws)
        w = self.wind_estimate
        d = self.guard.release(now_s, self.decision, None if w is None else w.from_enu_rad, self.maneuvering)
        if d is not None:
            self._apply_admitted(now_s, d)

    def _irons(self, now_s: float, hold: HoldCommand | None, desired: float | None) -> IronsCommand | None:
        """The in-irons recovery command (see :mod:`sail_pilot.irons`), switching the mode in and out of
        ``recovery``; None while holding, done, or before a heading and a wind estimate exist."""
        was = self.irons.active
        w, yaw = self.wind_estimate, self.yaw_enu_rad
        if self.done or hold is not None or w is None or yaw is None or desired is None:
            self.irons.reset()
            return None
        cmd = self.irons.update(now_s, yaw, desired, w.from_enu_rad)
        if cmd is not None and not was:
            self._set_mode(now_s, Mode.RECOVERY, cmd.reason)
        elif cmd is None and was and self.mode == Mode.RECOVERY:
            mode = self.strategy_mode
            if self.maneuvering and mode not in MANEUVER_MODES:
                mode = self.maneuvering.mode
            self._set_mode(now_s, mode, "out of irons")
        return cmd

    def _hold(self, now_s: float) -> HoldCommand | None:
        """The holding command (see :mod:`sail_pilot.holding`), switching the mode in and out of ``holding``."""
        mark, pos, w = self.waypoints.active, self.position_enu_m(now_s), self.wind_estimate
        cmd = None
        if mark is not None and pos is not None and w is not None and self.yaw_enu_rad is not None:
            sog = self.fix.sog_mps if self.fix is not None else 0.0
            cmd = self.holder.update(mark, pos[0], pos[1], w.from_enu_rad, self.yaw_enu_rad, sog)
        else:
            self.holder.reset()
        if cmd is not None:
            self._set_mode(now_s, Mode.HOLDING, f"{cmd.phase} at {mark.name if mark and mark.name else 'the mark'}")
        elif self.mode == Mode.HOLDING:
            self._set_mode(now_s, self.strategy_mode, "left the mark's circle")
        return cmd

    # -- decisions --------------------------------------------------------------------------------
    def _apply(self, now_s: float, d: Decision) -> None:
        """Take a strategy decision, unless the maneuver guard holds it back (:mod:`sail_pilot.maneuver`)."""
        w = self.wind_estimate
        admitted = self.guard.admit(now_s, self.decision, d, None if w is None else w.from_enu_rad,
                                    self.maneuvering)
        if admitted is None:
            return
        self._apply_admitted(now_s, admitted)

    def _apply_admitted(self, now_s: float, d: Decision) -> None:
        prev = self.decision
        self.decision = d
        self.strategy_mode = Mode(d.mode)
        if d.maneuver is not None:
            from_yaw = prev.desired_yaw_enu_rad if prev is not None else (self.yaw_enu_rad or 0.0)
            self.events.append(ManeuverStarted(now_s, d.maneuver, from_yaw, d.desired_yaw_enu_rad))
            self.maneuvering = Maneuver(d.maneuver)
        if self.mode == Mode.HOLDING or self.irons.active:
            return
        mode = self.maneuvering.mode if self.maneuvering and d.mode not in MANEUVER_MODES else Mode(d.mode)
        self._set_mode(now_s, mode, d.reason)

    def _set_mode(self, now_s: float, mode: Mode, reason: str) -> None:
        if mode != self.mode:
            self.events.append(ModeChanged(now_s, self.mode, mode, reason))
            self.mode = mode

    def wind_speed_angle(self) -> tuple[float, float]:
        """(TWS m/s, TWA rad at the current heading) of the estimate, NaN when unknown (for status reports)."""
        w, yaw = self.wind_estimate, self.yaw_enu_rad
        if w is None:
            return math.nan, math.nan
        return w.speed_mps, (math.nan if yaw is None else w.twa_rad(yaw))
