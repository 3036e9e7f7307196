"""The :class:`Simulator` facade: N boats of one design in one environment, advanced by batch RK4.

Conventions (DESIGN section 3): world ENU, body FLU, SI, radians. A positive
rudder turns the boat to port and raises the ENU yaw; the sheet command is the
sheet limit in [0, sheet_max] and the physics decides the boom side and angle
(:mod:`sail_sim.sail`). The state is :data:`sail_sim.model.STATE_NAMES` per boat
(velocities relative to the water); :attr:`Simulator.state` exposes it raw.

Usage::

    sim = Simulator(load_boat("first_class_8"), environment_from_config(cfg, seed=1), n_boats=1)
    sim.reset(yaw_enu_rad=0.0, u_mps=2.0)
    for _ in range(1200):
        sim.step(rudder_cmd_rad=0.05, sheet_cmd_rad=0.6)
    out = sim.outputs()          # SimOutputs of (N,) arrays
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from sail_sim import model as m
from sail_sim import observables as ob
from sail_sim.advance import THREADED_MIN_BOATS, check_threads, rk4_advance, threaded
from sail_sim.boat import BoatParams
from sail_sim.current import UniformCurrent
from sail_sim.divergence import BOUNDS, first_out_of_bounds
from sail_sim.environment import Environment
from sail_sim.errors import SimulatorError
from sail_sim.fields.sources import FieldCurrent, FieldWind
from sail_sim.integrator import SCRATCH, rk4_step
from sail_sim.params import ModelParams, model_params
from sail_sim.sailplan import SET_MAIN_ONLY, SET_SPINNAKER, SET_UPWIND
from sail_sim.wind import ConstantWind, apply_gust

_NO_GUSTS = np.zeros(0)
_NO_RECORD = (np.zeros(0), np.zeros((0, 1, ob.NO)))
_NO_LAST = np.zeros((0, ob.NO))


@dataclass(frozen=True)
class SimOutputs:
    """What the simulator shows at time ``t_s``: (N,) arrays unless noted. ENU world, FLU body, SI.

    ``u_water_mps, v_water_mps``: body velocity through the water (what a log
    measures); ``u_ground_mps, v_ground_mps``: body velocity over ground.
    ``awa_rad``: apparent wind at the sail's centre of effort, the direction it
    comes FROM, counter-clockwise from the bow in the FLU frame (+ = port side,
    0 = head to wind, +-pi = dead astern), in [-pi, pi]; ``aws_mps`` its speed.
    ``sail_rad``: actual boom angle from the aft centreline, + = boom out to port.
    ``rudder_rad``: actual rudder angle, + turns to port. ``accel_body_mps2`` (N, 2):
    the kinematic acceleration over ground in body axes, ``(du/dt - r v, dv/dt + r u)``
    (no gravity; an accelerometer adds ``g`` projected by the heel).
    """

    t_s: float
    east_m: np.ndarray
    north_m: np.ndarray
    yaw_enu_rad: np.ndarray
    u_water_mps: np.ndarray
    v_water_mps: np.ndarray
    u_ground_mps: np.ndarray
    v_ground_mps: np.ndarray
    r_radps: np.ndarray
    heel_rad: np.ndarray
    p_radps: np.ndarray
    vel_ground_enu_mps: np.ndarray
    sog_mps: np.ndarray
    cog_enu_rad: np.ndarray
    awa_rad: np.ndarray
    aws_mps: np.ndarray
    sail_rad: np.ndarray
    sheet_rad: np.ndarray
    rudder_rad: np.ndarray
    true_wind_enu_mps: np.ndarray
    current_enu_mps: np.ndarray
    accel_body_mps2: np.ndarray

    def row(self, i: int = 0) -> dict[str, float]:
        """Boat ``i`` as a flat dict of floats (2-vectors split into ``_e``/``_n`` or ``_x``/``_y``)."""
        out: dict[str, float] = {"t_s": float(self.t_s)}
        for f in fields(self):
            if f.name == "t_s":
                continue
            a = getattr(self, f.name)
            if a.ndim == 2:
                sfx = ("x", "y") if f.name.endswith("body_mps2") else ("e", "n")
                out[f"{f.name}_{sfx[0]}"] = float(a[i, 0])
                out[f"{f.name}_{sfx[1]}"] = float(a[i, 1])
            else:
                out[f.name] = float(a[i])
        return out


def _batch(x: np.ndarray | float, n: int, name: str) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.ndim == 0:
        return np.full(n, float(a))
    if a.shape != (n,):
        raise SimulatorError(f"{name} must be a scalar or shape ({n},), got shape {a.shape}")
    return a.astype(float, copy=True)


class Simulator:
    """N boats of one design in one :class:`Environment`, stepped by fixed-step RK4 (default 0.05 s)."""

    compiled_advance: bool = True
    """:meth:`advance` in one compiled call when the environment allows; False: one :meth:`step` at a
    time in Python (the reference the bit-identity tests compare with; engines then step one ``dt``
    per event check too)."""

    def __init__(self, boat: BoatParams | ModelParams, env: Environment | None = None, n_boats: int = 1,
                 dt_s: float = 0.05, threads: int = 1, vector: bool = False) -> None:
        if not (isinstance(n_boats, int) and n_boats >= 1):
            raise SimulatorError(f"n_boats must be an integer >= 1, got {n_boats!r}")
        if not (math.isfinite(dt_s) and 0.0 < dt_s <= 1.0):
            raise SimulatorError(f"dt_s must be in (0, 1] s, got {dt_s!r}")
        self.threads = check_threads(threads)
        """Threads asked for to step the batch's boats (:func:`sail_sim.advance.threaded`; the same bits as 1);
        :attr:`step_threads` says how many it uses."""
        self.step_threads = threads if n_boats >= THREADED_MIN_BOATS else 1
        """Threads the batch steps on: :attr:`threads` for batches of at least
        :data:`sail_sim.advance.THREADED_MIN_BOATS` boats (on numba's JIT, so numba is imported), else 1."""
        if not isinstance(vector, bool):
            raise SimulatorError(f"vector must be True or False, got {vector!r}")
        if vector and self.threads > 1:
            raise SimulatorError(f"vector=True steps the batch on one thread (8 boats an instruction); threads must "
                                 f"be 1 with it, got {threads!r}")
        self.vector = vector
        """Whether the batch steps on the vector kernels (:mod:`sail_sim.vector`: the boats side by side in
        SIMD registers, several times faster; the RK4 step's force evaluations within rounding of the scalar
        kernels', not their bits; the environment and the outputs as without)."""
        kernels: tuple[Callable[..., Any], Callable[..., Any]]
        if vector:
            from sail_sim.vector import vectorized

            kernels = vectorized()
        else:
            kernels = (rk4_step, rk4_advance) if self.step_threads == 1 else threaded(self.step_threads)
        self._rk4_step, self._rk4_advance = kernels
        self.params = boat if isinstance(boat, ModelParams) else model_params(boat)
        self.boat = self.params.boat
        self._P = self.params.P.copy()  # own copy: the sail set changes it under way
        self._set_target = int(self._P[m.P_SET])
        self._set_done_s = -math.inf
        self._reef_target = float(self._P[m.P_REEF])
        sp = self.boat.sail_plan
        self._reef_min = sp.reef_min if sp is not None else 1.0
        self._reef_rate = (1.0 - sp.reef_min) / sp.reef_time_s if sp is not None else 0.0  # per second
        self.env = env if env is not None else Environment()
        self.n = n_boats
        self.dt_s = float(dt_s)
        self._wave = np.ascontiguousarray(self.env.wave_vector, dtype=float)
        self._wave_src: object = None
        self._field_buf = np.zeros((2, n_boats, 2))
        self._wind_base: np.ndarray | None = None
        self._wind_buf = np.zeros((n_boats, 2))
        self._cur_const: np.ndarray | None = None
        self._cmd_r = np.zeros(n_boats)
        self._cmd_s = np.zeros(n_boats)
        self._sheet = np.zeros(n_boats)
        self._scratch = np.empty((n_boats, SCRATCH))
        self.reset()

    # --- state -------------------------------------------------------------------------------------------
    def reset(self, east_m: np.ndarray | float = 0.0, north_m: np.ndarray | float = 0.0,
              yaw_enu_rad: np.ndarray | float = 0.0, u_mps: np.ndarray | float = 0.0,
              v_mps: np.ndarray | float = 0.0, r_radps: np.ndarray | float = 0.0, heel_rad: np.ndarray | float = 0.0,
              p_radps: np.ndarray | float = 0.0, rudder_rad: np.ndarray | float = 0.0,
              sheet_rad: np.ndarray | float = 0.0, t_s: float = 0.0) -> None:
        """Set every boat's pose and velocity (``u_mps, v_mps`` through the water, body FLU) and the clock."""
        n = self.n
        st = np.zeros((n, m.NX))
        for idx, (name, v) in enumerate((("east_m", east_m), ("north_m", north_m), ("yaw_enu_rad", yaw_enu_rad),
                                         ("u_mps", u_mps), ("v_mps", v_mps), ("r_radps", r_radps),
                                         ("heel_rad", heel_rad), ("p_radps", p_radps))):
            st[:, idx] = _batch(v, n, name)
        if not self.params.heel_enabled:
            st[:, m.IPHI] = 0.0
            st[:, m.IP] = 0.0
        if not np.all(np.isfinite(st)):
            raise SimulatorError("reset: every initial value must be finite")
        self.state = st
        self.rudder_rad = np.clip(_batch(rudder_rad, n, "rudder_rad"), -self.boat.rudder_max_rad,
                                  self.boat.rudder_max_rad)
        self._sheet[:] = np.clip(_batch(sheet_rad, n, "sheet_rad"), 0.0, self.boat.sheet_max_rad)
        self._cmd_r[:] = self.rudder_rad
        self._cmd_s[:] = self._sheet
        self.t_s = float(t_s)
        self._steps = 0
        self._env_cache: tuple[int, np.ndarray, np.ndarray] | None = None
        self._P[m.P_SET] = float(self._set_target)
        self._set_done_s = -math.inf
        self._P[m.P_REEF] = self._reef_target

    # --- sail set ------------------------------------------------------------------------------------------
    @property
    def sail_set(self) -> int:
        """The set drawing now (:data:`sail_sim.sailplan.SET_NAMES`): ``main_only`` while a change lasts."""
        return int(self._P[m.P_SET])

    @property
    def sail_set_target(self) -> int:
        """The set last commanded (the one drawing once a change is over)."""
        return self._set_target

    def request_sail_set(self, sail_set: int) -> bool:
        """Command a sail set (``SET_UPWIND`` or ``SET_SPINNAKER``) for every boat of the batch.

        A change is a transition of ``sail_plan.hoist_time``: the headsail is down and the
        spinnaker gives no drive (the main alone draws) until it is over. A boat without a
        sail plan or without a spinnaker ignores the command; so does a repeat of the target.
        Returns whether a change started.
        """
        if sail_set not in (SET_UPWIND, SET_SPINNAKER):
            raise SimulatorError(f"sail_set {sail_set!r} is unknown; allowed: {SET_UPWIND} (upwind), "
                                 f"{SET_SPINNAKER} (spinnaker)")
        sp = self.boat.sail_plan
        if sp is None or not sp.has_spinnaker or sail_set == self._set_target:
            return False
        self._set_target = int(sail_set)
        self._P[m.P_SET] = float(SET_MAIN_ONLY)
        self._set_done_s = self.t_s + sp.hoist_time_s
        return True

    # --- reef ----------------------------------------------------------------------------------------------
    @property
    def reef(self) -> float:
        """The reef factor now (fraction of full hoist, 1 = full sail; ramps towards :attr:`reef_target`)."""
        return float(self._P[m.P_REEF])

    @property
    def reef_target(self) -> float:
        """The reef factor last commanded, within the boat's ``[sail_plan.reef_min, 1]``."""
        return self._reef_target

    def request_reef(self, reef: float) -> bool:
        """Command a reef factor (fraction of full hoist in [0, 1]) for every boat of the batch.

        It saturates to the boat's ``[sail_plan.reef_min, 1]`` and is reached as a ramp: the whole
        range in ``sail_plan.reef_time`` (the crew takes a reef in or shakes it out). A boat without a
        sail plan, or with ``reef_min`` = 1, ignores it; so does a repeat of the target. Returns
        whether the target changed.
        """
        r = float(reef)
        if not (math.isfinite(r) and 0.0 <= r <= 1.0):
            raise SimulatorError(f"reef {reef!r} is out of range; allowed: a fraction of full hoist in [0, 1]")
        r = min(max(r, self._reef_min), 1.0)
        if self._reef_rate <= 0.0 or r == self._reef_target:
            return False
        self._reef_target = r
        return True

    def _env_now(self) -> tuple[np.ndarray, np.ndarray]:
        """Wind and current (N, 2) ENU at the current time and positions, computed once per step."""
        if self._env_cache is not None and self._env_cache[0] == self._steps:
            return self._env_cache[1], self._env_cache[2]
        st = self.state
        e = self.env
        if isinstance(e.wind.base, ConstantWind):  # fast path: no per-step allocation
            if self._wind_base is None:
                self._wind_base = e.wind.base.velocity(self.t_s, st[:, m.IE], st[:, m.IN])
            if e.wind.gusts is None:
                w = self._wind_base
            else:
                gs, gd = e.wind.gusts.at(self.t_s)
                w = self._wind_buf
                apply_gust(self._wind_base, gs, gd, w)
        elif isinstance(e.wind.base, FieldWind):  # a field file: sample into a buffer, gust on top
            base = e.wind.base.grid.sample_enu(self.t_s, st[:, m.IE], st[:, m.IN], self._field_buf[0])
            if e.wind.gusts is None:
                w = base
            else:
                gs, gd = e.wind.gusts.at(self.t_s)
                w = self._wind_buf
                apply_gust(base, gs, gd, w)
        else:
            w = np.ascontiguousarray(e.wind.velocity(self.t_s, st[:, m.IE], st[:, m.IN]))
        if isinstance(e.current, FieldCurrent):
            c = e.current.grid.sample_enu(self.t_s, st[:, m.IE], st[:, m.IN], self._field_buf[1])
        elif isinstance(e.current, UniformCurrent):
            if self._cur_const is None:
                self._cur_const = e.current.velocity(self.t_s, st[:, m.IE], st[:, m.IN])
            c = self._cur_const
        else:
            c = np.ascontiguousarray(e.current.velocity(self.t_s, st[:, m.IE], st[:, m.IN]))
        if e.wave_field is not None:  # waves from a file: one train for all boats, sampled at boat 0
            wave = e.wave_field.wave_at(self.t_s, float(st[0, m.IE]), float(st[0, m.IN]))
            if wave is not self._wave_src:
                self._wave_src = wave
                self._wave[:] = wave.as_vector()
        self._env_cache = (self._steps, w, c)
        return w, c

    # --- stepping ----------------------------------------------------------------------------------------
    def step(self, rudder_cmd_rad: np.ndarray | float, sheet_cmd_rad: np.ndarray | float) -> None:
        """Advance every boat by ``dt_s`` with these commands (scalars or (N,) arrays, rad).

        The rudder slews towards its command at the boat's rate limit and saturates
        at ``rudder_max``; the sheet command saturates to ``[0, sheet_max]``.
        """
        self._set_cmd(self._cmd_r, rudder_cmd_rad, "rudder_cmd_rad")
        self._set_cmd(self._cmd_s, sheet_cmd_rad, "sheet_cmd_rad")
        w, c = self._env_now()
        self._rk4_step(self.state, self.rudder_rad, self._cmd_r, self._cmd_s, self._sheet, w, c, self._wave,
                       self.t_s, self.dt_s, self._P, self._scratch)
        self._steps += 1
        self.t_s = self.t_s + self.dt_s
        if self.t_s >= self._set_done_s and self._P[m.P_SET] != self._set_target:
            self._P[m.P_SET] = float(self._set_target)
        if self._P[m.P_REEF] != self._reef_target:  # reefing is a ramp at the boat's reef rate
            d = self._reef_target - self._P[m.P_REEF]
            stepr = self._reef_rate * self.dt_s
            self._P[m.P_REEF] = self._reef_target if abs(d) <= stepr else self._P[m.P_REEF] + math.copysign(stepr, d)

    def warm_up(self) -> None:
        """Load the compiled kernels that stepping calls, without moving the simulation.

        numba reads a cached kernel from disk at its first call (about 10 ms for :func:`rk4_step`): a
        host that steps in real time (``sim_node``) calls this before it starts, so that the first step
        is not a stall. One step and one zero-step :meth:`advance` run on copies of the state.
        """
        w, c = self._env_now()  # the environment of this step, as the first step() computes it
        self._rk4_step(self.state.copy(), self.rudder_rad.copy(), self._cmd_r.copy(), self._cmd_s.copy(),
                       self._sheet.copy(), w.copy(), c.copy(), self._wave.copy(), self.t_s, self.dt_s,
                       self._P.copy(), np.empty_like(self._scratch))
        first_out_of_bounds(self.state, BOUNDS)
        self._rk4_advance(0, self.state, self.rudder_rad, self._cmd_r, self._cmd_s, self._sheet, self._wind_buf,
                          _NO_GUSTS, _NO_GUSTS, 1.0, self._wind_buf, self._wind_buf, self._wave, self.t_s,
                          self.dt_s, self._P, self._scratch, self._set_done_s, float(self._set_target),
                          self._reef_target, 0.0, BOUNDS, *_NO_RECORD, _NO_LAST)

    def advance(self, n_steps: int, rudder_cmd_rad: np.ndarray | float, sheet_cmd_rad: np.ndarray | float,
                record: tuple[np.ndarray, np.ndarray] | None = None, out: np.ndarray | None = None) -> int:
        """``n_steps`` calls of :meth:`step` with these commands, in one compiled call when the environment allows.

        Bit-identical to stepping one ``dt`` at a time (:mod:`sail_sim.advance`). The compiled path
        serves a constant base wind (with or without gusts), a uniform current and waves not read
        from a file; any other environment steps in Python. It stops after the first step whose state
        is not finite or out of the divergence bounds (:data:`sail_sim.divergence.BOUNDS`), so that a
        :class:`~sail_sim.divergence.DivergenceGuard` checked afterwards reports that instant.
        With ``record = (t_s, rows)``, arrays of shapes (>= n_steps,) and (>= n_steps, N, NO), the time
        and :meth:`outputs_array` after each step are written to ``t_s[j]`` and ``rows[j]``. With ``out``, a
        C-contiguous float64 array of shape (N, NO), :meth:`outputs_array` after the last step done is written
        there (in the compiled call: an engine that reads the physics at the next event needs no second call).
        Returns the number of steps done.
        """
        n = int(n_steps)
        if n <= 0:
            return 0
        if out is not None and not (type(out) is np.ndarray and out.shape == (self.n, ob.NO)
                                    and out.dtype == np.float64 and out.flags.c_contiguous and out.flags.writeable):
            got = type(out).__name__
            if isinstance(out, np.ndarray):
                layout = "C-contiguous" if out.flags.c_contiguous else "not C-contiguous"
                got += f" of shape {out.shape}, {out.dtype}, {layout}{'' if out.flags.writeable else ', read-only'}"
            raise SimulatorError(f"advance(out=...) must be a writeable C-contiguous float64 array of shape "
                                 f"({self.n}, {ob.NO}), got {got}")
        self._set_cmd(self._cmd_r, rudder_cmd_rad, "rudder_cmd_rad")
        self._set_cmd(self._cmd_s, sheet_cmd_rad, "sheet_cmd_rad")
        e = self.env
        if not self.advance_is_compiled:
            done = n
            for k in range(n):
                self.step(self._cmd_r, self._cmd_s)
                if record is not None:
                    record[0][k] = self.t_s
                    record[1][k] = self.outputs_array()
                if first_out_of_bounds(self.state, BOUNDS) >= 0:
                    done = k + 1
                    break
            if out is not None:
                out[:] = self.outputs_array()
            return done
        if self._wind_base is None or self._cur_const is None:
            self._env_now()  # the constant base wind and current, computed once as step() does
        assert self._wind_base is not None and self._cur_const is not None
        if e.wind.gusts is None:
            gs = gd = _NO_GUSTS
            gdt = 1.0
        else:
            gs, gd = e.wind.gusts.grid_until(self.t_s + (n + 1) * self.dt_s)
            gdt = e.wind.gusts.grid_dt_s
        done, t = self._rk4_advance(n, self.state, self.rudder_rad, self._cmd_r, self._cmd_s, self._sheet,
                                    self._wind_base, gs, gd, gdt, self._wind_buf, self._cur_const, self._wave,
                                    self.t_s, self.dt_s, self._P, self._scratch, self._set_done_s,
                                    float(self._set_target), self._reef_target, self._reef_rate * self.dt_s, BOUNDS,
                                    *(record if record is not None else _NO_RECORD),
                                    _NO_LAST if out is None else out)
        self._steps += int(done)
        self.t_s = float(t)
        return int(done)

    @property
    def advance_is_compiled(self) -> bool:
        """Whether :meth:`advance` runs in one compiled call: :attr:`compiled_advance` is on and the environment
        is one the kernel serves (a constant base wind, gusted or not; a uniform current; waves not from a file)."""
        e = self.env
        return (self.compiled_advance and isinstance(e.wind.base, ConstantWind)
                and isinstance(e.current, UniformCurrent) and e.wave_field is None)

    def _set_cmd(self, buf: np.ndarray, x: np.ndarray | float, name: str) -> None:
        if isinstance(x, float | int):
            v = float(x)
            if not math.isfinite(v):
                raise SimulatorError(f"{name} must be finite, got {x!r}")
            buf.fill(v)
            return
        a = np.asarray(x, dtype=float)
        if a.ndim == 0:
            a = np.full(self.n, float(a))
        if a.shape != (self.n,):
            raise SimulatorError(f"{name} must be a scalar or shape ({self.n},), got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise SimulatorError(f"{name} must be finite")
        buf[:] = a

    def run(self, n_steps: int, rudder_cmd_rad: np.ndarray | float, sheet_cmd_rad: np.ndarray | float,
            record_every: int = 0) -> list[SimOutputs]:
        """``n_steps`` steps with fixed commands; with ``record_every`` = k > 0, the outputs every k steps."""
        rec: list[SimOutputs] = []
        for k in range(int(n_steps)):
            self.step(rudder_cmd_rad, sheet_cmd_rad)
            if record_every and (k + 1) % record_every == 0:
                rec.append(self.outputs())
        return rec

    # --- outputs -----------------------------------------------------------------------------------------
    def forces(self) -> np.ndarray:
        """The force breakdown (N, NF) at the current state (columns :data:`sail_sim.model.FORCE_NAMES`)."""
        w, c = self._env_now()
        out = np.empty((self.n, m.NF))
        m.batch_forces(self.state, self.rudder_rad, self._sheet, w, c, self._wave, self.t_s, self._P, out)
        return out

    def outputs_array(self) -> np.ndarray:
        """:meth:`outputs` as one (N, NO) array, columns :data:`sail_sim.observables.OUTPUT_COLUMNS`."""
        w, c = self._env_now()
        o = np.empty((self.n, ob.NO))
        ob.batch_outputs(self.state, self.rudder_rad, self._sheet, w, c, self._wave, self.t_s, self._P, o)
        return o

    def outputs(self) -> SimOutputs:
        """The observable quantities of every boat now (see :class:`SimOutputs`), one compiled pass."""
        o = self.outputs_array()
        return SimOutputs(
            t_s=self.t_s, east_m=o[:, ob.C_E], north_m=o[:, ob.C_N], yaw_enu_rad=o[:, ob.C_YAW],
            u_water_mps=o[:, ob.C_U], v_water_mps=o[:, ob.C_V], u_ground_mps=o[:, ob.C_UG],
            v_ground_mps=o[:, ob.C_VG], r_radps=o[:, ob.C_R], heel_rad=o[:, ob.C_HEEL], p_radps=o[:, ob.C_P],
            vel_ground_enu_mps=o[:, ob.C_VE:ob.C_VN + 1], sog_mps=o[:, ob.C_SOG], cog_enu_rad=o[:, ob.C_COG],
            awa_rad=o[:, ob.C_AWA], aws_mps=o[:, ob.C_AWS], sail_rad=o[:, ob.C_SAIL], sheet_rad=o[:, ob.C_SHEET],
            rudder_rad=o[:, ob.C_RUDDER], true_wind_enu_mps=o[:, ob.C_WE:ob.C_WN + 1],
            current_enu_mps=o[:, ob.C_CE:ob.C_CN + 1], accel_body_mps2=o[:, ob.C_AX:ob.C_AY + 1],
        )
