"""Detect a diverging integration and say when, in what state and which input is most likely at fault.

Both engines (the in-process engine and sim_node) call :meth:`DivergenceGuard.check` after every
physics step. The check is a compiled loop comparing the state with fixed bounds (``bench/validation.py``
measures its cost per step), and it catches NaN and infinities too (they fail every comparison).
The bounds are far beyond anything a sailboat does, so that no valid run trips them while an
exploding integration does within a few steps:

- position within :data:`MAX_POSITION_M` of the origin (``enu_to_latlon`` stays meaningful);
- speed through the water, each body axis, at most :data:`MAX_SPEED_MPS` (three times the
  sailing speed record; in a 60 m/s wind the model's 8 m keelboat reaches about 38 m/s);
- yaw and roll rates at most :data:`MAX_RATE_RADPS`;
- heel at most :data:`MAX_HEEL_RAD` (rolled right over: the 4-DOF model means nothing past it).

:class:`DivergenceError` (a :class:`~sail_sim.errors.SimulatorError`, so exit code 2 at the CLI
and in ``spin_node``) names the simulated time, the first value out of bounds, the whole state,
the inputs, and the input most likely at fault: an environment value outside its plausible range
(built in code, past the loader), else a physics step longer than the default, else the boat.
No rclpy import.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sail_sim import kernel_cache
from sail_sim import model as m
from sail_sim.env_config import MAX_CURRENT_MPS, MAX_WAVE_HEIGHT_M, MAX_WIND_MPS
from sail_sim.errors import SimulatorError
from sail_sim.jit import njit

MAX_POSITION_M = 1.0e7
"""Largest distance from the map origin along east or north, m."""
MAX_SPEED_MPS = 100.0
"""Largest speed through the water along a body axis, m/s."""
MAX_RATE_RADPS = 50.0
"""Largest yaw or roll rate, rad/s (about 8 turns a second)."""
MAX_HEEL_RAD = math.pi
"""Largest heel, rad."""
MAX_YAW_RAD = 2.0 * math.pi
"""The yaw is wrapped to [-pi, pi) by the integrator: anything else is a broken state."""
DEFAULT_DT_S = 0.05
"""The simulator's default step, s; a longer one is the first suspect when a run diverges."""

BOUNDS = np.array([MAX_POSITION_M, MAX_POSITION_M, MAX_YAW_RAD, MAX_SPEED_MPS, MAX_SPEED_MPS, MAX_RATE_RADPS,
                   MAX_HEEL_RAD, MAX_RATE_RADPS])
"""Absolute bound of each state component, in the order of :data:`sail_sim.model.STATE_NAMES`."""
assert BOUNDS.shape == (m.NX,)


kernel_cache.ensure_fresh()


@njit(cache=True)
def first_out_of_bounds(state: np.ndarray, bounds: np.ndarray) -> int:
    """Flat index ``boat * NX + component`` of the first value not within ``+-bounds`` (NaN included), or -1."""
    n, nx = state.shape
    for i in range(n):
        for j in range(nx):
            if not abs(state[i, j]) <= bounds[j]:
                return int(i * nx + j)
    return -1


class DivergenceError(SimulatorError):
    """The integration diverged: a state value is not finite or beyond a physical bound."""


class DivergenceGuard:
    """Checks the state of ``sim`` (a :class:`sail_sim.simulator.Simulator`) after each step.

    ``boat_source`` names the boat file in messages.
    """

    __slots__ = ("boat_source", "sim")

    def __init__(self, sim: Any, boat_source: str = "") -> None:
        self.sim = sim
        self.boat_source = boat_source or getattr(sim.boat, "source_path", "") or sim.boat.name

    def check(self) -> None:
        """Raise :class:`DivergenceError` if any boat's state is non-finite or out of bounds."""
        k = int(first_out_of_bounds(self.sim.state, BOUNDS))
        if k >= 0:
            raise DivergenceError(self.describe(k))

    def describe(self, k: int) -> str:
        """The message for flat state index ``k``: time, the bad value, the state, the inputs, the culprit."""
        sim = self.sim
        st = np.asarray(sim.state)
        boat_i, col = divmod(k, st.shape[1])
        name = m.STATE_NAMES[col]
        value = float(st[boat_i, col])
        state = ", ".join(f"{n}={_num(float(v))}" for n, v in zip(m.STATE_NAMES, st[boat_i], strict=True))
        inputs, culprit = self._inputs(boat_i)
        where = f" (boat {boat_i})" if st.shape[0] > 1 else ""
        return (f"the simulation diverged at t = {sim.t_s:.3f} s{where}: {name} = {_num(value)} is "
                f"{'not finite' if not math.isfinite(value) else f'beyond +-{_num(float(BOUNDS[col]))}'}; "
                f"state: {state}; inputs: {inputs}; most likely at fault: {culprit}")

    def _inputs(self, i: int) -> tuple[str, str]:
        sim = self.sim
        with np.errstate(all="ignore"):
            try:
                w, c = sim._env_now()
                wind = float(np.hypot(*w[i]))
                cur = float(np.hypot(*c[i]))
            except Exception:  # the environment itself cannot be sampled at a broken position
                wind = cur = math.nan
        wave = float(getattr(sim.env.wave, "height_m", 0.0))
        dt = float(sim.dt_s)
        rud = float(sim._cmd_r[i])
        sheet = float(sim._cmd_s[i])
        text = (f"wind {_num(wind)} m/s, current {_num(cur)} m/s, wave height {_num(wave)} m, dt_s {dt:g} s, "
                f"rudder command {_num(rud)} rad, sheet command {_num(sheet)} rad, boat {self.boat_source}")
        if wind > MAX_WIND_MPS:
            culprit = f"the wind ({_num(wind)} m/s; plausible: at most {MAX_WIND_MPS:g} m/s)"
        elif cur > MAX_CURRENT_MPS:
            culprit = f"the current ({_num(cur)} m/s; plausible: at most {MAX_CURRENT_MPS:g} m/s)"
        elif wave > MAX_WAVE_HEIGHT_M:
            culprit = f"the waves ({_num(wave)} m high; plausible: at most {MAX_WAVE_HEIGHT_M:g} m)"
        elif dt > DEFAULT_DT_S:
            culprit = (f"dt_s, the physics step ({dt:g} s): too long for this boat in this wind; "
                       f"try the default {DEFAULT_DT_S:g} s")
        else:
            culprit = f"the boat parameters ({self.boat_source})"
        return text, culprit


def _num(x: float) -> str:
    return f"{x:.6g}"
