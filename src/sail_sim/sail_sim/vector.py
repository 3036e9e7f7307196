"""The vector kernels: the RK4 step with the boats of a batch side by side in SIMD registers.

:func:`sail_sim.integrator.rk4_step` steps one boat after the other, and one boat's evaluation is
mostly one chain of dependent operations and math-library calls. :func:`rk4_step_vec` computes each
RK4 stage for all boats in one loop over boats (:func:`_stage`), which LLVM compiles to AVX-512 or
AVX2 code, 8 or 4 boats an instruction. Three things make that loop vectorisable, and all three are
needed (LLVM's ``-pass-remarks-missed=loop-vectorize`` names each when it is missing):

- no calls: the model compiles on :mod:`sail_sim.vecmath` instead of :mod:`math`
  (:meth:`sail_sim.jit.Kernel.math_variant`, the same source);
- no memory written but the derivatives, no reference counting, no aliasing: the evaluation is
  :func:`sail_sim.model.deriv_values` (values in, values out), and :func:`_stage` compiles without
  numba's runtime (``_nrt=False``: no array is made or freed inside it) and with its arrays
  declared not to alias (:func:`_noalias_compiler`);
- no exception branches: ``error_model="numpy"`` (a float division by zero gives inf or NaN, as
  IEEE says, instead of raising; the divergence bounds stop such a run).

The state, controls and environment are copied into the scratch rows as structures of arrays
(``(NX, N)``: one row a state variable, unit stride over boats), and back after the step.

**Not the same bits.** The arithmetic is the scalar kernel's, in the same order, but sin, cos,
atan2, log, exp, pow and tanh are :mod:`sail_sim.vecmath`'s (within a few units in the last place of
the C library's). One step differs from :func:`sail_sim.integrator.rk4_step` by rounding-level amounts;
over a long run the difference grows as a chaotic system's does (``test_vector`` bounds both). Every
boat gets the same bits whatever the batch size (the loop's vector body and its scalar remainder do
the same operations). So the vector kernels are a choice (``Simulator(vector=True)``) for batches
(sweeps of many boats, optimisers, learning), and the engines keep the scalar kernels.

JIT only (like the threaded variant): the first call compiles (about a minute), then numba's cache.
Frames and units as in :mod:`sail_sim.integrator`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from sail_sim import kernel_cache
from sail_sim.integrator import SCRATCH, actuate
from sail_sim.jit import njit, variant
from sail_sim.model import NF, NX, P_HEEL, controls, deriv_values, wave_depth_factors

kernel_cache.ensure_fresh()

VECTOR = "vector"
"""The name of the kernels' vector variant (:meth:`sail_sim.jit.Kernel.math_variant`)."""
_STAGE_OPTIONS = {"error_model": "numpy", "_nrt": False}
_STEP_OPTIONS = {"error_model": "numpy"}
N_CTL = 9
"""Rows of per-boat inputs held for a step: the 5 :func:`sail_sim.model.controls` values, wind, current."""


@njit(cache=True)
def _stage(xt: np.ndarray, k: np.ndarray, ctl: np.ndarray, t: float, wave: np.ndarray, wdf: np.ndarray,
           P: np.ndarray, fbuf: np.ndarray) -> None:
    """One RK4 stage for every boat: ``k[:, i]`` = the derivative at the trial state ``xt[:, i]`` (both (NX, N)).

    ``ctl`` (N_CTL, N): the controls, the ENU wind and current of each boat. ``fbuf`` is not written.
    """
    for i in range(xt.shape[1]):
        d0, d1, d2, d3, d4, d5, d6, d7 = deriv_values(
            xt[0, i], xt[1, i], xt[2, i], xt[3, i], xt[4, i], xt[5, i], xt[6, i], xt[7, i],
            ctl[0, i], ctl[1, i], ctl[2, i], ctl[3, i], ctl[4, i], ctl[5, i], ctl[6, i], ctl[7, i], ctl[8, i],
            wave, wdf, t, P, fbuf)
        k[0, i] = d0
        k[1, i] = d1
        k[2, i] = d2
        k[3, i] = d3
        k[4, i] = d4
        k[5, i] = d5
        k[6, i] = d6
        k[7, i] = d7


@njit(cache=True)
def rk4_step_vec(state: np.ndarray, rudder: np.ndarray, rudder_cmd: np.ndarray, sheet_cmd: np.ndarray,
                 sheet: np.ndarray, wind: np.ndarray, current: np.ndarray, wave: np.ndarray, t: float, dt: float,
                 P: np.ndarray, scratch: np.ndarray) -> None:
    """:func:`sail_sim.integrator.rk4_step` (same arguments, ``scratch`` C-contiguous (N, SCRATCH)) by stages.

    The same operations per boat as the scalar kernel's :func:`sail_sim.integrator._rk4_one`; the
    stages over all boats in vectorised loops.
    """
    actuate(rudder, rudder_cmd, sheet_cmd, sheet, dt, P)
    heel_on = P[P_HEEL] > 0.5
    wdf = wave_depth_factors(wave, P)
    n = state.shape[0]
    flat = scratch.reshape(n * SCRATCH)
    xt = flat[0:NX * n].reshape((NX, n))
    k = flat[NX * n:2 * NX * n].reshape((NX, n))
    acc = flat[2 * NX * n:3 * NX * n].reshape((NX, n))
    ctl = flat[3 * NX * n:(3 * NX + N_CTL) * n].reshape((N_CTL, n))
    fbuf = flat[(3 * NX + N_CTL) * n:(3 * NX + N_CTL) * n + NF]
    for i in range(n):
        cr, sr, sl, cs, ss = controls(rudder[i], sheet[i], P)
        ctl[0, i] = cr
        ctl[1, i] = sr
        ctl[2, i] = sl
        ctl[3, i] = cs
        ctl[4, i] = ss
        ctl[5, i] = wind[i, 0]
        ctl[6, i] = wind[i, 1]
        ctl[7, i] = current[i, 0]
        ctl[8, i] = current[i, 1]
        for j in range(NX):
            xt[j, i] = state[i, j]
            acc[j, i] = 0.0
    for stage in range(4):
        ts = t if stage == 0 else (t + dt if stage == 3 else t + 0.5 * dt)
        _stage(xt, k, ctl, ts, wave, wdf, P, fbuf)
        weight = 1.0 if (stage == 0 or stage == 3) else 2.0
        h = 0.5 * dt if stage < 2 else dt
        for j in range(NX):
            for i in range(n):
                acc[j, i] += weight * k[j, i]
                if stage < 3:
                    xt[j, i] = state[i, j] + h * k[j, i]
    for i in range(n):
        x = state[i]
        for j in range(NX):
            x[j] = x[j] + dt / 6.0 * acc[j, i]
        if x[2] >= math.pi or x[2] < -math.pi:
            x[2] = (x[2] + math.pi) % (2.0 * math.pi) - math.pi
        if heel_on and (x[6] >= math.pi or x[6] < -math.pi):
            x[6] = (x[6] + math.pi) % (2.0 * math.pi) - math.pi


assert 3 * NX + N_CTL + NF <= SCRATCH, "the scratch rows hold the vector step's arrays"


def _noalias_compiler() -> type:
    """numba's default compiler with the ``noalias`` flag: the function's array arguments do not alias.

    True of :func:`_stage`'s: its trial states, slopes and inputs are disjoint rows of the scratch (and
    ``fbuf``, another row, is not written), the parameters and waves arrays of their own. Without it
    LLVM must prove at run time that the stores of the slopes miss every array the loop reads, more
    checks than it makes, and the loop stays scalar. numba has the flag but no ``njit`` option for it.
    """
    from numba.core.compiler import Compiler

    class NoAliasCompiler(Compiler):
        def __init__(self, typingctx: Any, targetctx: Any, library: Any, args: Any, return_type: Any, flags: Any,
                     locals: Any) -> None:
            flags.noalias = True
            super().__init__(typingctx, targetctx, library, args, return_type, flags, locals)  # type: ignore[no-untyped-call]

    return NoAliasCompiler


def vectorized() -> tuple[Callable[..., Any], Callable[..., Any]]:
    """(step, advance): :func:`rk4_step_vec` on vecmath, and :func:`sail_sim.advance.rk4_advance` calling it.

    Compiled (or loaded from numba's cache) at the first call of each. Only the RK4 step changes: the
    advance is the multi-step kernel's own source and math (its gusts, its outputs row, its bounds) with
    its ``rk4_step`` replaced by the vector step, so :meth:`sail_sim.simulator.Simulator.advance` stays
    bit-identical to :meth:`~sail_sim.simulator.Simulator.step` one ``dt`` at a time, and the outputs and
    forces of a vector batch are computed as in any other.
    """
    from sail_sim import vecmath
    from sail_sim.advance import rk4_advance

    _stage.math_variant(VECTOR, vecmath, pipeline_class=_noalias_compiler(),  # type: ignore[attr-defined]
                        **_STAGE_OPTIONS)
    step = rk4_step_vec.math_variant(VECTOR, vecmath, **_STEP_OPTIONS)  # type: ignore[attr-defined]
    adv = variant(rk4_advance, VECTOR, replace={"rk4_step": rk4_step_vec})
    return step, adv
