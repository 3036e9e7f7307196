"""The commands that run the physics start without numba (the ahead-of-time kernels), with the JIT's results.

Each command runs in a fresh interpreter through the CLI's own ``main`` and reports afterwards whether
numba was imported: a kernel call the build does not cover would import it (and run correctly, through
numba's JIT), so this is where a gap in :mod:`sail_sim.aot.workload` shows.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

WRAP = """
import sys
from sail_bringup.cli.main import main
code = main(sys.argv[1:])
from sail_sim.aot import loader
print("AOT-REPORT", code, "numba" in sys.modules, loader.in_use(), loader.status())
"""

OPEN_LOOP = ["open-loop", "--boat", "first_class_8", "--wind-from-deg", "0", "--wind-mps", "5", "--rudder-deg", "3",
             "--sheet-deg", "30", "--gust-speed-sigma-mps", "0.8", "--current-mps", "0.3", "--waves-height-m", "0.3",
             "--waves-period-s", "3.5", "--duration", "300"]


def _command(args: list[str], aot: bool = True) -> tuple[int, bool, bool]:
    env = {**os.environ, "SAILBOT_AOT": "1" if aot else "0"}
    res = subprocess.run([sys.executable, "-c", WRAP, *args], capture_output=True, text=True, env=env, timeout=900)
    report = [ln for ln in res.stdout.splitlines() if ln.startswith("AOT-REPORT")]
    assert report, f"exit {res.returncode}\n{res.stdout[-2000:]}\n{res.stderr[-3000:]}"
    _, code, numba_in, used, *status = report[-1].split()
    assert used == str(aot), " ".join(status)
    return int(code), numba_in == "True", used == "True"


def test_open_loop_runs_without_numba_and_writes_the_jits_csv(tmp_path: Path) -> None:
    code, numba_in, _ = _command([*OPEN_LOOP, "--out", str(tmp_path / "aot.csv")])
    assert code == 0
    assert not numba_in, "a kernel call outside the ahead-of-time build imported numba"
    code, numba_in, _ = _command([*OPEN_LOOP, "--out", str(tmp_path / "jit.csv")], aot=False)
    assert code == 0 and numba_in
    assert (tmp_path / "aot.csv").read_bytes() == (tmp_path / "jit.csv").read_bytes()


def test_the_default_mission_in_process_runs_without_numba_and_matches_the_jit(tmp_path: Path) -> None:
    outs = {}
    for aot in (True, False):
        out = tmp_path / ("aot" if aot else "jit")
        code, numba_in, _ = _command(["run", "default", "--engine", "inprocess", "--out", str(out), "--no-progress",
                                      "--no-plots"], aot=aot)
        assert code == 0
        assert numba_in is not aot
        outs[aot] = out
    for name in ("summary.json", "trajectory.csv", "events.csv", "pilot_log.csv"):
        assert (outs[True] / name).read_bytes() == (outs[False] / name).read_bytes(), name
