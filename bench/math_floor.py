"""What the 1,000-boat batch would cost with cheaper math: the same kernel source on counterfactual math.

Issue 18 asks for 2 x 10^6 boat-steps/s on one core (500 ns a boat-step) and allows a documented
tolerance where a change of bits buys speed. This bench measures how far cheaper math goes in the
scalar kernel, one boat after another: not far, because one boat's evaluation is a chain of
dependent operations. What reaches the target is the same cheaper math with the boats side by side
in SIMD registers (:mod:`sail_sim.vector`, ``bench/physics.py``'s vector figure). It compiles the RK4 kernel (:func:`sail_sim.integrator.rk4_step`) three times, unchanged, on
three ``math`` modules, and times each on the same 1,000 boats (``bench/physics.py``'s batch: gusts,
current, waves, heel; the environment held):

- ``libm``: the model as it is (numba's JIT; the same IR as the ahead-of-time build);
- ``inline``: ``sin``, ``cos`` and ``atan2`` as inline polynomials (``bench/inline_math.py``), the
  other calls the library's: the model with a tolerance on its trigonometry;
- ``free``: also ``log10``, ``log``, ``exp``, ``tanh``, ``cosh`` and ``sinh`` one or two operations
  each (wrong values): a bound on any cheaper math, not a model. ``x ** y`` stays ``pow``.

Each runs in a process of its own (``SAILBOT_AOT=0``, numba's cache in a temporary folder): the
physics modules' ``math`` global is swapped before their kernels compile. Inputs (parameters, state,
wind, current, waves) are made once with the real math and handed over in a file, so every variant
steps the same boats. Figures: CPU ns per boat-step (best of 5 runs of 200 steps, the rounds
interleaved), the compiled evaluation's operation count and math calls (``bench/arith.py``), the
largest state difference from ``libm`` after 10 s, and the ratio to the 500 ns the target needs.

Usage: ``.venv/bin/python bench/math_floor.py [--rounds 3]``: about 5 minutes, most of it the first round's
compilations (later rounds load them from the cache). Prints figures
and ratios, asserts nothing.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
MODES = ("libm", "inline", "free")
STEPS = 200
DT_S = 0.05
TARGET_NS = 500.0
PATCHED = ("wing", "sailplan", "hull", "heel", "delft", "sail", "model", "integrator")
"""The sail_sim modules whose kernels one RK4 step compiles: their ``math`` global is swapped."""


def make_inputs(path: Path, n_boats: int) -> None:
    """The batch of ``bench/physics.py`` (1,000 boats, all forces) after one step, saved to ``path`` (.npz)."""
    sys.path.insert(0, str(HERE))
    from physics import ALL_FORCES

    from sail_sim.boat import load_boat
    from sail_sim.environment import environment_from_config
    from sail_sim.simulator import Simulator

    sim = Simulator(load_boat("first_class_8"), environment_from_config(ALL_FORCES, seed=1), n_boats=n_boats,
                    dt_s=DT_S)
    sim.reset(yaw_enu_rad=np.linspace(-np.pi, np.pi, n_boats, endpoint=False), u_mps=2.0)
    sim.step(0.05, 0.6)
    wind, current = sim._env_now()
    np.savez(path, P=sim.params.P, state=sim.state, wind=wind, current=current, wave=sim._wave)


def child(mode: str, inputs: Path, out: Path, count: bool) -> None:
    """Measure one variant: print ``ns_per_boat_step basic_ops calls`` and save the state after STEPS steps.

    Without ``count`` the operation count (a compilation of its own, about 20 s) is left out (``0 -``).
    """
    import importlib
    import types

    d = np.load(inputs)
    if mode != "libm":
        sys.path.insert(0, str(HERE))
        import inline_math

        fake = types.ModuleType("inline_math")
        fake.__dict__.update({k: v for k, v in vars(inline_math).items() if not k.startswith("__")})
        for name in PATCHED:
            importlib.import_module(f"sail_sim.{name}").math = fake  # before any kernel of theirs compiles
    from sail_sim.integrator import SCRATCH, rk4_step

    n = d["state"].shape[0]
    args = (np.zeros(n), np.full(n, 0.05), np.full(n, 0.6), np.zeros(n), d["wind"], d["current"], d["wave"])
    scratch = np.empty((n, SCRATCH))
    st = d["state"].copy()
    rk4_step(st, *args, 0.0, DT_S, d["P"], scratch)  # compiles
    best = math.inf
    for _ in range(5):
        st = d["state"].copy()
        rudder = np.zeros(n)
        c0 = time.process_time()
        for k in range(STEPS):
            rk4_step(st, rudder, *args[1:], k * DT_S, DT_S, d["P"], scratch)
        best = min(best, (time.process_time() - c0) / STEPS / n * 1e9)
    np.save(out, st)
    if not count:
        print(f"{best:.1f} 0 -")
        return
    sys.path.insert(0, str(HERE))
    import arith

    basic, calls = arith.op_counts(d["P"])
    call_txt = ",".join(f"{v}x{k}" for k, v in sorted(calls.items())) or "none"
    print(f"{best:.1f} {basic} {call_txt}")


def trig_errors() -> str:
    """The inline functions' largest errors against the library's on 200,001 points (a line of text)."""
    sys.path.insert(0, str(HERE))
    import inline_math as im

    xs = np.linspace(-4.0 * math.pi, 4.0 * math.pi, 200_001)
    e_sin = max(abs(im.sin(x) - math.sin(x)) for x in xs)
    e_cos = max(abs(im.cos(x) - math.cos(x)) for x in xs)
    e_atan = max(abs(im.atan2(math.sin(a), 3.0 * math.cos(a)) - math.atan2(math.sin(a), 3.0 * math.cos(a)))
                 for a in np.linspace(-math.pi, math.pi, 200_001))
    return f"largest errors against libm: sin {e_sin:.1e}, cos {e_cos:.1e}, atan2 {e_atan:.1e} rad"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds of the three variants")
    ap.add_argument("--boats", type=int, default=1000)
    ap.add_argument("--child", choices=MODES, help=argparse.SUPPRESS)
    ap.add_argument("--inputs", type=Path, help=argparse.SUPPRESS)
    ap.add_argument("--out", type=Path, help=argparse.SUPPRESS)
    ap.add_argument("--count", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.child, args.inputs, args.out, args.count)
        return 0
    if args.rounds < 1 or args.boats < 1:
        ap.error(f"--rounds and --boats must be >= 1 (got {args.rounds}, {args.boats})")
    from tqdm import tqdm

    print(f"counterfactual math, {args.boats} boats, all forces, {STEPS} steps of {DT_S} s, CPU time:")
    with tempfile.TemporaryDirectory(prefix="math_floor_") as tmp:
        t = Path(tmp)
        make_inputs(t / "in.npz", args.boats)
        env = dict(os.environ, SAILBOT_AOT="0")
        ns: dict[str, list[float]] = {m: [] for m in MODES}
        info: dict[str, tuple[int, str]] = {}
        bar = tqdm(total=args.rounds * len(MODES), desc="variants", unit="run", leave=False, file=sys.stderr)
        for rnd in range(args.rounds):
            for mode in MODES:
                e = dict(env, NUMBA_CACHE_DIR=str(t / f"cache_{mode}"))
                if mode == "free":
                    e["SAILBOT_INLINE_MATH_FREE"] = "1"
                res = subprocess.run([sys.executable, __file__, "--child", mode, "--inputs", str(t / "in.npz"),
                                      "--out", str(t / f"{mode}.npy"), *(["--count"] if rnd == 0 else [])],
                                     env=e, capture_output=True, text=True)
                if res.returncode != 0:
                    bar.close()
                    print(f"variant {mode!r} failed (exit {res.returncode}):\n{res.stderr[-2000:]}", file=sys.stderr)
                    return 1
                got, basic, calls = res.stdout.split()[-3:]
                ns[mode].append(float(got))
                if rnd == 0:
                    info[mode] = (int(basic), calls)
                bar.update()
        bar.close()
        ref = np.load(t / "libm.npy")
        for mode in MODES:
            st = np.load(t / f"{mode}.npy")
            diff = np.max(np.abs(st - ref), axis=0)
            best = min(ns[mode])
            basic, calls = info[mode]
            print(f"  {mode:6s} {best:6.0f} ns/boat-step (rounds {', '.join(f'{v:.0f}' for v in ns[mode])}) "
                  f"-> {1e9 / best:.3g} boat-steps/s, {TARGET_NS / best:.2f} of the target's speed; "
                  f"x{min(ns['libm']) / best:.2f} libm's speed; one evaluation {basic} basic ops, "
                  f"calls {calls.replace(',', ' ')}")
            if mode != "libm":
                print(f"         after {STEPS * DT_S:.0f} s: largest difference from libm {diff[0]:.1e} m east, "
                      f"{diff[2]:.1e} rad yaw, {diff[3]:.1e} m/s surge, {diff[6]:.1e} rad heel")
    print(f"  {trig_errors()}")
    print(f"  2e6 boat-steps/s needs {TARGET_NS:.0f} ns; load average {os.getloadavg()[0]:.2f} on "
          f"{os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
