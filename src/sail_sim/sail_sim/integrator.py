"""Batch fixed-step RK4 integration of :mod:`sail_sim.model` (numba, one loop over the batch).

One call of :func:`rk4_step` advances N boats by ``dt_s``:

1. the rudder follows its command: saturated to ``+-rudder_max`` and slewed at most
   ``rudder_rate * dt`` this step (a first-order actuator, exact for a rate-limited
   servo), then held over the step;
2. the sheet command is saturated to ``[0, sheet_max]`` (the boom itself is
   quasi-static, :mod:`sail_sim.sail`);
3. the classic 4-stage Runge-Kutta step with the wind and current held over the
   step (they vary on the scale of seconds; the wave kinematics are evaluated at
   each stage's time inside the model);
4. the yaw is wrapped to [-pi, pi).

State, controls and environment carry a leading batch axis; N = 1 runs the same code.
"""

from __future__ import annotations

import math

import numpy as np

from sail_sim import kernel_cache
from sail_sim.jit import njit, prange
from sail_sim.model import NF, NX, P_HEEL, P_RMAX, P_RRATE, P_SMAX, controls, deriv_one, wave_depth_factors

kernel_cache.ensure_fresh()


@njit(cache=True)
def actuate(rudder: np.ndarray, rudder_cmd: np.ndarray, sheet_cmd: np.ndarray, sheet: np.ndarray,
            dt: float, P: np.ndarray) -> None:
    """Move ``rudder`` (in place) towards its saturated command at the rate limit; saturate ``sheet``."""
    rmax = P[P_RMAX]
    step = P[P_RRATE] * dt
    smax = P[P_SMAX]
    for i in range(rudder.shape[0]):
        target = min(max(rudder_cmd[i], -rmax), rmax)
        d = min(max(target - rudder[i], -step), step)
        rudder[i] = rudder[i] + d
        sheet[i] = min(max(sheet_cmd[i], 0.0), smax)


SCRATCH = 5 * NX + NF
"""Scratch floats per boat used by the RK4 kernels (four stage slopes, a trial state, a force buffer)."""


@njit(cache=True, inline="always")
def _rk4_one(x: np.ndarray, w: np.ndarray, dr: float, sh: float, we: float, wn: float, ce: float, cn: float,
             wave: np.ndarray, wdf: np.ndarray, t: float, dt: float, P: np.ndarray, heel_on: bool) -> None:
    """One RK4 step of one boat's state ``x`` (NX,) in place; ``w`` is its scratch row (SCRATCH,).

    The four stages run in one loop so that the model is inlined (and compiled) once.
    """
    acc = w[0:NX]
    k = w[NX:2 * NX]
    xt = w[4 * NX:5 * NX]
    fbuf = w[5 * NX:]
    cr, sr, sl, cs, ss = controls(dr, sh, P)
    for j in range(NX):
        xt[j] = x[j]
        acc[j] = 0.0
    for stage in range(4):
        ts = t if stage == 0 else (t + dt if stage == 3 else t + 0.5 * dt)
        deriv_one(xt, cr, sr, sl, cs, ss, we, wn, ce, cn, wave, wdf, ts, P, fbuf, k)
        weight = 1.0 if (stage == 0 or stage == 3) else 2.0
        h = 0.5 * dt if stage < 2 else dt
        for j in range(NX):
            acc[j] += weight * k[j]
            if stage < 3:
                xt[j] = x[j] + h * k[j]
    for j in range(NX):
        x[j] = x[j] + dt / 6.0 * acc[j]
    if x[2] >= math.pi or x[2] < -math.pi:
        x[2] = (x[2] + math.pi) % (2.0 * math.pi) - math.pi
    if heel_on and (x[6] >= math.pi or x[6] < -math.pi):
        x[6] = (x[6] + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def rk4_step(state: np.ndarray, rudder: np.ndarray, rudder_cmd: np.ndarray, sheet_cmd: np.ndarray,
             sheet: np.ndarray, wind: np.ndarray, current: np.ndarray, wave: np.ndarray, t: float, dt: float,
             P: np.ndarray, scratch: np.ndarray) -> None:
    """Advance ``state`` (N, NX) in place by one RK4 step of ``dt`` seconds from time ``t``.

    ``rudder`` (N,) is the actual rudder angle (updated in place), ``rudder_cmd`` and
    ``sheet_cmd`` (N,) the commands, ``sheet`` (N,) receives the saturated sheet limit;
    ``wind`` and ``current`` (N, 2) are ENU velocities (m/s); ``wave`` the wave vector;
    ``scratch`` (N, SCRATCH) work space. The boats are independent: the loop over them is a
    :func:`sail_sim.jit.prange`, threaded in the kernel's ``"threads"`` variant (the same bits per boat).
    """
    actuate(rudder, rudder_cmd, sheet_cmd, sheet, dt, P)
    heel_on = P[P_HEEL] > 0.5
    wdf = wave_depth_factors(wave, P)
    for i in prange(state.shape[0]):
        _rk4_one(state[i], scratch[i], rudder[i], sheet[i], wind[i, 0], wind[i, 1], current[i, 0],
                 current[i, 1], wave, wdf, t, dt, P, heel_on)
