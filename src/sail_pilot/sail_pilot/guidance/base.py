"""The guidance strategy protocol, the situation it sees, its decision, and the registry.

A strategy turns a :class:`Situation` (position, heading, velocity, wind, the
active mark and its leg, all ENU metres and radians) into a :class:`Decision`
(desired ENU yaw, mode string, and whether that is a tack or a jibe). The host
calls :meth:`GuidanceStrategy.decide` on each course-selection task run, and
:meth:`GuidanceStrategy.monitor` on each fast tick (the rudder task): a
strategy that reacts between course selections (a band edge, a layline, a
stuck boat) returns a new decision there, the SeaLeon returns None.

Strategies are chosen by name through the registry (:func:`get_strategy`,
:func:`available_strategies`); modules register themselves with
:func:`register_strategy`. There is no if-chain on names anywhere.

Angles: ``wind_from_enu_rad`` is the direction the wind comes FROM (ENU yaw).
The true wind angle of a heading ``h`` is ``twa = wrap_pi(wind_from - h)``:
positive with the wind over the port side (port tack), 0 head to wind, +-pi dead
astern (as ``awa_rad`` in :mod:`sail_msgs_py.readings`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.frames import wrap_pi
from sail_pilot.errors import UnknownStrategyError
from sail_pilot.modes import Maneuver, Mode
from sail_pilot.polar import Polar
from sail_pilot.validation import Validated, from_mapping
from sail_pilot.waypoints import Mark

MODES: tuple[str, ...] = tuple(m for m in Mode if m is not Mode.MCU)
"""Every mode string a strategy or the pilot may report."""


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class Situation:
    """What guidance knows now (ENU metres, radians, m/s, host seconds)."""

    stamp_s: float
    east_m: float
    north_m: float
    yaw_enu_rad: float
    sog_mps: float
    cog_enu_rad: float
    wind_from_enu_rad: float
    tws_mps: float
    target: Mark
    leg_start: tuple[float, float]
    target_index: int = 0

    def twa_of(self, yaw_enu_rad: float) -> float:
        """True wind angle (rad, + = port tack) of a boat heading ``yaw_enu_rad``."""
        return wrap_pi(self.wind_from_enu_rad - yaw_enu_rad)

    def heading_for_twa(self, twa_rad: float) -> float:
        """The ENU yaw that puts the true wind at ``twa_rad``."""
        return wrap_pi(self.wind_from_enu_rad - twa_rad)

    @property
    def twa_rad(self) -> float:
        """The boat's true wind angle now."""
        return self.twa_of(self.yaw_enu_rad)

    @property
    def bearing_rad(self) -> float:
        """ENU yaw of the direction from the boat to the mark."""
        return math.atan2(self.target.north_m - self.north_m, self.target.east_m - self.east_m)

    @property
    def distance_m(self) -> float:
        return math.hypot(self.target.east_m - self.east_m, self.target.north_m - self.north_m)

    @property
    def leg_yaw_rad(self) -> float:
        """ENU yaw of the leg (leg start to mark); the bearing when the leg has no length."""
        dx, dy = self.target.east_m - self.leg_start[0], self.target.north_m - self.leg_start[1]
        return math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-6 else self.bearing_rad

    @property
    def cross_track_m(self) -> float:
        """Signed distance from the leg line, m: positive LEFT of the leg (CCW side)."""
        a = self.leg_yaw_rad
        dx, dy = self.east_m - self.leg_start[0], self.north_m - self.leg_start[1]
        return -dx * math.sin(a) + dy * math.cos(a)

    @property
    def along_to_go_m(self) -> float:
        """Distance still to go along the leg to the mark's perpendicular, m (< 0 once past it)."""
        a = self.leg_yaw_rad
        dx, dy = self.target.east_m - self.east_m, self.target.north_m - self.north_m
        return dx * math.cos(a) + dy * math.sin(a)

    @property
    def ground_velocity_enu_mps(self) -> tuple[float, float]:
        return self.sog_mps * math.cos(self.cog_enu_rad), self.sog_mps * math.sin(self.cog_enu_rad)


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class Decision:
    """A guidance output: desired heading (ENU yaw, rad), mode, and a maneuver when one starts."""

    desired_yaw_enu_rad: float
    mode: str
    maneuver: str | None = None
    """``"tack"`` or ``"jibe"`` when this decision starts one, else None."""
    reason: str = ""


@runtime_checkable
class GuidanceStrategy(Protocol):
    """What the pilot (or guidance_node) needs of a strategy."""

    name: str

    def decide(self, sit: Situation) -> Decision:
        """Full course selection (the course task)."""
        ...

    def monitor(self, sit: Situation) -> Decision | None:
        """A fast check between course selections; a new decision, or None to keep the current one."""
        ...

    def reset(self) -> None:
        """Forget the state (new mission, new leg list)."""
        ...

    def new_leg(self, stamp_s: float) -> None:
        """A mark was validated (the boat may have been held, stopped, inside its circle)."""
        ...


def side_of(twa_rad: float, default: int = 1) -> int:
    """+1 for port tack (wind over port, twa > 0), -1 for starboard, ``default`` head to wind/dead astern."""
    if twa_rad > 1e-9 and twa_rad < math.pi - 1e-9:
        return 1
    if twa_rad < -1e-9 and twa_rad > -math.pi + 1e-9:
        return -1
    return default


def maneuver_between(from_twa_rad: float, to_twa_rad: float) -> Maneuver | None:
    """``"tack"`` if the shortest turn between two true wind angles crosses head to wind, ``"jibe"`` if it
    crosses dead downwind, None if the boat stays on the same tack."""
    a, b = side_of(from_twa_rad, 0), side_of(to_twa_rad, 0)
    if a == 0 or b == 0 or a == b:
        return None
    return Maneuver.TACK if abs(from_twa_rad) + abs(to_twa_rad) <= math.pi else Maneuver.JIBE


class StrategyBase:
    """Shared bookkeeping: the last decision and the maneuver detection between decisions."""

    name = "base"

    def __init__(self, params: Validated, polar: Polar | None = None) -> None:
        self.params = params
        self.polar = polar
        self.last: Decision | None = None

    def reset(self) -> None:
        self.last = None

    def new_leg(self, stamp_s: float) -> None:
        """Default: nothing to forget at a leg change."""

    def _commit(self, sit: Situation, yaw_enu_rad: float, mode: str, reason: str = "",
                maneuver: str | None = None) -> Decision:
        """Record a decision. ``maneuver=None``: inferred from the previous desired heading (or the actual
        heading before the first decision) under the current wind; ``""``: none; else as given."""
        yaw_enu_rad = wrap_pi(yaw_enu_rad)
        if maneuver == "":  # the caller says: no maneuver
            maneuver = None
        elif maneuver is None:
            ref = self.last.desired_yaw_enu_rad if self.last is not None else sit.yaw_enu_rad
            maneuver = maneuver_between(sit.twa_of(ref), sit.twa_of(yaw_enu_rad))
        self.last = Decision(yaw_enu_rad, mode, maneuver, reason)
        return self.last

    def polar_angle(self, value: float | None, tws_mps: float, which: str, fallback_rad: float) -> float:
        """A parameter angle, else the polar's best VMG angle (``which`` = "upwind"/"downwind"), else the
        fallback."""
        if value is not None:
            return value
        if self.polar is not None:
            fn = self.polar.best_upwind_twa_rad if which == Mode.UPWIND else self.polar.best_downwind_twa_rad
            a = fn(tws_mps)
            if math.isfinite(a):
                return a
        return fallback_rad


# -- registry ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class StrategyEntry:
    name: str
    factory: Callable[[Any, Polar | None], GuidanceStrategy]
    params_cls: type[Validated]
    summary: str


_REGISTRY: dict[str, StrategyEntry] = {}


def register_strategy(name: str, params_cls: type[Validated]) -> Callable[[type[Any]], type[Any]]:
    """Class decorator: register a strategy class ``cls(params, polar)`` under ``name``."""

    def deco(cls: type[Any]) -> type[Any]:
        if name in _REGISTRY:
            raise ValueError(f"guidance strategy {name!r} is registered twice")
        summary = (cls.__doc__ or "").strip().splitlines()[0] if cls.__doc__ else ""
        _REGISTRY[name] = StrategyEntry(name, cls, params_cls, summary)
        cls.name = name
        return cls

    return deco


def available_strategies() -> tuple[str, ...]:
    """The registered strategy names, sorted."""
    return tuple(sorted(_REGISTRY))


def strategy_entry(name: str) -> StrategyEntry:
    """The registry entry for ``name``; :class:`UnknownStrategyError` lists the known names."""
    try:
        return _REGISTRY[name]
    except (KeyError, TypeError):
        raise UnknownStrategyError(path="strategy", value=name,
                                   allowed=f"a known guidance strategy: {', '.join(available_strategies())}") from None


def validate_params(name: str, params: Mapping[str, Any] | Validated | None = None, path: str = "") -> Validated:
    """The strategy's parameter dataclass built from ``params``; errors name ``path`` (default: the
    strategy name) dotted with the field, the value and the range."""
    entry = strategy_entry(name)
    return from_mapping(entry.params_cls, params, path or name)


def get_strategy(name: str, params: Mapping[str, Any] | Validated | None = None,
                 polar: Polar | None = None) -> GuidanceStrategy:
    """A new strategy instance by name, with validated parameters and an optional polar."""
    entry = strategy_entry(name)
    return entry.factory(validate_params(name, params), polar)
