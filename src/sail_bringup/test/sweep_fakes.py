"""A stand-in engine for the sweep unit tests (never used by shipped code).

``fake_engine(mission, out_dir, options)`` has the in-process engine's signature and writes a small
trajectory.csv and summary.json. Its results are a deterministic function of the mission, so the tests
can predict them: the boat sails straight at ``SPEED_MPS`` minus a slowdown that grows with the compass
period, plus a seed-dependent jitter; a mark farther than ``duration_s`` allows is not reached.
A mission with ``seed == FAIL_SEED`` raises, to test failed runs; ``seed == CRASH_SEED`` kills its
process without a Python error (``os._exit``), to test a dying worker.
"""

from __future__ import annotations

import json
import math
import random
from pathlib import Path

from sail_bringup.engine.registry import RunResult

SPEED_MPS = 2.0
FAIL_SEED = 13
CRASH_SEED = 66


def speed_of(compass_s: float, seed: int) -> float:
    """The fake boat speed, m/s: slower with a longer compass period, jittered by the seed."""
    return SPEED_MPS / (1.0 + 0.1 * compass_s) * (1.0 + 0.01 * random.Random(seed).uniform(-1.0, 1.0))


def fake_engine(mission, out_dir: Path, options) -> RunResult:
    if mission.seed == CRASH_SEED:
        import os

        os._exit(3)
    if mission.seed == FAIL_SEED:
        raise RuntimeError(f"fake engine: seed {FAIL_SEED} always fails")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    compass_s = float(mission.pilot.get("periods", {}).get("compass_s", 0.5))
    v = speed_of(compass_s, mission.seed)
    e, n, t = mission.start.east_m, mission.start.north_m, 0.0
    rows, marks = [], []
    for w in mission.waypoints:
        d = math.hypot(w.east_m - e, w.north_m - n) - w.radius_m
        t_leg = d / v
        steps = max(2, int(t_leg // 10))
        for k in range(steps):
            f = k / steps
            if t + f * t_leg > mission.duration_s:
                break
            rows.append((t + f * t_leg, e + f * (w.east_m - e), n + f * (w.north_m - n), v))
        if t + t_leg > mission.duration_s:
            marks.append({"name": w.name, "validated_s": None})
            t = mission.duration_s
            break
        t += t_leg
        e, n = w.east_m, w.north_m
        marks.append({"name": w.name, "validated_s": t})
    marks += [{"name": w.name, "validated_s": None} for w in mission.waypoints[len(marks):]]
    with (out / "trajectory.csv").open("w") as f:
        f.write("t_s,east_m,north_m,vmg_mps\n")
        for r in rows:
            f.write(",".join(f"{x:.3f}" for x in r) + "\n")
    summary = {"waypoints": marks, "distance_m": v * t, "tacks": mission.seed % 3, "jibes": 0,
               "mean_vmg_mps": v, "pilot": mission.strategy}
    (out / "summary.json").write_text(json.dumps(summary, sort_keys=True))
    success = all(m["validated_s"] is not None for m in marks)
    return RunResult(out_dir=out, summary=summary, success=success, wall_time_s=0.0, sim_time_s=t)


def tiny_mission(duration_s: float = 1000.0) -> dict:
    """A two-mark mission mapping in local metres (valid without the physics core)."""
    return {
        "name": "tiny",
        "boat": "first_class_8",
        "origin": {"lat_deg": 43.0, "lon_deg": 5.0},
        "start": {"east_m": 0.0, "north_m": 0.0, "heading_deg": 0.0},
        "waypoints": {"radius_m": 25.0, "points": [
            {"name": "WP1", "east_m": 0.0, "north_m": 800.0},
            {"name": "WP2", "east_m": 0.0, "north_m": 0.0},
        ]},
        "pilot": {"strategy": "layline", "periods": {"compass_s": 0.5}},
        "duration_s": duration_s,
        "seed": 0,
    }


def pid_after(delay_s: float) -> int:
    """Sleep ``delay_s`` and return this process's id (which worker ran it)."""
    import os
    import time

    time.sleep(delay_s)
    return os.getpid()


def die(_: object) -> None:
    """Kill the worker process that runs it, without a Python error (for executor tests)."""
    import os

    os._exit(3)
