"""The VPP's physics checks (the issue's list), each asserting numbers on small grids.

The equilibrium method is cheap, so most checks use it on all three presets; the
simulation method is checked against it on a few cells per boat.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sail_msgs_py.frames import knots_to_mps
from sail_sim.boat import load_boat
from sail_sim.vpp.compare import compare
from sail_sim.vpp.equilibrium import equilibrium_polar
from sail_sim.vpp.grid import VppGrid
from sail_sim.vpp.newton import CONVERGED, FAILED, NO_DRIVE
from sail_sim.vpp.simulation import simulation_polar
from sail_sim.vpp.steady import SteadyCriteria

PRESETS = ("first_class_8", "robot_1m8", "microtransat_2m4")


@pytest.fixture(scope="module", params=PRESETS)
def boat(request: pytest.FixtureRequest):
    return load_boat(request.param)


def test_both_methods_agree_within_5_percent(boat, capsys: pytest.CaptureFixture[str]) -> None:
    grid = VppGrid.from_specs(tws_kn="6,12", twa_deg="40,90,150")
    eq = equilibrium_polar(boat, grid)
    sim = simulation_polar(boat, grid)  # the default 10-sheet scan: the robot's speed is bimodal in the sheet
    cmp = compare(eq, sim)
    with capsys.disabled():
        print(f"\n{boat.name}: simulation vs equilibrium: {cmp.summary()}")
    assert cmp.cells_compared == 6
    assert not cmp.converged_in_one_only
    assert cmp.max_abs_deviation < 0.05
    np.testing.assert_array_equal(eq.status, sim.status)


def test_no_drive_below_25_deg_twa(boat) -> None:
    grid = VppGrid.from_specs(tws_kn="4,8,12", twa_deg="0,10,20")
    res = equilibrium_polar(boat, grid)
    assert np.all(res.converged)
    assert np.all(res.speed_mps[:, :2] == 0.0)  # head to wind and 10 deg: no balance with forward speed at all
    np.testing.assert_array_equal(res.status[:, :2], NO_DRIVE)
    assert np.all(res.speed_mps < 0.02 * boat.hull_speed_mps), (
        f"{boat.name}: speeds at TWA 0/10/20 deg (m/s): {res.speed_mps.round(3).tolist()}")


def test_best_upwind_vmg_angle_between_33_and_60_deg(boat) -> None:
    grid = VppGrid.from_specs(tws_kn="4,8,12,16", twa_deg="25:90:2.5")
    res = equilibrium_polar(boat, grid)
    angles = np.degrees([v.upwind_twa_rad for v in res.vmg()])
    assert np.all((angles > 33.0) & (angles < 60.0)), angles
    for v in res.vmg():  # the VMG really is the best on the grid
        j = int(np.nanargmax(np.where(grid.twa_rad < math.pi / 2, res.speed_mps[list(grid.tws_mps).index(v.tws_mps)]
                                       * np.cos(grid.twa_rad), -np.inf)))
        assert abs(v.upwind_twa_rad - grid.twa_rad[j]) <= math.radians(2.5) + 1e-9


@pytest.mark.parametrize("name", ["first_class_8", "robot_1m8", "microtransat_2m4"])
def test_best_upwind_vmg_angle_in_20_kn(name: str) -> None:
    """The same check in a breeze (the rig's sheeting angle keeps the small robots from pointing too high)."""
    grid = VppGrid.from_specs(tws_kn="20", twa_deg="20:70:2.5")
    angle = math.degrees(equilibrium_polar(load_boat(name), grid).vmg()[0].upwind_twa_rad)
    assert 33.0 < angle < 60.0, f"{name}: best upwind VMG at {angle:.1f} deg in 20 kn"


def test_speed_under_1_3_hull_speed_up_to_12_kn_and_monotone_in_wind(boat) -> None:
    grid = VppGrid.from_specs(tws_kn="4:12:2", twa_deg="30:180:15")
    res = equilibrium_polar(boat, grid)
    assert res.n_failed == 0
    assert np.nanmax(res.speed_mps) < 1.3 * boat.hull_speed_mps
    cols = (grid.twa_deg >= 60.0 - 1e-6) & (grid.twa_deg <= 150.0 + 1e-6)
    assert np.count_nonzero(cols) == 7
    rise = np.diff(res.speed_mps[:, cols], axis=0)
    assert np.all(rise > 0.0), f"{boat.name}: speed falls with rising wind: {rise.round(4).tolist()}"


def test_port_and_starboard_give_the_same_polar(boat) -> None:
    grid = VppGrid.from_specs(tws_kn="5,11", twa_deg="35,75,110,170,180")
    port = equilibrium_polar(boat, grid, tack="port")
    stbd = equilibrium_polar(boat, grid, tack="starboard")
    np.testing.assert_allclose(stbd.speed_mps, port.speed_mps, rtol=1e-6)
    np.testing.assert_allclose(stbd.sheet_rad, port.sheet_rad, atol=1e-3)
    for name in ("heel_rad", "leeway_rad", "rudder_rad"):
        np.testing.assert_allclose(getattr(stbd, name), -getattr(port, name), atol=1e-5)
    assert np.all(port.heel_rad[port.speed_mps > 0] >= -1e-3)  # port tack heels to starboard
    assert np.all(port.leeway_rad[port.speed_mps > 0] < 1e-3)  # and drifts to starboard


def test_simulation_port_and_starboard_agree() -> None:
    boat = load_boat("robot_1m8")
    grid = VppGrid.from_specs(tws_kn="8", twa_deg="50,120")
    port = simulation_polar(boat, grid, n_scan=5, tack="port")
    stbd = simulation_polar(boat, grid, n_scan=5, tack="starboard")
    np.testing.assert_allclose(stbd.speed_mps, port.speed_mps, rtol=2e-3)
    np.testing.assert_allclose(stbd.heel_rad, -port.heel_rad, atol=2e-3)


def test_cells_that_cannot_balance_are_reported_not_converged() -> None:
    """A rudder locked at 0 cannot balance the yaw moment on a reach: failed, NaN, never a silent zero."""
    fc8 = load_boat("first_class_8")
    weak = dataclasses.replace(fc8, rudder=dataclasses.replace(fc8.rudder, limit_rad=0.0))
    grid = VppGrid(np.array([knots_to_mps(16.0)]), np.radians([40.0, 90.0, 180.0]))
    res = equilibrium_polar(weak, grid)
    assert res.status[0, 1] == FAILED
    assert math.isnan(res.speed_mps[0, 1]) and not res.converged[0, 1]
    assert all(math.isnan(getattr(res, f)[0, 1]) for f in ("sheet_rad", "heel_rad", "leeway_rad", "rudder_rad"))
    ok = res.status == CONVERGED
    assert np.all(np.abs(res.rudder_rad[ok]) <= 1e-9)
    # a simulation given too little time to settle: every cell failed, NaN, not zero
    sim = simulation_polar(fc8, grid, n_scan=4, crit=SteadyCriteria(max_time_s=4.0))
    assert np.all(sim.status == FAILED) and np.all(np.isnan(sim.speed_mps)) and not np.any(sim.converged)


def test_the_simulation_polar_on_two_threads_is_the_serial_one_bit_for_bit(monkeypatch: pytest.MonkeyPatch) -> None:
    """threads=2 steps each batch of at least 128 boats on two threads: the same polar, every field."""
    from sail_sim.vpp import steady

    used: list[int] = []

    class Counted(steady.Simulator):  # the real simulator; it only notes how many threads each batch used
        def __init__(self, *args: object, **kwargs: object) -> None:
            super().__init__(*args, **kwargs)  # type: ignore[arg-type]
            used.append(self.step_threads)

    monkeypatch.setattr(steady, "Simulator", Counted)
    boat = load_boat("robot_1m8")
    grid = VppGrid(knots_to_mps(np.array([6.0, 12.0])), np.radians(np.linspace(40.0, 175.0, 16)))
    serial = simulation_polar(boat, grid, n_scan=4)
    assert set(used) == {1}
    threaded = simulation_polar(boat, grid, n_scan=4, threads=2)  # the scan: 2 x 16 cells x 4 sheets = 128 boats
    assert used[len(used) // 2] == 2 and 1 in used[len(used) // 2:]  # the scan on 2 threads, small batches on 1
    assert np.count_nonzero(serial.converged) >= 24
    for f in ("speed_mps", "sheet_rad", "heel_rad", "leeway_rad", "rudder_rad", "status"):
        assert getattr(threaded, f).tobytes() == getattr(serial, f).tobytes(), f
    assert threaded.info["steps"] == serial.info["steps"]
