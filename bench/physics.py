"""Benchmark of the sail_sim physics core: prints figures and ratios against the goals (never asserts).

- start-up (import, first step, outputs): on the ahead-of-time kernels (:mod:`sail_sim.aot`), and on
  numba's JIT with a cold (empty) and a warm cache;
- one boat, all forces on (gusts, current, waves, heel), dt 0.05 s: microseconds per
  ``Simulator.step`` and the real-time factor (goal: >= 2,000x, i.e. <= 25 us/step);
- N boats in one batch (default 1,000): boat-steps per second (goal: >= 2e6, issue 18), through
  ``Simulator.step``, through ``Simulator.advance`` (many steps in one compiled call) and through the
  bare RK4 kernel; through ``Simulator(vector=True).advance`` (:mod:`sail_sim.vector`: the boats side
  by side in SIMD registers, one thread); and through ``Simulator.advance`` with the batch on every
  core (``threads``);
- the fraction of the limit: the kernel's CPU cost per boat-step against the cost of its arithmetic
  (``bench/arith.py``: the FP operations and math calls of one evaluation in the compiled IR, at what
  they cost on this machine, times 4 RK4 stages).

Usage: ``.venv/bin/python bench/physics.py [--boats 1000] [--seconds 3]``. The machine
is shared: the CPU-time figures are less sensitive to other load than the wall-clock ones.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ALL_FORCES = {
    "wind": {"from_deg": 0.0, "speed_mps": 6.0,
             "gusts": {"speed_sigma_mps": 0.8, "speed_tau_s": 20.0, "dir_sigma_deg": 8.0, "dir_tau_s": 60.0}},
    "current": {"to_deg": 90.0, "speed_mps": 0.3},
    "waves": {"height_m": 0.3, "period_s": 3.5, "from_deg": 10.0},
}
GOAL_US_PER_STEP = 25.0
GOAL_BOAT_STEPS = 2e6
STARTUP = (
    "import time; t0 = time.perf_counter(); "
    "from sail_sim.boat import load_boat; from sail_sim.simulator import Simulator; "
    "s = Simulator(load_boat('first_class_8')); s.step(0.0, 0.5); s.outputs(); "
    "print(time.perf_counter() - t0)"
)


def startup_s(cache_dir: str | None, aot: bool = False) -> float:
    env = dict(os.environ)
    env["SAILBOT_AOT"] = "1" if aot else "0"
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = cache_dir
    res = subprocess.run([sys.executable, "-c", STARTUP], capture_output=True, text=True, env=env, check=True)
    return float(res.stdout.strip().splitlines()[-1])


def time_steps(sim: object, n_boats: int, seconds: float) -> tuple[float, float]:
    """(wall, CPU) seconds per Simulator.step, measured over about ``seconds`` of wall time."""
    rng = np.random.default_rng(0)
    rudder = rng.uniform(-0.1, 0.1, n_boats) if n_boats > 1 else 0.05
    sheet = rng.uniform(0.3, 1.2, n_boats) if n_boats > 1 else 0.6
    for _ in range(20):
        sim.step(rudder, sheet)  # type: ignore[attr-defined]
    k = 0
    t0, c0 = time.perf_counter(), time.process_time()
    while True:
        for _ in range(50):
            sim.step(rudder, sheet)  # type: ignore[attr-defined]
        k += 50
        dt = time.perf_counter() - t0
        if dt > seconds:
            return dt / k, (time.process_time() - c0) / k


def batch_advance(sim: object, rudder: np.ndarray, sheet: np.ndarray, seconds: float) -> tuple[float, float, float]:
    """(first call s, wall s, CPU s per step) of ``sim.advance(20, ...)`` from the bench's start, for ``seconds``."""
    n = len(rudder)
    sim.reset(yaw_enu_rad=np.linspace(-np.pi, np.pi, n, endpoint=False), u_mps=2.0)  # type: ignore[attr-defined]
    t1 = time.perf_counter()
    sim.advance(2, rudder, sheet)  # type: ignore[attr-defined]
    first_s = time.perf_counter() - t1
    k, c0, t0 = 0, time.process_time(), time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        k += sim.advance(20, rudder, sheet)  # type: ignore[attr-defined]
    return first_s, (time.perf_counter() - t0) / k, (time.process_time() - c0) / k


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--boats", type=int, default=1000)
    ap.add_argument("--seconds", type=float, default=3.0, help="measuring time per figure (s)")
    ap.add_argument("--skip-startup", action="store_true", help="skip the cold/warm start-up measurement")
    args = ap.parse_args()

    from sail_sim.advance import max_threads
    from sail_sim.boat import load_boat
    from sail_sim.environment import environment_from_config
    from sail_sim.integrator import SCRATCH, rk4_step
    from sail_sim.simulator import Simulator

    print("sail_sim physics benchmark (first_class_8; gusts, current, waves and heel on; dt 0.05 s)")
    if not args.skip_startup:
        with tempfile.TemporaryDirectory(prefix="sailbot-numba-") as tmp:
            cold = startup_s(tmp)
            warm = startup_s(tmp)
        from sail_sim.aot import loader

        aot = min(startup_s(None, aot=True) for _ in range(3)) if loader.in_use() else math.nan
        print(f"  start-up (import + first step + outputs): ahead-of-time kernels {aot:.2f} s "
              f"({loader.status()}); numba's JIT: cold cache {cold:.1f} s (compile), warm cache {warm:.2f} s")

    boat = load_boat("first_class_8")
    sim = Simulator(boat, environment_from_config(ALL_FORCES, seed=1), n_boats=1, dt_s=0.05)
    sim.reset(u_mps=2.0)
    per, cpu = time_steps(sim, 1, args.seconds)
    rtf = 0.05 / per
    print(f"  1 boat:     {per * 1e6:7.2f} us/step  -> real-time factor {rtf:9.0f}x   "
          f"(goal >= 2000x, ratio {rtf / 2000.0:.2f}); CPU time {cpu * 1e6:.2f} us/step = {0.05 / cpu:.0f}x")

    n = args.boats
    sim = Simulator(boat, environment_from_config(ALL_FORCES, seed=1), n_boats=n, dt_s=0.05)
    sim.reset(yaw_enu_rad=np.linspace(-np.pi, np.pi, n, endpoint=False), u_mps=2.0)
    per, cpu = time_steps(sim, n, args.seconds)
    bs = n / per
    print(f"  {n} boats: {per * 1e3:7.3f} ms/step  -> {bs:10.3g} boat-steps/s (Simulator.step; goal >= "
          f"{GOAL_BOAT_STEPS:.0e}, ratio {bs / GOAL_BOAT_STEPS:.2f}); CPU time {n / cpu:.3g} boat-steps/s")

    # the bare kernel, environment held: what the physics itself costs
    w, c = sim._env_now()
    st = sim.state.copy()
    rud = np.zeros(n)
    sh = np.zeros(n)
    cmd_r = np.full(n, 0.05)
    cmd_s = np.full(n, 0.6)
    scratch = np.empty((n, SCRATCH))
    rk4_step(st, rud, cmd_r, cmd_s, sh, w, c, sim._wave, 0.0, 0.05, sim.params.P, scratch)
    for label, wave in (("all forces", sim._wave), ("calm water", np.zeros_like(sim._wave))):
        k = 0
        t0, c0 = time.perf_counter(), time.process_time()
        while time.perf_counter() - t0 < args.seconds:
            rk4_step(st, rud, cmd_r, cmd_s, sh, w, c, wave, k * 0.05, 0.05, sim.params.P, scratch)
            k += 1
        kern = (time.perf_counter() - t0) / k
        kcpu = (time.process_time() - c0) / k
        print(f"  {n} boats: {kern * 1e3:7.3f} ms/step  -> {n / kern:10.3g} boat-steps/s (bare RK4 kernel, "
              f"{label}); CPU time {n / kcpu:.3g} boat-steps/s")
    print(f"  per boat-step (calm, CPU) {kcpu / n * 1e9:.0f} ns = 4 force evaluations of {kcpu / n / 4 * 1e9:.0f} ns")

    # many steps in one compiled call (what the engines use between events), all forces, CPU time
    sim.reset(yaw_enu_rad=np.linspace(-np.pi, np.pi, n, endpoint=False), u_mps=2.0)
    rng = np.random.default_rng(0)
    rud, she = rng.uniform(-0.1, 0.1, n), rng.uniform(0.3, 1.2, n)
    sim.advance(2, rud, she)
    k, c0, t0 = 0, time.process_time(), time.perf_counter()
    while time.perf_counter() - t0 < args.seconds:
        k += sim.advance(20, rud, she)
    adv_cpu = (time.process_time() - c0) / k
    bs = n / adv_cpu
    print(f"  {n} boats: {n / ((time.perf_counter() - t0) / k):10.3g} boat-steps/s wall, {bs:.3g} CPU "
          f"(Simulator.advance, 20 steps a call, all forces; goal >= {GOAL_BOAT_STEPS:.0e}: ratio "
          f"{bs / GOAL_BOAT_STEPS:.2f}, {'met' if bs >= GOAL_BOAT_STEPS else 'NOT met'})")
    adv_wall = (time.perf_counter() - t0) / k
    # the vector kernels (sail_sim.vector): the same boats side by side in SIMD registers, one thread
    vec = Simulator(boat, environment_from_config(ALL_FORCES, seed=1), n_boats=n, dt_s=0.05, vector=True)
    first_s, v_wall, v_cpu = batch_advance(vec, rud, she, args.seconds)
    print(f"  {n} boats, vector kernels: {n / v_wall:10.3g} boat-steps/s wall, {n / v_cpu:.3g} CPU, one thread "
          f"(Simulator(vector=True).advance, 20 steps a call, all forces; {adv_cpu / v_cpu:.2f}x the scalar kernel's "
          f"CPU speed; goal >= {GOAL_BOAT_STEPS:.0e}: ratio {n / v_cpu / GOAL_BOAT_STEPS:.2f}, "
          f"{'met' if n / v_cpu >= GOAL_BOAT_STEPS else 'NOT met'}; first call {first_s:.1f} s: its compilation, "
          f"or numba's cache)")
    threads = max_threads()  # numba's limit: the CPUs this process may use, or NUMBA_NUM_THREADS
    if threads > 1:  # the same batch on every core (Simulator(threads=...), numba's parallel=True; same bits)
        par = Simulator(boat, environment_from_config(ALL_FORCES, seed=1), n_boats=n, dt_s=0.05, threads=threads)
        first_s, p_wall, p_cpu = batch_advance(par, rud, she, args.seconds)
        print(f"  {n} boats on {threads} threads: {n / p_wall:10.3g} boat-steps/s wall ({adv_wall / p_wall:.2f}x "
              f"the 1 thread's wall), {n / p_cpu:.3g} per CPU second (Simulator(threads={threads}).advance; "
              f"goal ratio {n / p_wall / GOAL_BOAT_STEPS:.2f} in wall time; first call {first_s:.1f} s: numba "
              f"import and its cache, or the compilation when cold)")
    one = Simulator(boat, environment_from_config(ALL_FORCES, seed=1), n_boats=1, dt_s=0.05)
    one.reset(u_mps=2.0)
    one.advance(2, 0.05, 0.6)
    k, c0, t0 = 0, time.process_time(), time.perf_counter()
    while time.perf_counter() - t0 < args.seconds:
        k += one.advance(2000, 0.05, 0.6)
    one_cpu = (time.process_time() - c0) / k
    print(f"  1 boat:     {one_cpu * 1e6:7.2f} us/step CPU (Simulator.advance, 2000 steps a call) -> "
          f"{0.05 / one_cpu:,.0f}x real time: the bare single-boat kernel bench/mission.py compares with")

    import arith

    limit_ns, account = arith.limit_ns_per_boat_step(sim.params.P)
    got_ns = adv_cpu / n * 1e9
    print(f"  limit: {account}")
    print(f"  kernel {got_ns:.0f} ns of CPU per boat-step (1,000 boats, all forces) against its arithmetic "
          f"{limit_ns:.0f} ns: {limit_ns / got_ns:.0%} of the limit ({got_ns / limit_ns:.2f}x it); "
          f"2e6 boat-steps/s needs {1e9 / GOAL_BOAT_STEPS:.0f} ns (one boat's evaluation is mostly one chain of "
          f"dependent operations, which no core pipelines fully: bench/math_floor.py times this kernel with its "
          f"math made cheaper or free)")
    vec_ns = v_cpu / n * 1e9
    print(f"  vector kernels {vec_ns:.0f} ns of CPU per boat-step: {limit_ns / vec_ns:.1f}x faster than the scalar "
          f"arithmetic limit ({limit_ns:.0f} ns), as 8 boats share each instruction (AVX-512; 4 on AVX2); its "
          f"math is sail_sim.vecmath's polynomials, no library calls")
    print(f"  load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
