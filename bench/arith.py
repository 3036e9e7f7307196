"""The arithmetic of the force model and what it costs on this machine: the benches' "limit" columns.

- :func:`op_counts`: the floating-point operations of one force-and-derivative evaluation of
  :func:`sail_sim.model.deriv_one` (one boat, one RK4 stage; wind, current and waves on): the basic
  operations (``fadd``, ``fsub``, ``fmul``, ``fdiv``, ``fneg``) in the LLVM IR numba compiles, and the
  math-library calls (``sincos``, ``atan2``, ...) and square roots in the machine code it becomes (LLVM
  merges a ``sin`` and a ``cos`` of one argument into one ``sincos`` call, which costs less than the
  two). It is a static count over every branch, so it is more than one evaluation executes (the sail's
  thin-wing branch, unused by an ORC sail plan, is in it).
- :func:`op_costs_ns`: what one basic operation (8 independent multiply-add chains, numba) and one
  call of each function (a loop of independent calls) take here, in ns.
- :func:`limit_ns_per_boat_step`: 4 evaluations (RK4 stages) at those costs: the kernel's floor if it
  did nothing but its arithmetic, fully pipelined. One boat's evaluation is mostly one chain of
  dependent operations, so the kernel cannot pipeline it fully: ``bench/math_floor.py`` measures what
  the kernel costs with its math made cheaper or free.

Imported by ``bench/physics.py`` and ``bench/mission.py``; prints nothing, asserts nothing.
"""

from __future__ import annotations

import math
import re
import time
from collections import Counter
from typing import Any

import numpy as np
from numba import njit

from sail_sim.model import deriv_one

BASIC = ("fadd", "fsub", "fmul", "fdiv", "fneg")
CALLS = ("sincos", "sin", "cos", "atan2", "exp", "log", "log10", "tanh", "pow", "cosh", "sinh")
"""The math-library functions counted where the machine code calls them (``movabsq $name``)."""


def _stage_of(deriv: Any) -> Any:
    """A fresh function making one evaluation of ``deriv`` (``deriv_one`` or one of its math variants)."""
    def stage(x: np.ndarray, cr: float, sr: float, sl: float, cs: float, ss: float, wave: np.ndarray,
              wdf: np.ndarray, P: np.ndarray, fbuf: np.ndarray, dx: np.ndarray) -> None:
        deriv(x, cr, sr, sl, cs, ss, 1.0, 2.0, 0.1, 0.2, wave, wdf, 0.0, P, fbuf, dx)
    return stage


def op_counts(P: np.ndarray, deriv: Any = deriv_one) -> tuple[int, Counter[str]]:
    """(basic operations, math calls by name) of one evaluation (:func:`sail_sim.model.deriv_one`).

    The basic operations are counted in the LLVM IR, the calls (and ``sqrt`` instructions) in the
    machine code.

    One RK4 stage's work for one boat; the per-step controls (4 trig calls) and the per-batch wave depth
    factors are left out.
    """
    from sail_sim import model as m

    fresh = njit(cache=False)(_stage_of(deriv))  # cached kernels keep no IR to inspect: compile one here
    x = np.zeros(m.NX)
    x[m.IU] = 2.0
    fresh(x, 1.0, 0.0, 0.5, 0.9, 0.4, np.zeros(8), np.ones(3), P, np.zeros(m.NF), np.zeros(m.NX))
    ir = "\n".join(fresh.inspect_llvm().values())
    basic = sum(len(re.findall(rf"= {op}\b", ir)) for op in BASIC)
    asm = "\n".join(fresh.inspect_asm().values())
    calls: Counter[str] = Counter(name for name in re.findall(r"movabsq\s+\$(\w+),", asm) if name in CALLS)
    n_sqrt = len(re.findall(r"\bv?sqrtsd\b", asm))
    if n_sqrt:
        calls["sqrt"] = n_sqrt
    return basic, calls


@njit(cache=True)
def _madd(n: int, c: float, d: float) -> float:
    a0, a1, a2, a3, a4, a5, a6, a7 = 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7
    for _ in range(n):
        a0 = a0 * c + d
        a1 = a1 * c + d
        a2 = a2 * c + d
        a3 = a3 * c + d
        a4 = a4 * c + d
        a5 = a5 * c + d
        a6 = a6 * c + d
        a7 = a7 * c + d
    return a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7


@njit(cache=True)
def _calls(kind: int, n: int) -> float:
    s = 0.0
    for i in range(n):
        x = 0.3 + 1e-6 * i
        if kind == 0:
            s += math.sin(x)
        elif kind == 1:
            s += math.cos(x)
        elif kind == 2:
            s += math.atan2(x, 1.0 - x)
        elif kind == 3:
            s += math.sqrt(x)
        elif kind == 4:
            s += math.exp(x)
        elif kind == 5:
            s += math.log(x)
        elif kind == 6:
            s += math.log10(x)
        elif kind == 7:
            s += math.tanh(x)
        elif kind == 8:
            s += x ** 1.7
        elif kind == 9:
            s += math.cosh(x)
        elif kind == 10:
            s += math.sinh(x)
        else:
            s += math.sin(x) + math.cos(x)  # one sincos call (LLVM merges the two)
    return s


KINDS = ("sin", "cos", "atan2", "sqrt", "exp", "log", "log10", "tanh", "pow", "cosh", "sinh", "sincos")


def _best_ns(fn, reps: int, per: int) -> float:  # type: ignore[no-untyped-def]
    best = math.inf
    for _ in range(5):
        c0 = time.process_time()
        fn()
        best = min(best, (time.process_time() - c0) / (reps * per) * 1e9)
    return best


def op_costs_ns() -> tuple[float, dict[str, float]]:
    """(ns per basic operation, ns per call of each math function): CPU time, best of 5."""
    n = 2_000_000
    _madd(10, 0.999, 1e-3)
    basic = _best_ns(lambda: _madd(n, 0.999, 1e-3), n, 16)
    costs = {}
    for k, name in enumerate(KINDS):
        _calls(k, 10)
        costs[name] = _best_ns(lambda k=k: _calls(k, 500_000), 500_000, 1)  # the loop's add included
    return basic, costs


def limit_ns_per_boat_step(P: np.ndarray) -> tuple[float, str]:
    """(ns per boat-step, a one-line account): 4 evaluations of :func:`op_counts` at :func:`op_costs_ns`."""
    basic, calls = op_counts(P)
    t_basic, costs = op_costs_ns()
    per_eval = basic * t_basic + sum(v * costs[k] for k, v in calls.items())
    call_txt = ", ".join(f"{v} {k}" for k, v in sorted(calls.items()))
    call_ns = sum(v * costs[k] for k, v in calls.items())
    text = (f"one evaluation = {basic} basic FP ops ({t_basic:.2f} ns each here) + {call_txt} "
            f"({call_ns:.0f} ns of math calls) = {per_eval:.0f} ns; x4 RK4 stages")
    return 4.0 * per_eval, text
