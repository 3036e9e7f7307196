"""Process supervision: start, log, wait, stop in order, and the DDS environment."""

from __future__ import annotations

import os
import shutil
import subprocess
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


SUPERVISOR = (
    "import sys, time\n"
    "from pathlib import Path\n"
    "from sail_msgs_py.procs import ProcessGroup\n"
    "g = ProcessGroup(log_dir=Path(sys.argv[1]))\n"
    "a = g.start_exe('exe', [sys.executable, '-c', 'import time; print(\"ready\", flush=True); time.sleep(120)'])\n"
    "b = g.start_python('mod', 'http.server', ['--bind', '127.0.0.1', '0'])\n"
    "a.wait_for_log('ready', 30)\n"
    "print(a.pid, b.pid, flush=True)\n"
    "time.sleep(120)\n"
)


def _gone(pid: int) -> bool:
    """Exited (a zombie waiting for a reaper counts as exited)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] == "Z"
    except FileNotFoundError:
        return True


def test_children_die_with_a_supervisor_killed_by_sigkill(tmp_path: Path) -> None:
    import os
    import signal
    import subprocess

    sup = subprocess.Popen([sys.executable, "-c", SUPERVISOR, str(tmp_path)], stdout=subprocess.PIPE, text=True)
    try:
        line = sup.stdout.readline() if sup.stdout else ""
        pids = [int(x) for x in line.split()]
        assert len(pids) == 2 and not any(_gone(p) for p in pids), line
        os.kill(sup.pid, signal.SIGKILL)
        sup.wait(10)
        deadline = time.monotonic() + 5.0
        while not all(_gone(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert all(_gone(p) for p in pids), f"children {pids} outlived their SIGKILLed supervisor by 5 s"
    finally:
        if sup.poll() is None:
            sup.kill()


def test_lifeline_does_not_start_an_orphan_and_explains_its_arguments() -> None:
    import subprocess

    lifeline = [sys.executable, "-m", "sail_msgs_py.lifeline"]
    # this test's process is the parent, not pid 1: the child must not start
    res = subprocess.run([*lifeline, "--parent", "1", "--", sys.executable, "-c", "print('started')"],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 143 and "started" not in res.stdout
    assert "lifeline: parent 1 is gone; not starting" in res.stderr
    res = subprocess.run([*lifeline, "--parent", "x", "-m"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and \
        "usage: python -m sail_msgs_py.lifeline --parent PID [--nice N | --realtime P] -m MODULE" in res.stderr
    res = subprocess.run([*lifeline, "--parent", "1", "--nice", "25", "--", "true"], capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == 2 and "--nice '25': allowed 0-19" in res.stderr
    res = subprocess.run([*lifeline, "--parent", "1", "--realtime", "0", "--", "true"], capture_output=True,
                         text=True, timeout=60)
    assert res.returncode == 2 and "--realtime '0': allowed 1-99" in res.stderr
    res = subprocess.run([*lifeline, "--parent", "1", "--nice", "5", "--realtime", "5", "--", "true"],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "--nice and --realtime: give one or the other" in res.stderr
    res = subprocess.run([*lifeline, "--parent", str(os.getpid()), "--realtime", "5", "--", "true"],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 2 and "--realtime runs a Python module (-m MODULE)" in res.stderr
    res = subprocess.run([*lifeline, "--help"], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and "SIGTERM" in res.stdout


NICE_REPORT = (
    "import os, threading\n"
    "box = []\n"
    "t = threading.Thread(target=lambda: box.append(os.getpriority(os.PRIO_PROCESS, 0)))\n"
    "t.start(); t.join()\n"
    "group = open('/proc/self/autogroup').read().split()[-1] if os.path.exists('/proc/self/autogroup') else 'none'\n"
    "print('nice', os.nice(0), 'thread', box[0], 'autogroup', group, flush=True)\n"
)


def test_a_process_started_with_nice_runs_every_thread_at_that_priority(tmp_path: Path) -> None:
    with ProcessGroup(tmp_path) as group:
        low = group.start_exe("low", [sys.executable, "-c", NICE_REPORT], nice=10)
        plain = group.start_exe("plain", [sys.executable, "-c", NICE_REPORT])
        for p in (low, plain):
            p.wait_for_log(r"autogroup \S+", 60)
    own = os.nice(0)
    low_words, plain_words = low.log_text().split(), plain.log_text().split()
    assert low_words[1] == str(min(19, own + 10)) and low_words[3] == low_words[1]  # a thread inherits it
    assert plain_words[1] == str(own) and plain_words[3] == str(own)
    if low_words[5] != "none":  # autogroup scheduling: the child's session has the lower priority too
        assert low_words[5] == "10" and plain_words[5] == "0"
    with pytest.raises(ProcessError, match="nice 20 is outside 0-19"):
        NodeProcess("bad", ["true"], tmp_path / "bad.log", nice=20)


RESTORE_REPORT = (
    "import os\n"
    "from sail_msgs_py.lifeline import lower_priority, restore_priority\n"
    "def group():\n"
    "    return open('/proc/self/autogroup').read().split()[-1]\n"
    "lower_priority(7)\n"
    "low = group()\n"
    "pid = os.fork()\n"
    "if pid == 0:\n"
    "    restore_priority()  # same session, not its leader: leaves the session alone\n"
    "    os._exit(0)\n"
    "os.waitpid(pid, 0)\n"
    "member = group()\n"
    "restore_priority()\n"
    "print('low', low, 'member', member, 'restored', group(), flush=True)\n"
)


@pytest.mark.skipif(not Path("/proc/self/autogroup").exists(), reason="no autogroup scheduling in this kernel")
def test_a_stopping_observer_gets_its_sessions_share_back(tmp_path: Path) -> None:
    """restore_priority (as a node closes) sets the session's autogroup nice back to 0, which needs no
    privilege, in a process that leads its own session (every supervised child); a process that does not
    (a node run from a terminal) leaves its session's nice alone."""
    res = subprocess.run([sys.executable, "-c", RESTORE_REPORT], capture_output=True, text=True, timeout=60,
                         start_new_session=True)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["low", "7", "member", "7", "restored", "0"]


RT_REPORT = (
    "import os, threading, time\n"
    "box = []\n"
    "t = threading.Thread(target=lambda: box.append((os.sched_getscheduler(0), os.sched_getparam(0).sched_priority)))\n"
    "t.start(); t.join()\n"
    "print('main', os.sched_getscheduler(0), os.sched_getparam(0).sched_priority, 'thread', *box[0], flush=True)\n"
    "time.sleep(30)\n"
)


def _rt_permitted(priority: int) -> bool:
    """What Linux allows an unprivileged process: SCHED_FIFO up to RLIMIT_RTPRIO; root (CAP_SYS_NICE) any."""
    import resource

    soft = resource.getrlimit(resource.RLIMIT_RTPRIO)[0]
    return os.geteuid() == 0 or soft == resource.RLIM_INFINITY or soft >= priority


def _module_env(tmp_path: Path, name: str, code: str) -> dict[str, str]:
    """An environment in which ``python -m name`` runs ``code`` (written to ``tmp_path/name.py``)."""
    (tmp_path / f"{name}.py").write_text(code)
    env = ros_env()
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env.get("PYTHONPATH", "")])
    return env


@pytest.mark.skipif(not hasattr(os, "sched_setscheduler"), reason="no real-time scheduling API (not Linux)")
def test_a_process_started_at_realtime_priority_runs_every_thread_there(tmp_path: Path) -> None:
    """Where the machine permits it (root here in CI), the child and every thread it starts run under
    SCHED_FIFO at the priority asked, and scheduling() says so; where it does not, the child runs anyway, at
    normal priority, and its log says why."""
    env = _module_env(tmp_path, "rt_report", RT_REPORT)
    with ProcessGroup(tmp_path) as group:
        rt = group.start_python("rt", "rt_report", [], env=env, realtime_priority=5)
        plain = group.start_python("plain", "rt_report", [], env=env)
        for p in (rt, plain):
            p.wait_for_log(r"main \d+ \d+ thread \d+ \d+", 60)
        got_rt, got_plain = rt.scheduling(), plain.scheduling()
    fifo, other = str(os.SCHED_FIFO), str(os.SCHED_OTHER)

    def report(p: NodeProcess) -> list[str]:
        return next(line for line in p.log_text().splitlines() if line.startswith("main ")).split()

    words = report(rt)
    if _rt_permitted(5):
        assert words == ["main", fifo, "5", "thread", fifo, "5"], rt.log_text()
        assert got_rt == ("SCHED_FIFO", 5)
    else:
        assert words == ["main", other, "0", "thread", other, "0"], rt.log_text()
        assert "lifeline: real-time priority: SCHED_FIFO 5 is not permitted here" in rt.log_text()
        assert got_rt == ("SCHED_OTHER", 0)
    assert report(plain) == ["main", other, "0", "thread", other, "0"]
    assert got_plain == ("SCHED_OTHER", 0)
    assert rt.scheduling() is None  # stopped
    with pytest.raises(ProcessError, match="real-time priority 100 is outside 1-99"):
        NodeProcess("bad", ["true"], tmp_path / "bad.log", realtime_priority=100)
    with pytest.raises(ProcessError, match="nice 5 and real-time priority 5: one or the other"):
        NodeProcess("bad", ["true"], tmp_path / "bad.log", module="x", nice=5, realtime_priority=5)
    with pytest.raises(ProcessError, match="real-time priority needs a Python module"):
        NodeProcess("bad", ["true"], tmp_path / "bad.log", realtime_priority=5)


SPINNER = (
    "import os, threading, time\n"
    "def spin():\n"
    "    while True:\n"
    "        pass\n"
    "threading.Thread(target=spin, daemon=True).start()\n"
    "t0 = time.monotonic()\n"
    "print('spinning at', os.sched_getscheduler(0), flush=True)\n"
    "while os.sched_getscheduler(0) == os.SCHED_FIFO and time.monotonic() - t0 < 40:\n"
    "    time.sleep(0.2)\n"
    "print('policy', os.sched_getscheduler(0), 'after', round(time.monotonic() - t0), 's', flush=True)\n"
)


@pytest.mark.solo  # a real-time thread spins on one core for a few seconds: not beside other tests
@pytest.mark.skipif(not hasattr(os, "sched_setscheduler") or not _rt_permitted(5),
                    reason="needs real-time scheduling permitted (root, CAP_SYS_NICE or ulimit -r >= 5)")
def test_a_realtime_process_that_hogs_a_core_is_dropped_to_normal_priority(tmp_path: Path) -> None:
    """A SCHED_FIFO thread that spins would starve every ordinary process on its core: the guard drops the
    whole process to SCHED_OTHER after 10 checks (10 s) above 90 % of a core, says so in the log, and the
    process goes on."""
    from sail_msgs_py.rtguard import DROPPED_MARK

    env = _module_env(tmp_path, "spinner", SPINNER)
    with ProcessGroup(tmp_path) as group:
        p = group.start_python("spinner", "spinner", [], env=env, realtime_priority=5)
        m = p.wait_for_log(r"policy (\d+) after (\d+) s", 60)
    assert m.group(1) == str(os.SCHED_OTHER), p.log_text()
    assert 10 <= int(m.group(2)) < 40, p.log_text()  # not before ten checks, long before the program gives up
    assert f"spinning at {os.SCHED_FIFO}" in p.log_text()
    assert f"lifeline: {DROPPED_MARK}: the process used" in p.log_text()


@pytest.mark.skipif(shutil.which("setpriv") is None or os.geteuid() != 0,
                    reason="needs root and setpriv (util-linux) to start a child without CAP_SYS_NICE")
def test_a_refused_realtime_priority_is_explained_and_the_program_still_runs(tmp_path: Path) -> None:
    """A child without CAP_SYS_NICE and with RLIMIT_RTPRIO 0 (an ordinary user's default) is refused
    SCHED_FIFO: the lifeline says why, names the limit, and runs the module at normal priority."""
    env = _module_env(tmp_path, "policy", "import os\nprint('policy', os.sched_getscheduler(0))\n")
    code = (
        "import os, resource, subprocess, sys\n"
        "r = subprocess.run(['setpriv', '--bounding-set=-sys_nice', '--inh-caps=-sys_nice', sys.executable, '-m',\n"
        "    'sail_msgs_py.lifeline', '--parent', str(os.getpid()), '--realtime', '7', '-m', 'policy'],\n"
        "    capture_output=True, text=True,\n"
        "    preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_RTPRIO, (0, 0)))\n"
        "print(r.returncode, r.stdout.strip(), '|', r.stderr.strip())\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
    assert res.returncode == 0, res.stderr
    out = res.stdout
    assert out.startswith(f"0 policy {os.SCHED_OTHER} |"), out
    assert ("lifeline: real-time priority: SCHED_FIFO 7 is not permitted here (needs root, CAP_SYS_NICE or an "
            "RLIMIT_RTPRIO of at least 7; this process has 0: see `ulimit -r`); running at normal priority") in out
