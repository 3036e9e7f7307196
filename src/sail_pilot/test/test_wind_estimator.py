"""True wind from apparent wind, heading and GPS velocity; filtering; the apparent-wind option."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sail_msgs_py.frames import wind_from_deg_to_enu, world_enu_to_body
from sail_msgs_py.readings import WindReading
from sail_pilot.config import WindEstimatorConfig
from sail_pilot.wind_estimator import WindEstimator


def _vane(stamp_s: float, true_enu, boat_enu, yaw_enu_rad: float) -> WindReading:
    """What a perfect vane reads: the apparent air velocity (true - boat) in FLU."""
    ae, an = true_enu[0] - boat_enu[0], true_enu[1] - boat_enu[1]
    bx, by = world_enu_to_body(ae, an, yaw_enu_rad)
    return WindReading.from_velocity_flu(stamp_s, float(bx), float(by))


def test_true_wind_is_recovered_for_any_heading_and_boat_velocity() -> None:
    rng = np.random.default_rng(3)
    est = WindEstimator(WindEstimatorConfig(time_constant_s=0.0))
    for k in range(200):
        from_deg, tws = rng.uniform(0, 360), rng.uniform(0.5, 15)
        true = wind_from_deg_to_enu(from_deg, tws)
        yaw = rng.uniform(-math.pi, math.pi)
        sog, cog = rng.uniform(0, 4), yaw + rng.uniform(-0.3, 0.3)  # leeway and current
        boat = (sog * math.cos(cog), sog * math.sin(cog))
        w = est.update(_vane(float(k), true, boat, yaw), yaw, boat)
        assert w.ve_mps == pytest.approx(true[0], abs=1e-9) and w.vn_mps == pytest.approx(true[1], abs=1e-9)
        assert w.speed_mps == pytest.approx(tws)
        assert w.from_deg == pytest.approx(from_deg % 360.0, abs=1e-6)


def test_head_to_wind_gives_zero_twa_and_port_wind_is_positive() -> None:
    est = WindEstimator(WindEstimatorConfig(time_constant_s=0.0))
    true = (0.0, -5.0)  # a wind from the north, blowing south
    w = est.update(_vane(0.0, true, (0.0, 2.0), math.pi / 2), math.pi / 2, (0.0, 2.0))
    assert w.aws_mps == pytest.approx(7.0) and w.awa_rad == pytest.approx(0.0)
    assert w.from_enu_rad == pytest.approx(math.pi / 2)
    assert w.twa_rad(math.pi / 2) == pytest.approx(0.0)
    # heading north-east (yaw 45 deg): the north wind comes over the port bow (+45 deg)
    assert w.twa_rad(math.pi / 4) == pytest.approx(math.pi / 4)


def test_apparent_source_passes_the_apparent_wind_on() -> None:
    est = WindEstimator(WindEstimatorConfig(source="apparent", time_constant_s=0.0))
    w = est.update(_vane(0.0, (0.0, -5.0), (0.0, 2.0), math.pi / 2), math.pi / 2, (0.0, 2.0))
    assert w.source == "apparent" and w.speed_mps == pytest.approx(7.0)
    # abeam: true wind from the north, boat sailing east at 3 m/s: apparent comes from further forward
    w = est.update(_vane(1.0, (0.0, -5.0), (3.0, 0.0), 0.0), 0.0, (3.0, 0.0))
    assert math.degrees(w.twa_rad(0.0)) == pytest.approx(math.degrees(math.atan2(5.0, 3.0)))


def test_filter_time_constant_and_stale_gps() -> None:
    est = WindEstimator(WindEstimatorConfig(time_constant_s=10.0, max_gps_age_s=20.0))
    yaw = 0.0
    est.update(_vane(0.0, (0.0, -5.0), (0.0, 0.0), yaw), yaw, (0.0, 0.0), 0.0)
    # the wind steps to (0, -10); vane readings every 1 s for 10 s
    for k in range(1, 11):
        w = est.update(_vane(float(k), (0.0, -10.0), (0.0, 0.0), yaw), yaw, (0.0, 0.0), float(k))
    assert w.vn_mps == pytest.approx(-5.0 - 5.0 * (1.0 - math.exp(-1.0)), abs=1e-9)  # 63 % after one tau
    est2 = WindEstimator(WindEstimatorConfig(time_constant_s=0.0, max_gps_age_s=20.0))
    # the GPS velocity is 25 s old: it is not added back, the estimate is the apparent wind
    w = est2.update(_vane(30.0, (0.0, -5.0), (2.0, 0.0), yaw), yaw, (2.0, 0.0), 5.0)
    assert (w.ve_mps, w.vn_mps) == pytest.approx((-2.0, -5.0))


def test_estimate_remembers_its_direction_and_it_is_no_field() -> None:
    from dataclasses import replace

    from sail_msgs_py.frames import wrap_pi
    from sail_pilot.wind_estimator import WindEstimate

    a = WindEstimate(1.0, -3.0, 4.0, "vane", 0.5, 5.0)
    want = wrap_pi(math.atan2(-4.0, 3.0))
    assert a.from_enu_rad == want and a.from_enu_rad == want  # computed, then remembered
    b = WindEstimate(1.0, -3.0, 4.0, "vane", 0.5, 5.0)
    assert a == b and repr(a) == repr(b) and "_from" not in repr(a)
    c = replace(a, ve_mps=3.0)  # a copy with another velocity computes its own direction
    assert c.from_enu_rad == wrap_pi(math.atan2(-4.0, -3.0)) != a.from_enu_rad
