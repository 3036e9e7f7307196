"""Sail a batch of boats to their steady state: one :class:`~sail_sim.simulator.Simulator`, a heading PID each.

Every boat of the batch is one (TWS, TWA, sheet) case: it heads along ENU +x (yaw
0) and gets its own constant true wind (:class:`CellWind`), so its TWA is the
wind's angle off the bow (TWA > 0: wind over the port side). A PID per boat holds
yaw 0 with the rudder (positive rudder turns to port)::

    e = wrap(0 - yaw),   rudder_cmd = kp e + I - kd r,   dI/dt = ki e

the pilot's law (:func:`sail_msgs_py.pid.pid_step`, no anti-windup gain, no rate limit: the
simulator slews the rudder), with gains from the boat's own time scale ``T = LWL / hull speed``:
``kp = 1.5``, ``kd = 1.0 T``, ``ki = kp / (4 T)`` (the integral term removes the steady heading
error that weather helm would leave; it is clamped to the rudder limit).

Steady state is detected instead of running a fixed time: the mean surge speed
over consecutive windows of :attr:`SteadyCriteria.window_s` must change by less
than ``speed_tol_frac`` of the speed, with the heading error under
``heading_tol_rad``. A boat whose window-mean speed stays under
``no_drive_frac`` of hull speed without rising has no drive (steady speed 0). A
boat not steady by ``max_time_s`` is reported ``failed``. The run stops as soon as
every boat is classified.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from sail_msgs_py.pid import pid_step
from sail_sim import model as m
from sail_sim.environment import Environment
from sail_sim.forces import true_wind_body
from sail_sim.params import ModelParams
from sail_sim.simulator import Simulator
from sail_sim.vpp.newton import CONVERGED, FAILED, NO_DRIVE
from sail_sim.wind import WindField

Progress = Callable[[int], None]


@dataclass(frozen=True)
class SteadyCriteria:
    """When a simulated boat counts as steady (see the module docstring); times in s."""

    window_s: float = 8.0
    speed_tol_frac: float = 5e-4
    heading_tol_rad: float = math.radians(0.2)
    no_drive_frac: float = 0.02
    max_time_s: float = 900.0
    dt_s: float = 0.05


DEFAULT_CRITERIA = SteadyCriteria()


class CellWind:
    """A wind field in which every boat of the batch has its own constant true wind (ENU velocity, m/s).

    It stands as the ``base`` of a :class:`~sail_sim.wind.WindField`: ``velocity`` returns
    the (N, 2) array in batch order, whatever the positions.
    """

    def __init__(self, wind_enu_mps: np.ndarray) -> None:
        self._v = np.ascontiguousarray(wind_enu_mps, dtype=float)

    def velocity(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray) -> np.ndarray:
        return self._v


@dataclass(frozen=True)
class PidGains:
    """Heading PID gains: ``kp`` (rad rudder / rad error), ``ki`` (1/s), ``kd`` (s)."""

    kp: float
    ki: float
    kd: float

    @classmethod
    def for_boat(cls, mp: ModelParams) -> PidGains:
        t = mp.boat.hull.lwl_m / mp.boat.hull_speed_mps
        kp = 1.5
        return cls(kp=kp, ki=kp / (4.0 * t), kd=1.0 * t)


@dataclass(frozen=True)
class SteadyRun:
    """Per boat: status, window means of ``u, v`` (m/s, body FLU through the water), heel and rudder (rad),
    the time it took (s), and the final simulator state (N, NX), rudder (N,) and PID integral term (N,), rad."""

    status: np.ndarray
    u_mps: np.ndarray
    v_mps: np.ndarray
    heel_rad: np.ndarray
    rudder_rad: np.ndarray
    settle_s: np.ndarray
    state: np.ndarray
    rudder_state_rad: np.ndarray
    integral: np.ndarray
    steps: int


def _simulator(mp: ModelParams, tws: np.ndarray, twa: np.ndarray, st: np.ndarray, rudder: np.ndarray,
               sheet: np.ndarray, dt_s: float, t_s: float, threads: int) -> Simulator:
    """A batch Simulator of these boats (per-boat wind), reset to ``st`` (N, NX) on heading ``st[:, IYAW]``."""
    env = Environment(wind=WindField(CellWind(true_wind_body(tws, twa))))
    sim = Simulator(mp, env, n_boats=int(tws.size), dt_s=dt_s, threads=threads)
    sim.reset(yaw_enu_rad=st[:, m.IYAW], u_mps=st[:, m.IU], v_mps=st[:, m.IV], r_radps=st[:, m.IR],
              heel_rad=st[:, m.IPHI], p_radps=st[:, m.IP], rudder_rad=rudder, sheet_rad=sheet, t_s=t_s)
    return sim


def sail_to_steady(mp: ModelParams, tws_mps: np.ndarray, twa_rad: np.ndarray, sheet_rad: np.ndarray,
                   state0: np.ndarray, rudder0_rad: np.ndarray, integral0: np.ndarray,
                   crit: SteadyCriteria = DEFAULT_CRITERIA, progress: Progress | None = None,
                   threads: int = 1) -> SteadyRun:
    """Simulate every boat (one per entry of the (N,) inputs) until all are steady; see the module docstring.

    ``threads``: the batch's boats stepped on that many threads (:class:`~sail_sim.simulator.Simulator`;
    the same results).

    ``state0`` (N, NX) are the start states (their yaw is set to 0, their position to the origin).
    Once half the batch is classified, the rest goes on in a new, smaller batch (same states,
    same clock), so a few slow boats do not keep the whole batch stepping.
    """
    n = int(np.size(tws_mps))
    tws_all = np.asarray(tws_mps, dtype=float)
    twa_all = np.asarray(twa_rad, dtype=float)
    sheet_all = np.ascontiguousarray(sheet_rad, dtype=float)
    st0 = np.array(state0, dtype=float)
    st0[:, m.IE] = st0[:, m.IN] = st0[:, m.IYAW] = 0.0
    g = PidGains.for_boat(mp)
    i_max = mp.boat.rudder_max_rad
    integral = np.clip(np.array(integral0, dtype=float), -i_max, i_max)
    nw = max(1, round(crit.window_s / crit.dt_s))
    hs = mp.boat.hull_speed_mps
    dt = crit.dt_s
    status = np.full(n, FAILED)
    done = np.zeros(n, dtype=bool)
    out = {k: np.full(n, math.nan) for k in ("u", "v", "heel", "rudder", "t")}
    final_state = st0.copy()
    final_rudder = np.array(rudder0_rad, dtype=float)
    prev_u = np.full(n, math.nan)
    max_steps = round(crit.max_time_s / crit.dt_s)
    idx = np.arange(n)
    sim = _simulator(mp, tws_all, twa_all, st0, final_rudder, sheet_all, dt, 0.0, threads)
    sheet = sheet_all
    integ = integral
    acc = np.zeros((4, n))
    k = 0
    batch_steps = 0
    while k < max_steps and idx.size:
        state = sim.state
        _, cmd, integ = pid_step(-state[:, m.IYAW], state[:, m.IR], integ, dt, g.kp, g.ki, g.kd, i_max)
        sim.step(cmd, sheet)
        k += 1
        batch_steps += 1
        state = sim.state
        acc[0] += state[:, m.IU]
        acc[1] += state[:, m.IV]
        acc[2] += state[:, m.IPHI]
        acc[3] += sim.rudder_rad
        if k % nw:
            continue
        mean = acc / nw
        acc[:] = 0.0
        u = mean[0]
        pu = prev_u[idx]
        tol = crit.speed_tol_frac * np.maximum(np.abs(u), 0.1 * hs)
        on_course = np.abs(state[:, m.IYAW]) < crit.heading_tol_rad
        steady = (np.abs(u - pu) < tol) & on_course
        no_drive = ~steady & (u < crit.no_drive_frac * hs) & (u - pu <= tol)
        for mask, code in ((steady, CONVERGED), (no_drive, NO_DRIVE)):
            gi = idx[mask]
            status[gi] = code
            for key, row in (("u", 0), ("v", 1), ("heel", 2), ("rudder", 3)):
                out[key][gi] = mean[row][mask]
            out["t"][gi] = k * dt
        fin = steady | no_drive
        gi = idx[fin]
        done[gi] = True
        final_state[gi] = state[fin]
        final_rudder[gi] = sim.rudder_rad[fin]
        integral[gi] = integ[fin]
        prev_u[idx] = u
        if progress is not None:
            progress(nw)
        keep = ~fin
        if np.any(fin) and 0 < np.count_nonzero(keep) <= idx.size // 2:
            idx, st, rud, integ = idx[keep], state[keep].copy(), sim.rudder_rad[keep].copy(), integ[keep]
            sheet = sheet_all[idx]
            sim = _simulator(mp, tws_all[idx], twa_all[idx], st, rud, sheet, dt, sim.t_s, threads)
            acc = np.zeros((4, idx.size))
        elif not np.any(keep):
            idx = idx[keep]
    if idx.size:  # not steady by max_time_s: failed, but keep where they got to
        final_state[idx] = sim.state
        final_rudder[idx] = sim.rudder_rad
        integral[idx] = integ
    out["u"][status == NO_DRIVE] = 0.0
    return SteadyRun(status, out["u"], out["v"], out["heel"], out["rudder"], out["t"], final_state,
                     final_rudder, integral, batch_steps)
