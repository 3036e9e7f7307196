"""The calls the ahead-of-time build is made for: every way Python code of sail_sim calls a kernel.

:func:`run` drives the public API (the simulator with each kind of environment, one boat and a
batch, stepping, advancing with and without recording, sail changes and reefs, the force and
observable passes, the field sampler, the model parameters of every preset boat and both VPP
methods on one cell) so that the build (:mod:`sail_sim.aot.build`) sees the argument types of each
kernel called from Python. A call it misses still works: it goes to numba's JIT (and imports numba),
which ``tests/test_aot_commands.py`` shows for the commands it runs.
"""

from __future__ import annotations

import math

import numpy as np

ALL_FORCES = {
    "wind": {"from_deg": 20.0, "speed_mps": 6.0,
             "gusts": {"speed_sigma_mps": 0.8, "speed_tau_s": 20.0, "dir_sigma_deg": 8.0, "dir_tau_s": 60.0}},
    "current": {"to_deg": 90.0, "speed_mps": 0.3},
    "waves": {"height_m": 0.3, "period_s": 3.5, "from_deg": 10.0},
}
PLAIN = {"wind": {"from_deg": 0.0, "speed_mps": 5.0}}
PRESETS = ("first_class_8", "microtransat_2m4", "robot_1m8")


def _sail(sim: object, n: int) -> None:
    from sail_sim.observables import NO
    from sail_sim.sailplan import SET_SPINNAKER, SET_UPWIND
    from sail_sim.simulator import Simulator

    assert isinstance(sim, Simulator)
    r = np.linspace(-0.1, 0.1, n) if n > 1 else 0.05
    sim.reset(yaw_enu_rad=np.linspace(0.0, 1.0, n) if n > 1 else 0.5, u_mps=1.5)
    sim.warm_up()
    for _ in range(3):
        sim.step(r, 0.6)
    sim.outputs()
    sim.outputs_array()
    sim.forces()
    sim.advance(20, r, 0.5)
    sim.advance(10, r, 0.5, record=(np.empty(10), np.empty((10, n, NO))))
    sim.advance(10, r, 0.5, out=np.empty((n, NO)))
    sim.request_reef(0.5)
    sim.advance(40, 0.02, 0.5)
    for s in (SET_SPINNAKER, SET_UPWIND):
        sim.request_sail_set(s)
        sim.advance(40, 0.0, 0.7)
    sim.run(5, r, 0.4)


def _fields() -> None:
    from sail_sim.fields.grid import FieldGrid, GeoTable
    from sail_sim.fields.sources import FieldCurrent, FieldWind

    geo = GeoTable.build(-5000.0, 5000.0, -5000.0, 5000.0, 45.0, -5.0)
    lat = np.linspace(44.5, 45.5, 5)
    lon = np.linspace(-5.5, -4.5, 5)
    vals = np.ones((2, lat.size, lon.size, 2)) * np.array([3.0, 1.0])
    grid = FieldGrid("workload", ("u", "v"), float(lat[0]), float(lat[1] - lat[0]), float(lon[0]),
                     float(lon[1] - lon[0]), np.array([0.0, 3600.0]), vals, np.datetime64("2026-01-01T00:00"),
                     geo)
    for n in (1, 4):
        e = np.linspace(-100.0, 100.0, n)
        FieldWind(grid).velocity(10.0, e, e)
        FieldCurrent(grid).velocity(10.0, e, e)
        grid.sample_enu(5, e, e, np.empty((n, 2)))


def _simulators() -> None:
    from sail_sim.boat import load_boat
    from sail_sim.environment import environment_from_config
    from sail_sim.simulator import Simulator

    boat = load_boat("first_class_8")
    for cfg in (ALL_FORCES, PLAIN):
        for n in (1, 3):
            _sail(Simulator(boat, environment_from_config(cfg, seed=1), n_boats=n, dt_s=0.05), n)


def _vpp() -> None:
    from sail_sim.boat import load_boat
    from sail_sim.vpp.equilibrium import equilibrium_polar
    from sail_sim.vpp.grid import VppGrid
    from sail_sim.vpp.simulation import simulation_polar

    grid = VppGrid.from_specs(tws_kn="10", twa_deg="90")  # one cell: the types, not the polar
    boat = load_boat("robot_1m8")
    equilibrium_polar(boat, grid)
    simulation_polar(boat, grid)


def _params() -> None:
    from sail_sim.boat import load_boat
    from sail_sim.forces import body_forces, derivatives, true_wind_body
    from sail_sim.model import IU, NX
    from sail_sim.params import model_params

    for name in PRESETS:
        mp = model_params(load_boat(name))
        body_forces(mp, 2.0, 0.1, 0.02, math.radians(5.0), 0.0, 0.05, 0.5, true_wind_body(5.0, math.radians(60.0)))
        state = np.zeros((2, NX))
        state[:, IU] = 1.5
        derivatives(mp, state, 0.0, 0.5, np.array([3.0, 1.0]))


def run() -> None:
    """Every kind of kernel call sail_sim makes from Python, once or a few times (about 15 s as plain Python)."""
    _params()
    _simulators()
    _fields()
    _vpp()
