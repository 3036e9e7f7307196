"""``sailbot mcu`` as a process: bad input exits 2 with a clear message; it runs, logs readiness and stops."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from sail_drivers.bridge.ptylink import PtyEnd
from sail_drivers.mcu.core import READY_PATTERN
from sail_msgs_py.procs import ProcessGroup

CLI = [sys.executable, "-m", "sail_bringup.cli.main", "mcu"]


def mcu(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=60)


@pytest.mark.parametrize(("extra", "message"), [
    (["--time-scale", "0"], "--time-scale 0.0 must be > 0"),
    (["--time-scale", "5000"], "time scale 5000.0: must be in (0, 1000]"),
    (["--duration", "-1"], "--duration -1.0 must be > 0 s"),
    (["--compass-timeout", "0"], "--compass-timeout 0.0 must be in (0, 5] s"),
    (["--gps-port", "tcp://x:1"], "gps port = 'tcp://x:1': unknown pyserial URL scheme 'tcp'"),
    (["--baud", "1234"], "gps baud = 1234: not a standard baud rate"),
    (["--mission", "no_such_mission"], "no_such_mission"),
    (["--pilot", "nope"], "nope"),
])
def test_bad_input_is_refused_with_exit_2(extra: list[str], message: str, tmp_path: Path) -> None:
    base = {"--gps-port": str(tmp_path / "g"), "--wind-port": str(tmp_path / "w"),
            "--compass-port": str(tmp_path / "c"), "--mission": "default", "--log": str(tmp_path / "l.csv")}
    for k, v in zip(extra[::2], extra[1::2], strict=True):
        base[k] = v
    r = mcu(*[x for kv in base.items() for x in kv])
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith("sailbot mcu: error: ") and message in r.stderr, r.stderr
    assert not (tmp_path / "l.csv").exists()  # nothing half-started


def test_mcu_process_logs_ready_and_stops_on_sigterm(tmp_path: Path) -> None:
    ends = {p: PtyEnd(tmp_path / p) for p in ("gps", "wind", "compass")}
    with ProcessGroup(tmp_path / "logs") as group:
        p = group.start_exe("mcu", [*CLI, "--gps-port", ends["gps"].path, "--wind-port", ends["wind"].path,
                                    "--compass-port", ends["compass"].path, "--mission", "default",
                                    "--time-scale", "10", "--log", str(tmp_path / "mcu.csv")])
        p.wait_for_log(READY_PATTERN, 60)
        polls = b""
        for _ in range(40):
            polls += ends["compass"].read(0.05)
        assert polls.count(0x50) >= 10  # 0.5 s MCU period at time scale 10: ~20 per wall second
        assert p.stop(10.0) == 0
    assert "mcu: stopped" in p.log_text()
    assert (tmp_path / "mcu.csv").read_text().startswith("wall_time_s,stamp_s,mode")
    for e in ends.values():
        e.remove()
