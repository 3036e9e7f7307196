"""What cheaper math buys the scalar batch kernel, against the vector kernels: the same source on three maths.

Issue 18 asks for 2 x 10^6 boat-steps/s on one core (500 ns a boat-step) and allows a documented
tolerance where a change of bits buys speed. This bench measures how far cheaper math goes in the
scalar kernel, one boat after another: not far, because one boat's evaluation is a chain of
dependent operations. What reaches the target is the same cheaper math with the boats side by side
in SIMD registers (:mod:`sail_sim.vector`). On the same 1,000 boats (``bench/physics.py``'s batch:
gusts, current, waves, heel; the environment held) it times:

- ``libm``: :func:`sail_sim.integrator.rk4_step` as it is;
- ``vecmath``: the same kernel on :mod:`sail_sim.vecmath` (:meth:`sail_sim.jit.Kernel.math_variant`),
  still one boat after another: the model with its tolerance, no library calls;
- ``free``: on vecmath with ``log``, ``log10``, ``exp``, ``pow``, ``tanh``, ``cosh`` and ``sinh`` one or
  two operations each (wrong values): a bound on any cheaper math, not a model;
- ``vector``: :func:`sail_sim.vector.rk4_step_vec` on vecmath (``Simulator(vector=True)``).

Figures: CPU ns per boat-step (best of 5 runs of 200 steps; the rounds interleaved), the compiled
evaluation's operation count and math calls (``bench/arith.py``), the largest state difference from
``libm`` after 10 s, and the ratio to the 500 ns the target needs.

Usage: ``.venv/bin/python bench/math_floor.py [--rounds 3]``: a few minutes cold (the variants and the
operation counts compile), under a minute once numba has cached the variants. Prints figures and
ratios, asserts nothing.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
MODES = ("libm", "vecmath", "free", "vector")
STEPS = 200
DT_S = 0.05
TARGET_NS = 500.0
FREE = ("log", "log10", "exp", "pow", "tanh", "cosh", "sinh")


def free_math() -> types.ModuleType:
    """:mod:`sail_sim.vecmath` with the functions of :data:`FREE` one or two operations each (wrong values)."""
    from numba import njit

    from sail_sim import vecmath

    mod = types.ModuleType("free_math")
    mod.__dict__.update({k: v for k, v in vars(vecmath).items() if not k.startswith("__")})
    fast = njit(inline="always")
    mod.log = fast(lambda x: x - 1.0)  # type: ignore[attr-defined]
    mod.log10 = fast(lambda x: 6.0 + 1e-7 * x)  # type: ignore[attr-defined]
    mod.exp = fast(lambda x: 1.0 + x)  # type: ignore[attr-defined]
    mod.pow = fast(lambda x, y: x * y)  # type: ignore[attr-defined]
    mod.tanh = fast(lambda x: x / (1.0 + abs(x)))  # type: ignore[attr-defined]
    mod.cosh = fast(lambda x: 1.0 + 0.5 * x * x)  # type: ignore[attr-defined]
    mod.sinh = fast(lambda x: x)  # type: ignore[attr-defined]
    return mod


def kernels() -> dict[str, tuple[Callable[..., Any], Any]]:
    """Mode -> (the RK4 step to time, the deriv_one whose operations bench/arith.py counts, or None)."""
    from sail_sim import vecmath
    from sail_sim.integrator import rk4_step
    from sail_sim.model import deriv_one
    from sail_sim.vector import vectorized

    free = free_math()
    return {
        "libm": (rk4_step, deriv_one),
        "vecmath": (rk4_step.math_variant("floor_vecmath", vecmath),  # type: ignore[attr-defined]
                    deriv_one.math_variant("floor_vecmath", vecmath)),  # type: ignore[attr-defined]
        "free": (rk4_step.math_variant("floor_free", free),  # type: ignore[attr-defined]
                 deriv_one.math_variant("floor_free", free)),  # type: ignore[attr-defined]
        "vector": (vectorized()[0], None),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds of the variants")
    ap.add_argument("--boats", type=int, default=1000)
    args = ap.parse_args()
    if args.rounds < 1 or args.boats < 1:
        ap.error(f"--rounds and --boats must be >= 1 (got {args.rounds}, {args.boats})")
    from tqdm import tqdm

    sys.path.insert(0, str(HERE))
    import arith
    from physics import ALL_FORCES

    from sail_sim.boat import load_boat
    from sail_sim.environment import environment_from_config
    from sail_sim.integrator import SCRATCH
    from sail_sim.simulator import Simulator

    n = args.boats
    sim = Simulator(load_boat("first_class_8"), environment_from_config(ALL_FORCES, seed=1), n_boats=n, dt_s=DT_S)
    sim.reset(yaw_enu_rad=np.linspace(-np.pi, np.pi, n, endpoint=False), u_mps=2.0)
    sim.step(0.05, 0.6)
    wind, current = sim._env_now()
    P, x0 = sim.params.P, sim.state.copy()
    scratch = np.empty((n, SCRATCH))
    fixed = (np.full(n, 0.05), np.full(n, 0.6), np.zeros(n), wind, current, sim._wave)
    ks = kernels()
    ns: dict[str, list[float]] = {m: [] for m in MODES}
    final: dict[str, np.ndarray] = {}
    print(f"the RK4 step on other math, {n} boats, all forces, {STEPS} steps of {DT_S} s, CPU time:")
    bar = tqdm(total=args.rounds * len(MODES), desc="variants", unit="run", leave=False, file=sys.stderr)
    for _ in range(args.rounds):
        for mode in MODES:
            step = ks[mode][0]
            step(x0.copy(), np.zeros(n), *fixed, 0.0, DT_S, P, scratch)  # compiles, or loads numba's cache
            best = math.inf
            for _ in range(5):
                st = x0.copy()
                rudder = np.zeros(n)
                c0 = time.process_time()
                for k in range(STEPS):
                    step(st, rudder, *fixed, k * DT_S, DT_S, P, scratch)
                best = min(best, (time.process_time() - c0) / STEPS / n * 1e9)
            ns[mode].append(best)
            final[mode] = st
            bar.update()
    bar.close()
    for mode in MODES:
        diff = np.max(np.abs(final[mode] - final["libm"]), axis=0)
        best = min(ns[mode])
        deriv = ks[mode][1]
        ops = ""
        if deriv is not None:
            basic, calls = arith.op_counts(P, deriv)
            ops = (f"; one evaluation {basic} basic ops, calls "
                   + (" ".join(f"{v}x{k}" for k, v in sorted(calls.items())) or "none"))
        print(f"  {mode:7s} {best:6.0f} ns/boat-step (rounds {', '.join(f'{v:.0f}' for v in ns[mode])}) -> "
              f"{1e9 / best:.3g} boat-steps/s, {TARGET_NS / best:.2f} of the target's speed, "
              f"x{min(ns['libm']) / best:.2f} libm's{ops}")
        if mode != "libm":
            print(f"          after {STEPS * DT_S:.0f} s: largest difference from libm {diff[0]:.1e} m east, "
                  f"{diff[2]:.1e} rad yaw, {diff[3]:.1e} m/s surge, {diff[6]:.1e} rad heel")
    print(f"  2e6 boat-steps/s needs {TARGET_NS:.0f} ns; load average {os.getloadavg()[0]:.2f} on "
          f"{os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
