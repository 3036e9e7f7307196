"""Config dataclasses for every tunable of the pilot core, with units and allowed ranges.

Every field is SI/radians; a plain dict (a parsed mission YAML section) becomes
a config with :func:`PilotConfig.from_dict`, which also takes ``*_deg`` keys for
``*_rad`` fields and refuses unknown keys. Values outside their range raise
:class:`~sail_pilot.errors.PilotConfigError` in the one format of :mod:`sail_msgs_py.validation`
(``file: pilot.heading.kp: -1.0: a number in [0, 50] ...``).

The guidance strategies keep their own parameter dataclasses next to their code
(``sail_pilot.guidance.<name>``); :class:`PilotConfig` holds the strategy name
and a plain mapping of its parameters, validated against that strategy.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from sail_msgs_py.validation import text
from sail_pilot.validation import Validated, choice, flag, free, from_mapping, nested, param

HALF_PI = math.pi / 2.0


@dataclass(frozen=True)
class WaypointConfig(Validated):
    """The waypoint validation rule (paper 2: five consecutive GPS fixes inside the radius)."""

    fixes_required: int = param(5, lo=1, hi=1000, integer=True, unit="fixes",
                                doc="consecutive valid GPS fixes inside the radius that validate a mark")
    line_crossing: bool = flag(False, doc="also validate when the boat crosses the line through the mark, "
                                          "perpendicular to the leg")
    line_half_length_m: float = param(math.inf, lo=0.0, hi=math.inf, unit="m",
                                      doc="the crossing counts only this close to the mark (inf: any distance)")


@dataclass(frozen=True)
class WindEstimatorConfig(Validated):
    """True-wind estimation from the vane, the compass and the GPS velocity."""

    source: str = choice("true", ("true", "apparent"),
                         doc="'true': estimate the true wind; 'apparent': feed the apparent wind straight "
                             "to guidance as if it were true (paper 2 compares the two)")
    time_constant_s: float = param(10.0, lo=0.0, hi=3600.0, unit="s",
                                   doc="first-order low-pass on the wind velocity vector; 0 = no filter")
    max_gps_age_s: float = param(30.0, lo=0.0, hi=3600.0, unit="s",
                                 doc="an older GPS velocity is not used (the boat velocity is taken as 0)")


@dataclass(frozen=True)
class SailControllerConfig(Validated):
    """The sheet: best trim from the polar, else a linear law on the apparent wind angle."""

    use_polar: bool = flag(True, doc="use the polar's best sheet when a polar with sheet data is given")
    fallback_gain: float = param(0.5, lo=0.0, hi=2.0, unit="rad/rad",
                                 doc="fallback law: sheet = gain * (|awa| - awa_offset)")
    fallback_awa_offset_rad: float = param(0.0, lo=0.0, hi=HALF_PI, unit="rad")
    min_sheet_rad: float = param(0.0, lo=0.0, hi=HALF_PI, unit="rad")
    max_sheet_rad: float = param(HALF_PI, lo=0.0, hi=HALF_PI, unit="rad")
    done_sheet_rad: float = param(HALF_PI, lo=0.0, hi=HALF_PI, unit="rad",
                                  doc="the sheet once the mission is done (eased right out)")
    bear_away_ease_rad: float | None = param(math.radians(10.0), lo=0.0, hi=math.pi, optional=True, unit="rad",
                                             doc="ease the sheet right out while the boat must bear away by more "
                                                 "than this (a tight sail pins the bow to the wind); None: never")
    bear_away_max_twa_rad: float = param(math.radians(40.0), lo=0.0, hi=HALF_PI, unit="rad",
                                         doc="the bear-away assist only acts closer to the wind than this")
    bear_away_min_speed_fraction: float | None = param(
        0.5, lo=0.0, hi=1.0, optional=True, unit="",
        doc="and only while the speed over ground is at least this fraction of the recent cruising speed (the "
            "maneuver guard's): a keelboat that has lost its way needs its sail's drive to steer again, eased "
            "right out it stops dead at 25-30 deg TWA; None: whatever the speed")
    spinnaker: bool = flag(True, doc="hoist and drop the spinnaker by the polar's sail sets (a polar without "
                                     "them, or a boat without a spinnaker, never flies one)")
    spinnaker_margin_rad: float = param(math.radians(5.0), lo=0.0, hi=math.radians(44.0), unit="rad",
                                        doc="hysteresis: hoist at the polar's hoist angle + margin, drop below "
                                            "it - margin (true wind angle)")
    sail_set_dwell_s: float = param(60.0, lo=0.0, hi=3600.0, unit="s",
                                    doc="no second sail-set change within this time of the last")
    reef: bool = flag(True, doc="reef by the polar's reef factors (vpp.reef; a polar without them, or a boat "
                                "that cannot reef, always sails at full hoist). The polar's sheet is the reefed "
                                "boat's: switch this off only with a polar made at full hoist (sail_plan.reef_min 1)")
    reef_margin_mps: float = param(1.0, lo=0.0, hi=10.0, unit="m/s",
                                   doc="hysteresis: reef only when the polar asks for it even this far below the "
                                       "true wind speed now, shake out only when even this far above")
    reef_dwell_s: float = param(30.0, lo=0.0, hi=3600.0, unit="s",
                                doc="no second reef change within this time of the last")

    def check(self) -> None:
        if self.min_sheet_rad > self.max_sheet_rad:
            raise self.fail("min_sheet_rad", self.min_sheet_rad, f"at most max_sheet_rad ({self.max_sheet_rad:g} rad)")


@dataclass(frozen=True)
class HeadingControllerConfig(Validated):
    """The heading PID (positive rudder turns to port, raising the ENU yaw)."""

    kp: float = param(1.0, lo=0.0, hi=50.0, unit="rad rudder per rad heading error")
    ki: float = param(0.05, lo=0.0, hi=50.0, unit="rad rudder per rad error per s")
    kd: float = param(0.5, lo=0.0, hi=50.0, unit="rad rudder per rad/s yaw rate")
    max_rudder_rad: float = param(math.radians(35.0), lo=0.0, hi=HALF_PI, lo_open=True, unit="rad",
                                  doc="rudder saturation (the boat's max)")
    rate_limit_radps: float = param(math.radians(20.0), lo=0.0, hi=100.0, lo_open=True, unit="rad/s",
                                    doc="largest rudder change per second")
    antiwindup_gain: float = param(1.0, lo=0.0, hi=100.0, unit="1/s",
                                   doc="back-calculation gain 1/Tt: bleeds the integrator by (applied - wanted)")
    gain_scheduling: bool = flag(False, doc="scale the gains by (ref_speed / max(speed, floor)) ** exponent")
    ref_speed_mps: float = param(2.0, lo=0.0, hi=50.0, lo_open=True, unit="m/s")
    speed_floor_mps: float = param(0.5, lo=0.0, hi=50.0, lo_open=True, unit="m/s")
    schedule_exponent: float = param(1.0, lo=0.0, hi=3.0, unit="")
    astern_speed_mps: float | None = param(0.15, lo=0.0, hi=10.0, optional=True, unit="m/s",
                                           doc="moving astern faster than this (velocity over ground against the "
                                               "heading) reverses the rudder sense; None: never")
    nominal_dt_s: float = param(1.0, lo=0.0, hi=60.0, lo_open=True, unit="s",
                                doc="the step assumed on the first update (then the stamps decide)")


@dataclass(frozen=True)
class TaskPeriods(Validated):
    """Pilot task periods (paper 2, table 1)."""

    compass_s: float = param(0.5, lo=0.001, hi=3600.0, unit="s")
    rudder_s: float = param(1.0, lo=0.001, hi=3600.0, unit="s")
    gps_s: float = param(10.0, lo=0.001, hi=3600.0, unit="s")
    wind_s: float = param(5.0, lo=0.001, hi=3600.0, unit="s")
    course_s: float = param(60.0, lo=0.001, hi=86400.0, unit="s")
    log_s: float = param(5.0, lo=0.001, hi=86400.0, unit="s")

    def as_dict(self) -> dict[str, float]:
        """Task name -> period, s (names as the pilot's tasks: compass, rudder, gps, wind, course, log)."""
        return {k[:-2]: v for k, v in self.to_dict().items()}


@dataclass(frozen=True)
class HoldConfig(Validated):
    """Holding inside the active mark's circle until it is validated (see :mod:`sail_pilot.holding`)."""

    enabled: bool = flag(True, doc="hold inside the circle (N fixes 10 s apart need ~50 s inside it)")
    entry_fraction: float = param(0.8, lo=0.1, hi=1.0, unit="",
                                  doc="start holding once the dead-reckoned position is this deep inside the radius")
    offwind_pass_fraction: float = param(0.4, lo=0.0, hi=1.0, unit="",
                                         doc="arriving off the wind, also wait until the boat is this fraction of "
                                             "the radius downwind of the mark: the round-up carries it back up")
    core_fraction: float = param(0.4, lo=0.0, hi=1.0, unit="",
                                 doc="inside this fraction of the radius, stop: luff at hold_twa, sheet eased")
    exit_fraction: float = param(1.5, lo=1.0, hi=10.0, unit="",
                                 doc="keep holding (creeping back) while within this multiple of the radius")
    hold_twa_rad: float = param(math.radians(10.0), lo=0.0, hi=math.radians(120.0), unit="rad",
                                doc="true wind angle held to stop, on the side the boat arrived on (sheet eased)")
    creep_twa_rad: float = param(math.radians(50.0), lo=0.0, hi=math.pi / 2, unit="rad",
                                 doc="outside the core, creep back to the centre no closer to the wind than this")
    creep_speed_mps: float = param(0.8, lo=0.0, hi=10.0, unit="m/s",
                                   doc="creeping faster than this, the sail is depowered")


@dataclass(frozen=True)
class OvershootConfig(Validated):
    """A fresh course selection once the boat sails past the active mark unvalidated (:mod:`sail_pilot.overshoot`)."""

    enabled: bool = flag(True, doc="select the course again when the boat has passed the active mark without "
                                   "validating it (a course held for a whole course period rounds it in circles)")
    range_radii: float = param(4.0, lo=1.0, hi=20.0, unit="mark radii",
                               doc="only a boat that came this close to the mark (in mark radii) has passed it")
    homing_radii: float = param(3.0, lo=0.0, hi=20.0, unit="mark radii",
                                doc="this close to the mark (in mark radii), select the course at every fix")
    margin_radii: float = param(0.4, lo=0.05, hi=5.0, unit="mark radii",
                                doc="passed: this much farther than the closest approach (and approached by at "
                                    "least as much since the last course selection)")


@dataclass(frozen=True)
class IronsConfig(Validated):
    """Getting out of irons, for every strategy (see :mod:`sail_pilot.irons`)."""

    enabled: bool = flag(True, doc="detect a boat that cannot turn to its heading near the wind and recover")
    max_twa_rad: float = param(math.radians(90.0), lo=0.0, hi=math.pi, unit="rad",
                               doc="only a boat closer to the wind than this can be in irons")
    error_tol_rad: float = param(math.radians(8.0), lo=math.radians(1.0), hi=math.pi / 2, unit="rad",
                                 doc="a heading error below this is no trouble")
    progress_rad: float = param(math.radians(5.0), lo=math.radians(0.5), hi=math.pi / 2, unit="rad",
                                doc="the heading error must shrink by this much every stuck_time_s")
    stuck_time_s: float = param(30.0, lo=1.0, hi=3600.0, unit="s",
                                doc="no progress for this long, closer to the wind than wanted: in irons")
    fall_off_twa_rad: float = param(math.radians(90.0), lo=math.radians(30.0), hi=math.pi, unit="rad",
                                    doc="recovery first falls off towards this wind angle with the sheet eased")
    fall_off_tol_rad: float = param(math.radians(20.0), lo=0.0, hi=math.pi / 2, unit="rad",
                                    doc="the fall-off is over this close to fall_off_twa")
    fall_off_max_s: float = param(90.0, lo=1.0, hi=3600.0, unit="s", doc="the fall-off gives up after this")
    build_twa_rad: float = param(math.radians(65.0), lo=math.radians(30.0), hi=math.pi, unit="rad",
                                 doc="then it sails at this wind angle, normally trimmed, to build speed")
    build_time_s: float = param(20.0, lo=0.0, hi=3600.0, unit="s",
                                doc="how long it builds speed before guidance steers again")


@dataclass(frozen=True)
class ManeuverConfig(Validated):
    """When the boat may be asked to turn through the wind (see :mod:`sail_pilot.maneuver`)."""

    complete: bool = flag(True, doc="finish a tack or jibe before steering a decision back to the side it left")
    way_on_fraction: float | None = param(0.8, lo=0.0, hi=1.0, optional=True, unit="",
                                          doc="start a tack only at this fraction of the recent cruising speed "
                                              "over ground; None: whatever the speed")
    min_tws_ratio: float | None = param(0.05, lo=0.0, hi=2.0, optional=True, unit="",
                                        doc="and at least this fraction of the true wind speed; None: no floor")
    speed_smoothing_s: float = param(10.0, lo=0.1, hi=3600.0, unit="s",
                                     doc="time constant of the low-pass on the GPS speed over ground")
    speed_ref_tau_s: float = param(300.0, lo=1.0, hi=86400.0, unit="s",
                                   doc="decay time of the cruising speed (a peak of the SOG while sailing steadily)")
    max_wait_s: float = param(90.0, lo=0.0, hi=3600.0, unit="s",
                              doc="a tack waits for way on at most this long")


@dataclass(frozen=True)
class PilotConfig(Validated):
    """Everything the composed :class:`~sail_pilot.pilot.Pilot` needs."""

    strategy: str = text("layline", doc="guidance strategy name (see the registry)")
    strategy_params: Mapping[str, Any] = free(default_factory=dict,
                                              doc="a mapping of the strategy's own parameters")
    waypoints: WaypointConfig = nested(WaypointConfig)
    wind: WindEstimatorConfig = nested(WindEstimatorConfig)
    sail: SailControllerConfig = nested(SailControllerConfig)
    heading: HeadingControllerConfig = nested(HeadingControllerConfig)
    periods: TaskPeriods = nested(TaskPeriods)
    hold: HoldConfig = nested(HoldConfig)
    irons: IronsConfig = nested(IronsConfig)
    maneuver: ManeuverConfig = nested(ManeuverConfig)
    overshoot: OvershootConfig = nested(OvershootConfig)
    replan_on_waypoint: bool = flag(True, doc="select a new course as soon as a mark is validated "
                                              "(False: wait for the next course task, as the SeaLeon)")
    maneuver_done_tol_rad: float = param(math.radians(15.0), lo=math.radians(1.0), hi=math.pi / 2, unit="rad",
                                         doc="a tack/jibe is over once the heading is this close to the new one")
    dead_reckoning_max_s: float = param(30.0, lo=0.0, hi=3600.0, unit="s",
                                        doc="between GPS fixes the position is advanced by the GPS velocity "
                                            "for at most this long")

    def check(self) -> None:
        from sail_pilot.guidance import validate_params  # late import: guidance imports config

        if not isinstance(self.strategy_params, Mapping):
            raise self.fail("strategy_params", self.strategy_params, "a mapping of the strategy's parameters")
        validate_params(self.strategy, self.strategy_params, "PilotConfig.strategy_params")

    @classmethod
    def from_dict(cls, data: Mapping[str, Any] | None, where: str = "pilot") -> PilotConfig:
        """Build and validate from a plain mapping (see the module docstring)."""
        return from_mapping(cls, data, where)
