"""Reef as a trim state: the VPP's choice follows physics, the simulator reefs as a ramp, a boat can forbid it."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from sail_sim.boat import load_boat
from sail_sim.environment import Environment
from sail_sim.errors import SimulatorError
from sail_sim.params import model_params
from sail_sim.sailplan import SET_UPWIND
from sail_sim.simulator import Simulator
from sail_sim.vpp.equilibrium import equilibrium_polar
from sail_sim.vpp.grid import VppGrid
from sail_sim.vpp.sail_sets import REEF_MIN_GAIN, best_set_polar, candidates, pick_fastest, reef_levels
from sail_sim.wind import ConstantWind, WindField

KN = 1852.0 / 3600.0


def _no_reef(boat):  # type: ignore[no-untyped-def]
    return dataclasses.replace(boat, sail_plan=dataclasses.replace(boat.sail_plan, reef_min=1.0))


def test_reef_levels_run_from_full_hoist_to_the_boat_files_deepest_reef() -> None:
    fc8 = load_boat("first_class_8")
    assert fc8.sail_plan is not None and fc8.sail_plan.reef_min == pytest.approx(0.6)
    assert reef_levels(fc8) == pytest.approx((1.0, 0.9, 0.8, 0.7, 0.6))
    odd = dataclasses.replace(fc8, sail_plan=dataclasses.replace(fc8.sail_plan, reef_min=0.65))
    assert reef_levels(odd) == pytest.approx((1.0, 0.9, 0.8, 0.7, 0.65))
    assert reef_levels(_no_reef(fc8)) == (1.0,)
    assert candidates(load_boat("robot_1m8")) == ((SET_UPWIND, 1.0),)


def test_a_reef_must_buy_more_than_the_minimum_gain() -> None:
    reefs = np.array([1.0, 0.9, 0.8])
    u = np.array([[2.0, 2.0, 3.0], [2.0 * (1 + REEF_MIN_GAIN / 2), 2.5, -np.inf], [2.0, 2.6, 3.1]])
    # cell 0: 0.9 gains less than the minimum: full hoist; cell 1: 0.8 beats 0.9 by 4 %; cell 2: 0.9 not
    # converged, 0.8 beats full hoist by 3 %
    assert pick_fastest(u, reefs).tolist() == [0, 2, 2]


@pytest.fixture(scope="module")
def fc8_polar():  # type: ignore[no-untyped-def]
    boat = load_boat("first_class_8")
    grid = VppGrid.from_specs(tws_kn="4,8,12,16,20,25", twa_deg="45,60,90")
    return boat, best_set_polar(boat, grid, lambda mp, g: equilibrium_polar(boat, g, mp=mp))


def test_full_sail_in_light_air_and_the_reef_never_shakes_out_as_the_wind_builds(fc8_polar) -> None:
    boat, res = fc8_polar
    reef = np.array(res.info["reef"])
    assert res.converged.all()
    np.testing.assert_array_equal(reef[0], 1.0)                  # 4 kn: every angle under full sail
    assert np.all(np.diff(reef, axis=0) <= 1e-9)                 # non-increasing with TWS at each TWA
    # 25 kn close-hauled: the heeling moment grows as TWS^2 and the righting moment is bounded, so the
    # 7.8 m boat must reef, and reefed it heels less than it would under full sail
    assert reef[-1, 0] < 1.0
    full = equilibrium_polar(boat, VppGrid(res.grid.tws_mps[-1:], res.grid.twa_rad[:1]))
    assert abs(res.heel_rad[-1, 0]) < abs(full.heel_rad[0, 0])
    assert res.speed_mps[-1, 0] > full.speed_mps[0, 0]


def test_a_boat_that_cannot_reef_keeps_full_sail() -> None:
    boat = _no_reef(load_boat("first_class_8"))
    grid = VppGrid.from_specs(tws_kn="25", twa_deg="45")
    res = best_set_polar(boat, grid, lambda mp, g: equilibrium_polar(boat, g, mp=mp))
    assert res.info["reef"] == [[1.0]] and res.info["reef_levels_tried"] == [1.0]
    sim = Simulator(boat)
    assert not sim.request_reef(0.6) and sim.reef == 1.0


def _close_reach(sim: Simulator, seconds: float) -> list[tuple[float, float, float]]:
    """Heading east, the wind 60 deg off the port bow; yaw held by a PD on the rudder, sheet 25 deg."""
    rec = []
    for _ in range(int(seconds / sim.dt_s)):
        sim.step(-1.0 * sim.state[0, 2] - 1.0 * sim.state[0, 5], math.radians(25.0))
        rec.append((sim.t_s, sim.reef, float(sim.state[0, 6])))
    return rec


def test_the_simulator_reefs_as_a_ramp_and_a_reefed_boat_heels_less() -> None:
    boat = load_boat("first_class_8")
    sp = boat.sail_plan
    assert sp is not None
    tws, twa = 20 * KN, math.radians(60.0)
    sim = Simulator(boat, Environment(wind=WindField(ConstantWind(-tws * math.cos(twa), -tws * math.sin(twa)))))
    sim.reset(u_mps=3.0)
    heel_full = abs(_close_reach(sim, 60.0)[-1][2])
    t0 = sim.t_s
    assert sim.request_reef(0.3) and sim.reef_target == pytest.approx(sp.reef_min)  # saturated to the boat
    assert not sim.request_reef(0.3)                                                # a repeat: no change
    rec = _close_reach(sim, sp.reef_time_s + 60.0)
    ramp = [(t, r) for t, r, _ in rec if r > sp.reef_min]
    assert ramp[-1][0] - t0 == pytest.approx(sp.reef_time_s, abs=2 * sim.dt_s)    # the whole ramp takes reef_time
    assert all(b <= a for (_, a), (_, b) in itertools.pairwise(ramp))   # monotone
    assert abs(rec[-1][2]) < heel_full
    with pytest.raises(SimulatorError, match=r"reef 1\.5 is out of range"):
        sim.request_reef(1.5)
    bare = Simulator(model_params(load_boat("robot_1m8")))
    assert not bare.request_reef(0.8) and bare.reef == 1.0
