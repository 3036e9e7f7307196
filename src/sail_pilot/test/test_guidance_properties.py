"""Properties of every strategy over random situations: never steer into the no-go zone, mirror symmetry."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from sail_msgs_py.frames import wrap_pi
from sail_pilot.guidance import Situation, get_strategy
from sail_pilot.waypoints import Mark

NO_GO = {"sealeon": math.radians(45.0), "alves": math.radians(60.0), "layline": math.radians(45.0)}

coord = st.floats(-2000.0, 2000.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False, exclude_max=True)
situations = st.builds(
    lambda e, n, yaw, wind, me, mn, sog: Situation(0.0, e, n, yaw, sog, yaw, wind, 5.0, Mark(me, mn, 25.0),
                                                   (0.0, 0.0)),
    coord, coord, angle, angle, coord, coord, st.floats(0.5, 3.0),
)


@settings(max_examples=300, deadline=None)
@given(sit=situations, name=st.sampled_from(sorted(NO_GO)))
def test_no_strategy_steers_into_the_wind(sit: Situation, name: str) -> None:
    if sit.distance_m < 1.0:
        return
    d = get_strategy(name).decide(sit)
    assert abs(sit.twa_of(d.desired_yaw_enu_rad)) >= NO_GO[name] - 1e-9, (name, d)
    assert -math.pi <= d.desired_yaw_enu_rad < math.pi


def _mirror(sit: Situation) -> Situation:
    """Reflect the world across the north axis (east -> -east): yaws map to pi - yaw."""
    m = sit.target
    return Situation(sit.stamp_s, -sit.east_m, sit.north_m, wrap_pi(math.pi - sit.yaw_enu_rad), sit.sog_mps,
                     wrap_pi(math.pi - sit.cog_enu_rad), wrap_pi(math.pi - sit.wind_from_enu_rad), sit.tws_mps,
                     Mark(-m.east_m, m.north_m, m.radius_m), (-sit.leg_start[0], sit.leg_start[1]))


@settings(max_examples=300, deadline=None)
@given(sit=situations, name=st.sampled_from(sorted(NO_GO)))
def test_decisions_are_mirror_symmetric(sit: Situation, name: str) -> None:
    if sit.distance_m < 1.0 or abs(sit.twa_rad) < 1e-3 or abs(abs(sit.twa_rad) - math.pi) < 1e-3:
        return  # exactly head to wind or dead astern, the side is a convention
    twa_b = sit.twa_of(sit.bearing_rad)
    if min(abs(twa_b), abs(abs(twa_b) - math.pi)) < 1e-3 or abs(sit.along_to_go_m) < 1e-6 \
            or abs(abs(sit.twa_rad) + abs(twa_b) - math.pi) < 1e-3:
        return  # on a boundary (the wind axis, the mark's perpendicular, a 180 deg turn) rounding picks
    d = get_strategy(name).decide(sit)
    dm = get_strategy(name).decide(_mirror(sit))
    assert dm.mode == d.mode
    assert abs(wrap_pi(dm.desired_yaw_enu_rad - (math.pi - d.desired_yaw_enu_rad))) < 1e-6
