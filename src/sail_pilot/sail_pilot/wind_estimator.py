"""True wind from the vane's apparent wind, the compass heading and the GPS velocity, filtered.

Frames: the vane gives the apparent wind in the body frame FLU (``awa_rad`` is
where the wind comes FROM, counter-clockwise from the bow; see
:mod:`sail_msgs_py.readings`). The apparent *air velocity* (where the air goes)
is rotated into ENU by the compass yaw, and the boat's velocity over ground is
added back::

    wind_enu = R(yaw) * apparent_air_velocity_flu + v_ground_enu

That is the wind over the ground (with a current, the wind relative to the
water differs by the current; a pilot steering over ground wants this one).
The velocity vector, not the angle, is low-pass filtered (first order, time
constant ``time_constant_s``), so the filter has no wrap-around problem.

With ``source="apparent"`` the apparent wind is passed on as if it were the true
wind (its direction made absolute with the heading), which is what paper 2
compares the true wind against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sail_msgs_py.fastinit import fast_frozen_init
from sail_msgs_py.frames import body_to_world_enu, enu_to_wind_from_deg, wrap_pi
from sail_msgs_py.readings import WindReading
from sail_pilot.config import WindEstimatorConfig


@fast_frozen_init
@dataclass(frozen=True, slots=True)
class WindEstimate:
    """The wind the guidance uses: an ENU velocity (where the air goes), m/s, plus its source."""

    stamp_s: float
    ve_mps: float
    vn_mps: float
    source: str
    awa_rad: float
    """The last raw apparent wind angle from the vane (FLU, from, CCW), rad."""
    aws_mps: float
    _from_enu_rad: float | None = field(default=None, init=False, repr=False, compare=False)

    @property
    def speed_mps(self) -> float:
        return math.hypot(self.ve_mps, self.vn_mps)

    @property
    def from_enu_rad(self) -> float:
        """The direction the wind comes FROM, as an ENU yaw (CCW from east), rad (computed once: guidance
        asks for it several times an estimate)."""
        d = self._from_enu_rad
        if d is None:
            d = wrap_pi(math.atan2(-self.vn_mps, -self.ve_mps))
            object.__setattr__(self, "_from_enu_rad", d)
        return d

    @property
    def from_deg(self) -> float:
        """Meteorological direction (deg clockwise from north the wind comes from), for logs and plots."""
        return float(enu_to_wind_from_deg(self.ve_mps, self.vn_mps)[0])

    def twa_rad(self, yaw_enu_rad: float) -> float:
        """True wind angle for a boat heading ``yaw_enu_rad``: where the wind comes from, CCW from the bow.

        Positive = wind over the port side (port tack); 0 = head to wind; +-pi = dead astern.
        """
        return wrap_pi(self.from_enu_rad - yaw_enu_rad)


class WindEstimator:
    """Turns vane readings into :class:`WindEstimate` values (see the module docstring)."""

    def __init__(self, config: WindEstimatorConfig | None = None) -> None:
        self.config = config or WindEstimatorConfig()
        self.estimate: WindEstimate | None = None

    def reset(self) -> None:
        self.estimate = None

    def update(self, wind: WindReading, yaw_enu_rad: float,
               ground_velocity_enu_mps: tuple[float, float] | None = None,
               ground_velocity_stamp_s: float | None = None) -> WindEstimate:
        """Fold in one vane reading; ``ground_velocity_enu_mps`` is the GPS (east, north) velocity, m/s.

        A GPS velocity older than ``max_gps_age_s`` (by ``ground_velocity_stamp_s``) is ignored.
        """
        vx, vy = wind.velocity_flu_mps
        ae, an = body_to_world_enu(vx, vy, yaw_enu_rad)
        ve, vn = float(ae), float(an)
        if self.config.source == "true" and ground_velocity_enu_mps is not None:
            fresh = ground_velocity_stamp_s is None or wind.stamp_s - ground_velocity_stamp_s <= \
                self.config.max_gps_age_s
            if fresh:
                ve += ground_velocity_enu_mps[0]
                vn += ground_velocity_enu_mps[1]
        prev = self.estimate
        tau = self.config.time_constant_s
        if prev is not None and tau > 0.0:
            dt = wind.stamp_s - prev.stamp_s
            a = 1.0 - math.exp(-dt / tau) if dt > 0.0 else 0.0
            ve = prev.ve_mps + a * (ve - prev.ve_mps)
            vn = prev.vn_mps + a * (vn - prev.vn_mps)
        self.estimate = WindEstimate(wind.stamp_s, ve, vn, self.config.source, wind.awa_rad, wind.aws_mps)
        return self.estimate
