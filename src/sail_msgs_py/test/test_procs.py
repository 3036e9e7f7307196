"""Process supervision: start, log, wait, stop in order, and the DDS environment."""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest

from sail_msgs_py.errors import ProcessError
from sail_msgs_py.procs import NodeProcess, ProcessGroup, ros_env


def test_ros_env_defaults_and_respects_the_user() -> None:
    env = ros_env(base={"PATH": "/bin"})
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    env = ros_env(base={"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}, domain_id=7)
    assert env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET" and env["ROS_DOMAIN_ID"] == "7"
    with pytest.raises(ProcessError, match="0-101"):
        ros_env(domain_id=200)


def test_conftest_isolates_dds() -> None:
    import os

    assert os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
    assert 0 <= int(os.environ["ROS_DOMAIN_ID"]) <= 101


SLEEPER = (
    "import signal, sys, time\n"
    "print('ready', flush=True)\n"
    "signal.signal(signal.SIGINT, lambda *a: (print('got SIGINT', flush=True), sys.exit(3)))\n"
    "time.sleep(60)\n"
)
STUBBORN = (
    "import signal, time\n"
    "signal.signal(signal.SIGINT, signal.SIG_IGN); signal.signal(signal.SIGTERM, signal.SIG_IGN)\n"
    "print('ready', flush=True)\n"
    "time.sleep(60)\n"
)


def test_group_stops_in_reverse_order_and_logs(tmp_path: Path) -> None:
    with ProcessGroup(log_dir=tmp_path) as group:
        a = group.start_exe("a", [sys.executable, "-c", SLEEPER])
        b = group.start_exe("b", [sys.executable, "-c", SLEEPER])
        a.wait_for_log("ready", 20)
        b.wait_for_log("ready", 20)
        codes = group.stop_all(timeout_s=5)
    assert list(codes) == ["b", "a"]
    assert codes == {"a": 3, "b": 3}
    assert "got SIGINT" in a.tail()[-1]


def test_stop_escalates_to_sigkill(tmp_path: Path) -> None:
    p = NodeProcess("stubborn", [sys.executable, "-c", STUBBORN], tmp_path / "s.log").start()
    p.wait_for_log("ready", 20)
    t0 = time.monotonic()
    code = p.stop(timeout_s=0.5)
    assert code == -9 and not p.alive
    assert time.monotonic() - t0 < 10


def test_wait_for_log_reports_death_with_last_lines(tmp_path: Path) -> None:
    p = NodeProcess("crasher", [sys.executable, "-c", "print('boom happened'); raise SystemExit(4)"],
                    tmp_path / "c.log").start()
    with pytest.raises(ProcessError, match=r"crasher exited with code 4[\s\S]*boom happened"):
        p.wait_for_log("never", 20)


def test_missing_executable(tmp_path: Path) -> None:
    with pytest.raises(ProcessError, match="cannot start"):
        NodeProcess("ghost", ["/no/such/exe"], tmp_path / "g.log").start()
