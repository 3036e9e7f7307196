"""The sheet model and the apparent wind at the sail's centre of effort (body FLU, SI).

Sheet model (SEED_NOTES section 1, *ours*): the command is the sheet limit
``sheet_rad`` in [0, sheet_max_rad], the largest angle the boom may swing from
the centreline; the rig never comes closer than its sheeting angle ``sheet_min``
(:func:`sail_sim.model.controls`). The boom weathervanes: left free it would trail downwind, along
the apparent flow, at ``delta_free = atan2(w_n, -w_x)``; the sheet stops it at
the limit, on the leeward side. When the wind is inside the limit
(``|delta_free| <= sheet``), the sail streams along the flow at zero angle of
attack: it luffs and gives no lift, only its parasitic drag.

Sail angle convention (``sail_rad``, also used for ``/sim/joint_states``): the
boom angle from the aft centreline, positive when the boom is out over the port
(+y, left) side, i.e. when the wind comes from starboard. The rudder uses the same
"trailing edge to +y is positive" rule, which makes a positive rudder turn the boat
to port (DESIGN section 3).

Apparent wind at the centre of effort (CE, at ``x_ce`` forward of the CM and
``h_ce`` up the mast): ``w = W_true - (u_g + r h_ce sin(phi), v_g + r x_ce)`` in the horizontal body
frame (over-ground velocity: the air does not move with the current); in the heeled
sail plane the normal component is ``w_n = cos(phi) (W_y - v_g - r x_ce) + p h_ce``.
"""

from __future__ import annotations

import math

from sail_sim import kernel_cache
from sail_sim.jit import njit

kernel_cache.ensure_fresh()


@njit(cache=True, inline="always")
def boom_angle_rad(flow_x: float, flow_n: float, sheet_rad: float) -> float:
    """Actual boom angle (rad, positive to port) for the apparent flow ``(flow_x, flow_n)`` and sheet limit.

    ``flow`` is the air velocity relative to the boat in the sail plane (where the
    air goes). The boom trails the flow, clipped to ``[-sheet, sheet]``.
    """
    free = math.atan2(flow_n, -flow_x)
    s = abs(sheet_rad)
    if free > s:
        return s
    if free < -s:
        return -s
    return free


@njit(cache=True, inline="always")
def apparent_wind_at_ce(
    wind_x: float, wind_y: float, u_g: float, v_g: float, r: float, p: float, cos_heel: float, sin_heel: float,
    x_ce: float, h_ce: float,
) -> tuple[float, float]:
    """Apparent wind velocity at the CE in the heeled sail plane ``(w_x, w_n)`` (m/s, where the air goes).

    ``wind_x, wind_y``: true wind in horizontal body FLU axes (m/s); ``u_g, v_g``:
    boat velocity over ground in body axes (m/s; the air does not see the current);
    ``r, p``: yaw and roll rates (rad/s); ``x_ce, h_ce``: CE position forward of and
    up the mast from the CM (m). The CE sits at ``(x_ce, -h_ce sin(phi), h_ce cos(phi))``
    and moves with ``(u_g + r h_ce sin(phi), v_g + r x_ce)`` plus ``-p h_ce`` across the sail.
    """
    return wind_x - (u_g + r * h_ce * sin_heel), cos_heel * (wind_y - v_g - r * x_ce) + p * h_ce


def awa_aws(flow_x: float, flow_n: float) -> tuple[float, float]:
    """Apparent wind angle (rad, where it comes FROM, CCW from the bow, + = port) and speed (m/s)."""
    return math.atan2(-flow_n, -flow_x), math.hypot(flow_x, flow_n)
