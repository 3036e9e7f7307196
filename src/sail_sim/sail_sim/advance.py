"""Multi-step kernel: advance a batch through many RK4 steps with constant commands in one compiled call.

Between two events of an engine (a sensor sample, a pilot task, a trajectory row) the rudder and
sheet commands are constant, so the engine need not return to Python after every ``dt``.
:func:`rk4_advance` runs, ``n_steps`` times, exactly what one :meth:`sail_sim.simulator.Simulator.step`
does on a constant-base environment: the gust of the step's start time (linear interpolation of the
Gauss-Markov grid, :meth:`sail_sim.wind.GaussMarkovGusts.at`, then :func:`sail_sim.wind.apply_gust`),
one :func:`sail_sim.integrator.rk4_step`, the clock ``t += dt``, the end of a sail-set change and the
reef ramp; then the divergence bounds (:func:`sail_sim.divergence.first_out_of_bounds`). The same operations in the same
order on the same IEEE doubles: the result is bit-identical to stepping one ``dt`` at a time.

:func:`threaded` gives both kernels with the loop over boats on several of numba's threads (a batch).

Frames and units as in :mod:`sail_sim.integrator` (ENU world, FLU body, SI, rad).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from typing import Any

import numpy as np

from sail_sim import kernel_cache
from sail_sim.divergence import first_out_of_bounds
from sail_sim.errors import SimulatorError
from sail_sim.integrator import rk4_step
from sail_sim.jit import njit, variant
from sail_sim.model import P_REEF, P_SET
from sail_sim.observables import batch_outputs
from sail_sim.wind import apply_gust

kernel_cache.ensure_fresh()


@njit(cache=True)
def gusted_wind(t: float, wind_base: np.ndarray, gust_speed_mps: np.ndarray, gust_dir_rad: np.ndarray,
                gust_dt_s: float, out: np.ndarray) -> None:
    """The gusted wind at ``t`` into ``out`` (N, 2): :meth:`sail_sim.wind.GaussMarkovGusts.at` (linear
    interpolation of the grid, the same operations in the same order) then :func:`sail_sim.wind.apply_gust`."""
    x = max(t, 0.0) / gust_dt_s
    k = int(x)
    f = x - k
    gs = gust_speed_mps[k] * (1.0 - f) + gust_speed_mps[k + 1] * f
    gd = gust_dir_rad[k] * (1.0 - f) + gust_dir_rad[k + 1] * f
    apply_gust(wind_base, gs, gd, out)


@njit(cache=True, nogil=True)
def rk4_advance(n_steps: int, state: np.ndarray, rudder: np.ndarray, rudder_cmd: np.ndarray, sheet_cmd: np.ndarray,
                sheet: np.ndarray, wind_base: np.ndarray, gust_speed_mps: np.ndarray, gust_dir_rad: np.ndarray,
                gust_dt_s: float, wind_buf: np.ndarray, current: np.ndarray, wave: np.ndarray, t: float, dt: float,
                P: np.ndarray, scratch: np.ndarray, set_done_s: float, set_target: float, reef_target: float,
                reef_step: float, bounds: np.ndarray, rec_t: np.ndarray, rec: np.ndarray, last: np.ndarray
                ) -> tuple[int, float]:
    """Advance ``state`` (N, NX) by up to ``n_steps`` RK4 steps of ``dt`` from time ``t``; returns (steps done, t).

    ``wind_base`` (N, 2) is the ENU base wind (m/s); with a non-empty gust grid (``gust_speed_mps``,
    ``gust_dir_rad`` on a ``gust_dt_s`` grid from t = 0, long enough for the last step) the gusted wind
    goes to ``wind_buf`` each step. ``current`` (N, 2) ENU m/s, ``wave`` the wave vector. ``P[P_SET]``
    becomes ``set_target`` once ``t >= set_done_s`` (a sail change is over); ``P[P_REEF]`` ramps towards
    ``reef_target`` by ``reef_step`` (the reef rate times ``dt``) per step. It stops after the first
    step whose state leaves ``bounds`` (or is not finite), so the caller's guard reports that instant.
    With ``rec_t`` of length >= ``n_steps`` (else empty), the time after each step goes to ``rec_t[j]``
    and the observables then (:func:`sail_sim.observables.batch_outputs`, the wind of that time) to
    ``rec[j]`` (N, NO). With ``last`` of shape (N, NO) (else empty), the observables after the last step
    done (the early stop's instant included) go there: what ``Simulator.outputs_array`` then returns.

    It runs without the GIL (``nogil``, in the ahead-of-time build too): another Python thread can format
    the rows of the last call meanwhile (``sailbot open-loop`` does). It touches no Python object; the
    caller must not change its arrays until it returns.
    """
    gusts = gust_speed_mps.size > 0
    w = wind_base
    done = n_steps
    for j in range(n_steps):
        if gusts:
            gusted_wind(t, wind_base, gust_speed_mps, gust_dir_rad, gust_dt_s, wind_buf)
            w = wind_buf
        rk4_step(state, rudder, rudder_cmd, sheet_cmd, sheet, w, current, wave, t, dt, P, scratch)
        t = t + dt
        if t >= set_done_s and P[P_SET] != set_target:
            P[P_SET] = set_target
        if P[P_REEF] != reef_target:  # Simulator.step's reef ramp, the same operations
            d = reef_target - P[P_REEF]
            P[P_REEF] = reef_target if abs(d) <= reef_step else P[P_REEF] + math.copysign(reef_step, d)
        if rec_t.size > 0:
            rec_t[j] = t
            outputs_at(t, state, rudder, sheet, wind_base, gust_speed_mps, gust_dir_rad, gust_dt_s, wind_buf,
                       current, wave, P, rec[j])
        if first_out_of_bounds(state, bounds) >= 0:
            done = j + 1
            break
    if last.size > 0:
        outputs_at(t, state, rudder, sheet, wind_base, gust_speed_mps, gust_dir_rad, gust_dt_s, wind_buf, current,
                   wave, P, last)
    return done, t


@njit(cache=True)
def outputs_at(t: float, state: np.ndarray, rudder: np.ndarray, sheet: np.ndarray, wind_base: np.ndarray,
               gust_speed_mps: np.ndarray, gust_dir_rad: np.ndarray, gust_dt_s: float, wind_buf: np.ndarray,
               current: np.ndarray, wave: np.ndarray, P: np.ndarray, out: np.ndarray) -> None:
    """The observables at ``t`` into ``out`` (N, NO) (:func:`sail_sim.observables.batch_outputs`), in the wind of
    that instant: ``wind_base``, gusted into ``wind_buf`` with a non-empty grid (:func:`gusted_wind`)."""
    w_now = wind_base
    if gust_speed_mps.size > 0:
        gusted_wind(t, wind_base, gust_speed_mps, gust_dir_rad, gust_dt_s, wind_buf)
        w_now = wind_buf
    batch_outputs(state, rudder, sheet, w_now, current, wave, t, P, out)


THREADS = "threads"
"""The name of the kernels' threaded variant (:meth:`sail_sim.jit.Kernel.variant`)."""
THREADED_MIN_BOATS = 128
"""Smaller batches step on one thread whatever ``threads`` says: below this, waking the other threads
costs about what they save (measured with ``OMP_WAIT_POLICY=PASSIVE``, 2 cores: 1.35x at 64 boats,
1.96x at 128, 0.68x at 8)."""
WAIT_POLICY_ENV = ("OMP_WAIT_POLICY", "PASSIVE")
"""Set (unless already set) before numba's OpenMP threads start: they sleep between two steps instead of
spinning, so the Python between steps (a PID, the bookkeeping of a VPP) does not burn the other cores."""


def max_threads() -> int:
    """numba's thread limit without importing numba: ``NUMBA_NUM_THREADS`` if set, else the CPUs this process
    may run on (its affinity mask, as numba counts them; a container's cpuset can hold fewer than the machine)."""
    env = os.environ.get("NUMBA_NUM_THREADS", "")
    if env:
        return int(env)
    getaff = getattr(os, "sched_getaffinity", None)
    return max(1, len(getaff(0)) if getaff is not None else os.cpu_count() or 1)


def check_threads(threads: object) -> int:
    """``threads`` if it is an integer from 1 to :func:`max_threads`, else
    :class:`~sail_sim.errors.SimulatorError` naming the value and the range."""
    limit = max_threads()
    if not (isinstance(threads, int) and not isinstance(threads, bool) and 1 <= threads <= limit):
        raise SimulatorError(f"threads must be an integer in [1, {limit}] (numba's NUMBA_NUM_THREADS, by default "
                             f"the CPUs this process may use), got {threads!r}")
    return threads


def threaded(threads: int) -> tuple[Callable[..., Any], Callable[..., Any]]:
    """(:func:`sail_sim.integrator.rk4_step`, :func:`rk4_advance`) with the boats of a batch on ``threads`` threads.

    numba's ``parallel=True`` compilation of the same source (the step's loop over boats is a
    ``prange``): each boat's arithmetic is the same, so the results are bit-identical to the serial
    kernels. JIT only (it imports numba; the first compilation is cached on disk). Each call sets
    numba's thread count for the calling thread first, so batches with different counts can coexist.
    """
    check_threads(threads)
    os.environ.setdefault(*WAIT_POLICY_ENV)
    import numba

    step = variant(rk4_step, THREADS, parallel=True)
    adv = variant(rk4_advance, THREADS, replace={"rk4_step": rk4_step})

    def on_threads(fn: Callable[..., Any]) -> Callable[..., Any]:
        def call(*args: Any) -> Any:
            numba.set_num_threads(threads)
            return fn(*args)
        return call

    return on_threads(step), on_threads(adv)
