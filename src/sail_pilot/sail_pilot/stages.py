"""The two control stages downstream of guidance, and the values that flow between the stages.

The pilot is three stages (DESIGN section 7): guidance (:mod:`sail_pilot.guidance_stage`), heading
control and sail control (here). Their inputs and outputs are the values on the contract topics,
one for one, so the composed :class:`~sail_pilot.pilot.Pilot`, the three ROS nodes and the
virtual microcontroller all run the same objects on the same values:

=============================  ==========================  ==========================================
value                          topic                       from -> to
=============================  ==========================  ==========================================
steer heading (ENU yaw, rad)   ``/pilot/desired_heading``  guidance -> heading (NaN: none yet)
:class:`SailRequest`           ``/pilot/sail_request``     guidance -> sail
rudder (rad, + to port)        ``/cmd/rudder``             heading -> physics
sheet limit (rad)              ``/cmd/sail``               sail -> physics
sail set (0 upwind, 1 spin.)   ``/cmd/sail_set``           sail -> physics (not on the HIL wire)
reef (fraction of full hoist)  ``/cmd/reef``               sail -> physics (not on the HIL wire)
=============================  ==========================  ==========================================

The heading stage also reads the compass (yaw and yaw rate) and the GPS (the signed speed for gain
scheduling) on its own compass and GPS tasks. The sail stage reads nothing else: the wind estimate,
the wind angles and any sheet override come in the request. No rclpy import.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.readings import GpsReading, ImuReading
from sail_pilot.config import HeadingControllerConfig, SailControllerConfig
from sail_pilot.heading_controller import HeadingController
from sail_pilot.modes import SheetSource
from sail_pilot.polar import Polar
from sail_pilot.reef import FULL_HOIST, ReefDecider
from sail_pilot.sail_controller import SailController, SheetCommand
from sail_pilot.sail_set import SPINNAKER, UPWIND, SailSetDecider, SailSetSchedule

_SOURCES: tuple[SheetSource, ...] = tuple(SheetSource)


def _opt(v: float) -> float | None:
    return None if not math.isfinite(v) else float(v)


def _nan(v: float | None) -> float:
    return math.nan if v is None else float(v)


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class SailRequest:
    """What guidance asks of the sail stage at one rudder run (all angles rad, speeds m/s).

    ``override_sheet_rad`` (with its source: holding, irons, done) replaces the sheet law. Else the
    law trims to the wind: ``tws_mps``, ``twa_rad`` (true wind angle at the heading now, from, CCW
    from the bow), ``awa_rad`` (the vane's apparent angle), ``desired_twa_rad`` (at the desired
    heading, for the bear-away assist), ``assist`` (False through a tack or a recovery). With no
    wind estimate yet (``awa_rad`` None) the sail stage keeps its last sheet. ``stamp_s``: the
    guidance rudder run's host time, s (the sail-set decision's dwell clock; None: unknown, the
    set is then kept).
    """

    tws_mps: float | None = None
    twa_rad: float | None = None
    awa_rad: float | None = None
    desired_twa_rad: float | None = None
    assist: bool = True
    override_sheet_rad: float | None = None
    override_source: SheetSource | None = None
    stamp_s: float | None = None

    def values(self) -> list[float]:
        """The request as the floats of ``/pilot/sail_request`` (order: :data:`topics.SAIL_REQUEST_FIELDS`;
        NaN = None, assist 1/0, the override source as its index in :class:`SheetSource`, the stamp)."""
        src = math.nan if self.override_source is None else float(_SOURCES.index(self.override_source))
        return [_nan(self.tws_mps), _nan(self.twa_rad), _nan(self.awa_rad), _nan(self.desired_twa_rad),
                1.0 if self.assist else 0.0, _nan(self.override_sheet_rad), src, _nan(self.stamp_s)]

    @classmethod
    def from_values(cls, v: Sequence[float]) -> SailRequest:
        """The inverse of :meth:`values`."""
        src = _opt(v[6])
        return cls(_opt(v[0]), _opt(v[1]), _opt(v[2]), _opt(v[3]), v[4] >= 0.5, _opt(v[5]),
                   None if src is None else _SOURCES[int(src)], _opt(v[7]))


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class GuidanceOutput:
    """What the guidance stage publishes at one rudder run."""

    steer_yaw_enu_rad: float | None
    """The heading to steer (ENU yaw, rad): the strategy's, holding's or the recovery's; None: none yet."""
    sail: SailRequest


class HeadingStage:
    """Heading control: the PID (:class:`~sail_pilot.heading_controller.HeadingController`) on the
    compass heading and the steer heading. One :meth:`step` per guidance output."""

    def __init__(self, config: HeadingControllerConfig | None = None) -> None:
        self.pid = HeadingController(config)
        self.yaw_enu_rad: float | None = None
        self.yaw_rate_radps: float | None = None
        self.fix: GpsReading | None = None
        self.rudder_rad = 0.0

    def observe_compass(self, r: ImuReading | None) -> None:
        """The compass task: a new heading (and yaw rate, when the IMU gives one)."""
        if r is None:
            return
        self.yaw_enu_rad = r.yaw_enu_rad
        self.yaw_rate_radps = r.gyro_flu_radps[2] if r.gyro_flu_radps is not None else None

    def observe_gps(self, r: GpsReading | None) -> None:
        """The GPS task: a valid fix gives the speed for gain scheduling."""
        if r is not None and r.valid:
            self.fix = r

    def signed_speed_mps(self) -> float | None:
        """The GPS velocity along the heading, m/s (negative: going astern); None without a fix or heading."""
        if self.fix is None or self.yaw_enu_rad is None:
            return None
        return self.fix.sog_mps * math.cos(self.fix.cog_enu_rad - self.yaw_enu_rad)

    def step(self, now_s: float, steer_yaw_enu_rad: float | None) -> float:
        """The rudder (rad, + to port) at host time ``now_s``; held while the heading or the steer is unknown."""
        yaw = self.yaw_enu_rad
        if yaw is not None and steer_yaw_enu_rad is not None:
            self.rudder_rad = self.pid.update(now_s, yaw, steer_yaw_enu_rad, self.signed_speed_mps(),
                                              self.yaw_rate_radps)
        return self.rudder_rad


class SailStage:
    """Sail control: the sheet from a :class:`SailRequest` (the override, or the sheet law of
    :class:`~sail_pilot.sail_controller.SailController`), and the sail set (:attr:`sail_set`, 0 upwind,
    1 spinnaker) from the polar's sail sets by :class:`~sail_pilot.sail_set.SailSetDecider` on the
    request's stamp and true wind (no polar, a polar without sail sets, or ``spinnaker`` off: always
    upwind), and the reef (:attr:`reef`, fraction of full hoist) from the polar's reef factors by
    :class:`~sail_pilot.reef.ReefDecider` (no reef grid, or ``reef`` off: full hoist; full hoist too
    while the spinnaker flies). Once the mission is done (the ``done`` sheet override) the spinnaker
    comes down whatever the dwell. A boat without a spinnaker ignores the set, a boat that cannot
    reef the reef: the simulator drops the command."""

    def __init__(self, config: SailControllerConfig | None = None, polar: Polar | None = None) -> None:
        self.controller = SailController(config, polar)
        cfg = self.controller.config
        self.command = SheetCommand(cfg.max_sheet_rad, SheetSource.NONE)
        self.sail_set = UPWIND
        """The sail set to fly (sail_msgs_py.topics.SAIL_SET_UPWIND / SAIL_SET_SPINNAKER)."""
        self.sail_sets: SailSetDecider | None = None
        if cfg.spinnaker and polar is not None and polar.sail_sets is not None:
            self.sail_sets = SailSetDecider(SailSetSchedule.from_polar(polar), cfg.spinnaker_margin_rad,
                                            cfg.sail_set_dwell_s)
        self.reef = FULL_HOIST
        """The reef factor to sail with (fraction of full hoist, 1 = full sail; ``/cmd/reef``)."""
        self.reefs: ReefDecider | None = None
        if cfg.reef and polar is not None and polar.reef is not None:
            self.reefs = ReefDecider(polar, cfg.reef_margin_mps, cfg.reef_dwell_s)

    @property
    def sheet_rad(self) -> float:
        return self.command.sheet_rad

    def step(self, req: SailRequest) -> SheetCommand:
        """The sheet limit (rad, in [0, pi/2]) for one request; :attr:`sail_set` and :attr:`reef` updated too."""
        if req.override_sheet_rad is not None:
            self.command = SheetCommand(req.override_sheet_rad, req.override_source or SheetSource.NONE)
        elif req.awa_rad is not None:
            self.command = self.controller.command(req.tws_mps, req.twa_rad, req.awa_rad, req.desired_twa_rad,
                                                   assist=req.assist)
        if req.stamp_s is None:
            return self.command
        if req.override_source == SheetSource.DONE:  # finished: the spinnaker comes down, no more decisions
            if self.sail_sets is not None:
                self.sail_set = self.sail_sets.force(req.stamp_s, UPWIND)
            return self.command
        if req.tws_mps is None or req.twa_rad is None:
            return self.command
        if self.sail_sets is not None:
            self.sail_set = self.sail_sets.update(req.stamp_s, req.tws_mps, req.twa_rad)
        if self.reefs is not None:
            self.reef = (self.reefs.force(req.stamp_s, FULL_HOIST) if self.sail_set == SPINNAKER
                         else self.reefs.update(req.stamp_s, req.tws_mps, req.twa_rad))
        return self.command
