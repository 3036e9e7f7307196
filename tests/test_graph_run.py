"""`sailbot run --engine graph`: the ROS graph as separate processes, against the in-process engine.

Real node processes over real DDS (loopback, a domain per test worker).
Free-running runs assert only what holds under any timing (marks reached, a
complete bag, clean shutdown); ``bench/graph.py`` measures how fast it can go.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sail_bringup.engine.inprocess import run_inprocess
from sail_bringup.engine.registry import RunOptions
from sail_bringup.graph.run import GraphOptions, run_graph
from sail_bringup.graph.specs import PILOT_NODES, SENSOR_NODES
from sail_bringup.mission import load_mission

pytestmark = [pytest.mark.ros, pytest.mark.slow]
REPO = Path(__file__).resolve().parents[1]
SHORT = REPO / "tests" / "data" / "graph_short.yaml"
SAILBOT = Path(sys.executable).with_name("sailbot")
RTF = 5.0


def node_pids(run_dir: Path) -> list[int]:
    """Processes whose command line names this run's parameter folder (the graph's nodes)."""
    res = subprocess.run(["pgrep", "-f", str(run_dir / "params")], capture_output=True, text=True)
    return [int(p) for p in res.stdout.split()]


def test_the_free_running_graph_sails_the_course_and_shuts_down_cleanly(tmp_path: Path) -> None:
    """Free-running, only what holds under any timing: every mark reached, a complete bag, the plots,
    every node exited 0 and none is left, the simulation paused before the nodes stopped."""
    mission = load_mission(SHORT)
    got = run_graph(mission, tmp_path / "graph", RunOptions(progress=False), GraphOptions(real_time_factor=RTF))
    t_graph = [w["validated_s"] for w in got.summary["waypoints"]]
    assert all(t is not None for t in t_graph), f"graph run missed a mark: {t_graph}"
    assert got.success and got.summary["engine"] == "graph"
    details = got.summary["engine_details"]
    assert all(code == 0 for code in details["node_exit_codes"].values()), details["node_exit_codes"]
    assert details["stopped_by"] == "mission end"
    assert set(details["overruns"]) == {"sim_node", "guidance_node", "heading_controller_node"}  # their reports
    # the summary has the in-process engine's key set (one builder)
    ref = run_inprocess(mission, tmp_path / "inprocess", RunOptions(progress=False, plots=False))
    assert set(got.summary) == set(ref.summary)
    assert got.summary["events"]["waypoint"] == len(t_graph)  # the pilot's events reached the launcher
    # the bag holds the run, and the plots were drawn from it
    assert (got.files["bag"] / "metadata.yaml").is_file()
    assert (tmp_path / "graph" / "plots" / "track.png").is_file()
    assert (tmp_path / "graph" / "params" / "sim_node.yaml").is_file()
    assert node_pids(tmp_path / "graph") == []
    # the launcher paused the simulation before it stopped the nodes: nothing ran on past the mission
    sim_log = (tmp_path / "graph" / "logs" / "sim_node.log").read_text()
    assert "paused at t = " in sim_log.split("running at t = ", 1)[1], sim_log[-2000:]


def start_run(out: Path, *extra: str) -> subprocess.Popen[str]:
    return subprocess.Popen([str(SAILBOT), "run", str(SHORT), "--engine", "graph", "--out", str(out),
                             "--rtf", str(RTF), "--no-progress", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=os.environ.copy(),
                            start_new_session=True)


def wait_running(out: Path, proc: subprocess.Popen[str], timeout_s: float = 90.0) -> None:
    log = out / "logs" / "sim_node.log"
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if log.is_file() and "running at t" in log.read_text():
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.2)
    raise AssertionError(f"the simulator was never unpaused; {log} says: {log.read_text() if log.exists() else ''}")


def test_ctrl_c_leaves_a_readable_bag_and_no_process(tmp_path: Path) -> None:
    out = tmp_path / "run"
    proc = start_run(out)
    wait_running(out, proc)
    time.sleep(3.0)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert node_pids(out) == []
    info = subprocess.run([str(SAILBOT), "bag", "info", str(out / "bag")], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0, info.stderr
    assert "/sim/odom" in info.stdout
    summary = json.loads((out / "summary.json").read_text())
    assert summary["engine_details"]["stopped_by"] == "interrupt"


def test_a_dead_node_stops_the_run_and_is_named(tmp_path: Path) -> None:
    out = tmp_path / "run"
    proc = start_run(out)
    wait_running(out, proc)
    victims = subprocess.run(["pgrep", "-f", str(out / "params" / "gps_node.yaml")], capture_output=True,
                             text=True).stdout.split()
    assert victims, "gps_node not found"
    for pid in victims:
        os.kill(int(pid), signal.SIGKILL)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert "node 'gps_node' exited with code -9" in err
    assert node_pids(out) == []
    assert (out / "bag" / "metadata.yaml").is_file(), "the bag must still be finalised"


def _exited(pid: int) -> bool:
    """Gone, or a zombie waiting for a reaper (an orphan's new parent may be slow to reap it)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except FileNotFoundError:
        return True


def _node_arg(argv: list[bytes]) -> str | None:
    """The node name a process was given (``-r __node:=NAME``), or None."""
    return next((a.decode().removeprefix("__node:=") for a in argv if a.startswith(b"__node:=")), None)


def _where(pid: int, run_dir: Path) -> str:
    """Which node ``pid`` is, what each of its threads waits in (kernel wchan), and its log's last lines."""
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
        threads = sorted(Path(f"/proc/{pid}/task").iterdir())
        waits = [f"{(t / 'comm').read_text().strip()}:{(t / 'wchan').read_text().strip() or '-'}" for t in threads]
    except OSError as exc:
        return f"{pid}: gone while looked at ({exc})"
    node = _node_arg(argv) or " ".join(a.decode() for a in argv[:6])
    log = run_dir / "logs" / f"{node}.log"
    tail = log.read_text(errors="replace").splitlines()[-5:] if log.is_file() else []
    return f"{pid} {node}: threads {', '.join(waits)}; log tail: {tail}"


@pytest.mark.solo  # a 5 s bound on nine processes' DDS teardown: not while the other worker takes the CPU
def test_a_sigkilled_launcher_leaves_no_node_behind(tmp_path: Path) -> None:
    """SIGKILL gives the launcher no chance to clean up: every node must still stop, within 5 s."""
    out = tmp_path / "run"
    proc = start_run(out)
    try:
        wait_running(out, proc)
        pids = node_pids(out)
        assert len(pids) >= 9, f"expected the graph's nodes, found {pids}"
        os.kill(proc.pid, signal.SIGKILL)
        proc.communicate(timeout=30)
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline and not all(_exited(p) for p in pids):
            time.sleep(0.05)
        survivors = [p for p in pids if not _exited(p)]
        assert not survivors, ("nodes outlived the SIGKILLed launcher by more than 5 s:\n"
                               + "\n".join(_where(p, out) for p in survivors))
    finally:
        for pid in node_pids(out):  # never leave a node running, even when the test fails
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)


def test_sigterm_stops_the_run_like_ctrl_c(tmp_path: Path) -> None:
    out = tmp_path / "run"
    proc = start_run(out)
    try:
        wait_running(out, proc)
        proc.send_signal(signal.SIGTERM)
        # a hang guard, not a timing goal: stopping the nodes and plotting the bag took 35 s at load 14
        _, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "sailbot run: interrupted" in err
    assert node_pids(out) == []
    assert json.loads((out / "summary.json").read_text())["engine_details"]["stopped_by"] == "interrupt"
    assert (out / "bag" / "metadata.yaml").is_file(), "the bag must be finalised"


TIMED_NODES = {"sim_node", *SENSOR_NODES.values(), *PILOT_NODES}


def _node_name(pid: int) -> str:
    return _node_arg(Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")) or str(pid)


def _thread_policies(pid: int) -> set[tuple[int, int]]:
    """(policy, real-time priority) of every thread of ``pid`` (Fast DDS's and rclpy's included)."""
    out = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        with contextlib.suppress(OSError):  # a thread that has just ended
            tid = int(task.name)
            out.add((os.sched_getscheduler(tid), os.sched_getparam(tid).sched_priority))
    return out


@pytest.mark.solo  # real-time nodes come before every other test's processes: not beside them
@pytest.mark.skipif(not hasattr(os, "sched_getscheduler"), reason="no real-time scheduling API (not Linux)")
def test_realtime_runs_the_timed_nodes_at_fifo_priority_and_the_observers_as_before(tmp_path: Path) -> None:
    """``--realtime``: every thread of the simulator, the sensor emulators and the pilot nodes runs under
    SCHED_FIFO 10 where the machine permits it (root here in CI; else none does, and the run says so); the bag
    recorder keeps its normal policy; summary.json records what each node got."""
    import resource

    soft = resource.getrlimit(resource.RLIMIT_RTPRIO)[0]
    permitted = os.geteuid() == 0 or soft == resource.RLIM_INFINITY or soft >= 10
    out = tmp_path / "run"
    proc = start_run(out, "--realtime", "--no-plots")
    try:
        wait_running(out, proc)
        policies = {_node_name(pid): _thread_policies(pid) for pid in node_pids(out)}
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert TIMED_NODES | {"bag_recorder"} <= set(policies), sorted(policies)
    # every thread at FIFO 10, and the guard (sail_msgs_py.rtguard) one above them
    want = {(os.SCHED_FIFO, 10), (os.SCHED_FIFO, 11)} if permitted else {(os.SCHED_OTHER, 0)}
    assert {n: p for n, p in policies.items() if n in TIMED_NODES} == dict.fromkeys(TIMED_NODES, want)
    assert policies["bag_recorder"] == {(os.SCHED_OTHER, 0)}
    rt = json.loads((out / "summary.json").read_text())["engine_details"]["realtime"]
    assert rt["priority"] == 10
    assert set(rt["granted" if permitted else "refused"]) == TIMED_NODES
    assert rt["refused" if permitted else "granted"] == [] and rt["dropped"] == []
    assert ("warning: --realtime: SCHED_FIFO 10 was not permitted" in err) is not permitted
