"""TruthSample: world-frame construction and the mapping from the simulator's outputs."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from sail_msgs_py import msgconv
from sail_msgs_py.frames import world_enu_to_body
from sail_sim.sensors import SensorError, TruthSample
from sail_sim.sensors.truth import published_truth, truth_from_odometry, truth_from_sim_outputs


def test_from_world_splits_water_and_ground_velocity() -> None:
    # bow north, 2 m/s through the water to the north, current 0.5 m/s to the east
    t = TruthSample.from_world(1.0, 5.0, 6.0, math.pi / 2, (0.0, 2.0), current_enu_mps=(0.5, 0.0),
                               true_wind_enu_mps=(0.0, -4.0), yaw_rate_radps=0.1)
    assert (t.u_water_mps, t.v_water_mps) == pytest.approx((2.0, 0.0))
    assert (t.u_ground_mps, t.v_ground_mps) == pytest.approx((2.0, -0.5))  # the current sets to starboard
    assert t.vel_ground_enu_mps == pytest.approx((0.5, 2.0))
    assert t.sog_mps == pytest.approx(math.hypot(0.5, 2.0)) and t.yaw_rate_radps == 0.1


def _outputs(n: int = 2) -> SimpleNamespace:
    a = np.arange(n, dtype=float)
    return SimpleNamespace(
        t_s=12.5, east_m=10 + a, north_m=20 + a, yaw_enu_rad=0.3 + a, u_water_mps=2 + a, v_water_mps=0.1 + a,
        u_ground_mps=2.2 + a, v_ground_mps=0.05 + a, r_radps=0.01 + a, heel_rad=0.2 + a, p_radps=0.02 + a,
        accel_body_mps2=np.stack([0.3 + a, -0.1 + a], axis=1), true_wind_enu_mps=np.stack([1 + a, -5 + a], axis=1),
        current_enu_mps=np.stack([0.2 + a, 0.1 + a], axis=1),
    )


def test_truth_from_sim_outputs_maps_every_field_of_boat_i() -> None:
    t = truth_from_sim_outputs(_outputs(), 1)
    assert (t.t_s, t.east_m, t.north_m) == (12.5, 11.0, 21.0) and t.yaw_enu_rad == pytest.approx(1.3, abs=1e-12)
    # through the water = over ground less the current (ENU (1.2, 1.1) in body axes at yaw 1.3): what a node
    # rebuilds from /sim/odom and /sim/current
    cu, cv = world_enu_to_body(1.2, 1.1, t.yaw_enu_rad)
    assert (t.u_water_mps, t.v_water_mps, t.u_ground_mps, t.v_ground_mps) == pytest.approx((3.2 - cu, 1.05 - cv,
                                                                                             3.2, 1.05))
    assert (t.yaw_rate_radps, t.roll_rad, t.roll_rate_radps, t.pitch_rad) == pytest.approx((1.01, 1.2, 1.02, 0.0))
    assert t.accel_flu_mps2 == pytest.approx((1.3, 0.9, 0.0))
    assert t.true_wind_enu_mps == (2.0, -4.0) and t.current_enu_mps == pytest.approx((1.2, 1.1))
    assert truth_from_sim_outputs(_outputs(), 0, t_s=99.0).t_s == 99.0


def test_the_engines_share_one_truth_builder_bit_for_bit() -> None:
    """The in-process engine's truth equals what a sensor node rebuilds from the published messages."""
    pub = published_truth(_outputs(), 1)
    odom = msgconv.odom_state_from_msg(msgconv.odom_msg(pub.odom))
    accel = msgconv.accel_msg(odom.t_s, *pub.accel_flu_mps2).accel.linear
    wind = msgconv.vector3_stamped_msg(odom.t_s, *pub.true_wind_enu_mps).vector
    cur = msgconv.vector3_stamped_msg(odom.t_s, *pub.current_enu_mps).vector
    node = truth_from_odometry(odom, (accel.x, accel.y), (wind.x, wind.y), (cur.x, cur.y))
    assert node == truth_from_sim_outputs(_outputs(), 1)


def test_truth_from_bad_outputs() -> None:
    with pytest.raises(SensorError, match=r"no boat 5"):
        truth_from_sim_outputs(_outputs(2), 5)
    with pytest.raises(SensorError, match=r"is not a SimOutputs"):
        truth_from_sim_outputs(SimpleNamespace(t_s=0.0), 0)


def test_published_truth_of_a_simulator_row_equals_published_truth_of_its_outputs() -> None:
    """A host that reads the output row itself (the in-process engine) gets the same bits as from SimOutputs."""
    import sail_sim.observables as ob
    from sail_sim.boat import load_boat
    from sail_sim.environment import environment_from_config
    from sail_sim.sensors.truth import published_truth_of
    from sail_sim.simulator import Simulator

    cfg = {"wind": {"from_deg": 40.0, "speed_mps": 6.0, "gusts": {"speed_sigma_mps": 0.8}},
           "current": {"to_deg": 45.0, "speed_mps": 0.2}, "waves": {"height_m": 0.3, "period_s": 3.5, "from_deg": 40.0}}
    sim = Simulator(load_boat("first_class_8"), environment_from_config(cfg, seed=2), n_boats=3)
    sim.reset(yaw_enu_rad=np.array([0.1, 1.0, 2.5]), u_mps=np.array([1.0, 2.0, 3.0]))
    sim.advance(37, np.array([0.05, -0.1, 0.2]), np.array([0.3, 0.6, 0.9]))
    out, rows = sim.outputs(), sim.outputs_array()
    for i in range(3):
        v = rows[i].tolist()
        got = published_truth_of(4.25, v[ob.C_E], v[ob.C_N], v[ob.C_HEEL], v[ob.C_YAW], v[ob.C_UG], v[ob.C_VG],
                                 v[ob.C_P], v[ob.C_R], v[ob.C_AX:ob.C_AY + 1], v[ob.C_WE:ob.C_WN + 1],
                                 v[ob.C_CE:ob.C_CN + 1])
        want = published_truth(out, i, 4.25)
        assert repr(got) == repr(want)
        assert got.odom.east_m == float(out.east_m[i]) != published_truth(out, (i + 1) % 3, 4.25).odom.east_m
