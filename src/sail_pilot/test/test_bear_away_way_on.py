"""The bear-away assist needs way on: a boat that has lost its speed keeps its sail drawing to steer again.

On the First Class 8 in gusts (layline, corridor tacks) the boat came out of tacks pinched at 25-30 deg
TWA and slow; the assist then eased the sheet right out, the drive went, the rudder lost its grip and
the boat stopped dead there for minutes (issue 13). The guidance stage now asks for the assist only
while the speed over ground is at least ``sail.bear_away_min_speed_fraction`` of the cruising speed.
"""

from __future__ import annotations

import math

from sail_pilot.config import PilotConfig, SailControllerConfig
from sail_pilot.guidance_stage import GuidanceStage
from sail_pilot.waypoints import Mark


def _pinched(toy, cfg: PilotConfig) -> GuidanceStage:  # type: ignore[no-untyped-def]
    run = toy.sail(cfg, [Mark(0.0, 3000.0)], wind_from_deg_enu=90.0, duration_s=30.0)
    g: GuidanceStage = run.pilot.guidance
    assert g.wind_estimate is not None
    g.yaw_enu_rad = g.wind_estimate.from_enu_rad - math.radians(25.0)  # 25 deg off the wind
    return g


def _assist(g: GuidanceStage, sog_mps: float, cruising_mps: float) -> bool:
    g.guard.sog_mps, g.guard.speed_ref_mps = sog_mps, cruising_mps
    desired = g.wind_estimate.from_enu_rad - math.radians(45.0)  # type: ignore[union-attr]  # bear away 20 deg
    return g._sail_request(0.0, None, None, desired).assist


def test_the_assist_waits_for_way_on(toy) -> None:  # type: ignore[no-untyped-def]
    g = _pinched(toy, PilotConfig())
    assert _assist(g, 1.5, 2.0)          # sailing: ease to bear away
    assert not _assist(g, 0.5, 2.0)      # lost its way: keep the drive
    off = _pinched(toy, PilotConfig(sail=SailControllerConfig(bear_away_min_speed_fraction=None)))
    assert _assist(off, 0.5, 2.0)        # the rule switched off: whatever the speed
