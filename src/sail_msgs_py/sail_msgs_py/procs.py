"""Start, watch and stop node processes with DDS kept on the loopback interface.

Used by the ``sailbot`` launcher and by the integration tests. Each process
runs in its own session (so a terminal Ctrl-C reaches only the supervisor,
which then stops the nodes in order), gets SIGTERM if the supervisor dies, even
by SIGKILL (the child sets Linux ``PR_SET_PDEATHSIG`` itself after ``exec``, through
:mod:`sail_msgs_py.lifeline`: nothing runs between ``fork`` and ``exec``, which
Python documents as unsafe in a threaded parent), and writes stdout and stderr
to a log file that :meth:`NodeProcess.tail` reads back for error messages.

No rclpy import: this module only manages operating-system processes.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from sail_msgs_py.errors import ProcessError
from sail_msgs_py.lifeline import MAX_NICE, MAX_RT_PRIORITY, trampoline_argv

DISCOVERY_ENV = "ROS_AUTOMATIC_DISCOVERY_RANGE"
DOMAIN_ENV = "ROS_DOMAIN_ID"
MAX_DOMAIN_ID = 101
"""Largest ROS_DOMAIN_ID that is safe with Fast DDS's default port mapping on Linux."""


def ros_env(domain_id: int | None = None, base: Mapping[str, str] | None = None) -> dict[str, str]:
    """An environment for ROS processes: LOCALHOST discovery unless the user chose a range.

    ``AMENT_PREFIX_PATH`` defaults to this interpreter's prefix (the PyPI-wheel venv has none).

    ``domain_id`` (0-101) overrides ``ROS_DOMAIN_ID``. Output is unbuffered so logs are live.
    """
    env = dict(os.environ if base is None else base)
    env.setdefault(DISCOVERY_ENV, "LOCALHOST")
    env.setdefault("AMENT_PREFIX_PATH", sys.prefix)
    if domain_id is not None:
        if not 0 <= domain_id <= MAX_DOMAIN_ID:
            raise ProcessError(f"ROS_DOMAIN_ID {domain_id} is outside the allowed range 0-{MAX_DOMAIN_ID}")
        env[DOMAIN_ENV] = str(domain_id)
    env["PYTHONUNBUFFERED"] = "1"
    return env


class NodeProcess:
    """One supervised process (usually a ROS node) with its log file."""

    def __init__(
        self,
        name: str,
        argv: Sequence[str],
        log_path: Path,
        env: Mapping[str, str] | None = None,
        cwd: Path | None = None,
        module: str | None = None,
        nice: int = 0,
        realtime_priority: int = 0,
    ) -> None:
        """``argv`` is the program and its arguments, or with ``module`` the module's arguments only;
        ``nice`` (0-19) > 0 runs it at a lower CPU priority (:func:`sail_msgs_py.lifeline.lower_priority`),
        ``realtime_priority`` (1-99) at that ``SCHED_FIFO`` priority where the machine permits it
        (:func:`sail_msgs_py.lifeline.raise_to_realtime`; :meth:`scheduling` says what it got)."""
        self.name = name
        self.module = module
        self.argv = [sys.executable, "-m", module, *argv] if module is not None else list(argv)
        self._args = list(argv)
        self.log_path = Path(log_path)
        self.env = dict(env) if env is not None else ros_env()
        self.cwd = cwd
        if not 0 <= nice <= MAX_NICE:
            raise ProcessError(f"{name}: nice {nice} is outside 0-{MAX_NICE} (a child can only be given a lower "
                               "priority)")
        if not 0 <= realtime_priority <= MAX_RT_PRIORITY:
            raise ProcessError(f"{name}: real-time priority {realtime_priority} is outside 1-{MAX_RT_PRIORITY} "
                               "(0: none)")
        if nice and realtime_priority:
            raise ProcessError(f"{name}: nice {nice} and real-time priority {realtime_priority}: one or the other")
        if realtime_priority and module is None:
            raise ProcessError(f"{name}: real-time priority needs a Python module (its guard runs in the process: "
                               f"sail_msgs_py.rtguard), not a program ({' '.join(argv)[:60]!r})")
        self.nice = nice
        self.realtime_priority = realtime_priority
        self._popen: subprocess.Popen[bytes] | None = None

    @classmethod
    def python_module(cls, name: str, module: str, args: Sequence[str], log_path: Path, **kw: Any) -> NodeProcess:
        """A process running ``python -m module args`` with this interpreter."""
        return cls(name, args, log_path, module=module, **kw)

    @property
    def pid(self) -> int | None:
        return None if self._popen is None else self._popen.pid

    def start(self) -> NodeProcess:
        """Start the process; its output goes to :attr:`log_path`."""
        if self._popen is not None:
            raise ProcessError(f"{self.name}: already started (pid {self._popen.pid})")
        if self.module is None:
            exe = self.argv[0]
            if os.sep in exe and self.cwd is not None:
                exe = os.path.join(self.cwd, exe)
            if shutil.which(exe, path=self.env.get("PATH", os.defpath)) is None:
                raise ProcessError(f"{self.name}: cannot start {self.argv[0]!r}: not an executable file "
                                   f"(nor found on PATH)")
        self.log_path.parent.mkdir(parents=True, exist_ok=True)
        # the child dies with this process (lifeline); start_new_session is done by subprocess in C
        argv = trampoline_argv(os.getpid(), self.module, self._args, self.nice, self.realtime_priority)
        with open(self.log_path, "wb") as log:
            try:
                self._popen = subprocess.Popen(
                    argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                    env=self.env, cwd=self.cwd, start_new_session=True,
                )
            except OSError as exc:
                raise ProcessError(f"{self.name}: cannot start {self.argv[0]!r}: {exc}") from exc
        return self

    def scheduling(self) -> tuple[str, int] | None:
        """The running process's scheduling policy and real-time priority, e.g. ``("SCHED_FIFO", 10)`` or
        ``("SCHED_OTHER", 0)``; None when it is not running (or not Linux)."""
        pid = self.pid
        if pid is None or not self.alive or not hasattr(os, "sched_getscheduler"):
            return None
        try:
            policy, param = os.sched_getscheduler(pid), os.sched_getparam(pid)
        except OSError:  # it has just exited
            return None
        names = {getattr(os, n): n for n in ("SCHED_OTHER", "SCHED_BATCH", "SCHED_IDLE", "SCHED_FIFO", "SCHED_RR")
                 if hasattr(os, n)}
        return names.get(policy, str(policy)), param.sched_priority

    def poll(self) -> int | None:
        """The exit code, or None while it runs (or before start)."""
        return None if self._popen is None else self._popen.poll()

    @property
    def alive(self) -> bool:
        return self._popen is not None and self._popen.poll() is None

    def log_text(self) -> str:
        try:
            return self.log_path.read_text(errors="replace")
        except FileNotFoundError:
            return ""

    def tail(self, n: int = 20) -> list[str]:
        """The last ``n`` lines of the process's log."""
        return self.log_text().splitlines()[-n:]

    def wait_for_log(self, pattern: str, timeout_s: float) -> re.Match[str]:
        """Wait until a line of the log matches ``pattern`` (regex); raise if it dies or times out."""
        rx = re.compile(pattern)
        deadline = time.monotonic() + timeout_s
        while True:
            m = rx.search(self.log_text())
            if m:
                return m
            if self._popen is not None and self._popen.poll() is not None:
                raise ProcessError(
                    f"{self.name} exited with code {self._popen.returncode} before logging {pattern!r}; "
                    f"last lines:\n" + "\n".join(self.tail())
                )
            if time.monotonic() > deadline:
                raise ProcessError(
                    f"{self.name} did not log {pattern!r} within {timeout_s:.1f} s; last lines:\n"
                    + "\n".join(self.tail())
                )
            time.sleep(0.05)

    def wait(self, timeout_s: float) -> int:
        """Wait for the process to exit by itself; return its exit code."""
        if self._popen is None:
            raise ProcessError(f"{self.name}: not started")
        try:
            return self._popen.wait(timeout_s)
        except subprocess.TimeoutExpired as exc:
            raise ProcessError(f"{self.name} did not exit within {timeout_s:.1f} s") from exc

    def signal(self, sig: int) -> None:
        if self.alive and self._popen is not None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self._popen.pid, sig)

    def stop(self, timeout_s: float = 5.0) -> int | None:
        """Stop gracefully: SIGINT, then SIGTERM, then SIGKILL, waiting ``timeout_s`` between each.

        Returns the exit code (None if never started).
        """
        if self._popen is None:
            return None
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            if self._popen.poll() is not None:
                break
            self.signal(sig)
            try:
                self._popen.wait(timeout_s if sig != signal.SIGKILL else 5.0)
            except subprocess.TimeoutExpired:
                continue
        return self._popen.poll()


class ProcessGroup:
    """Processes started in order and stopped in reverse order (or an explicit order).

    Use as a context manager so that nothing is left behind, whatever happens.
    """

    def __init__(self, log_dir: Path | None = None) -> None:
        self.procs: list[NodeProcess] = []
        self.log_dir = Path(log_dir) if log_dir is not None else Path.cwd() / "log"

    def start(self, proc: NodeProcess) -> NodeProcess:
        self.procs.append(proc)
        return proc.start()

    def start_python(self, name: str, module: str, args: Sequence[str] = (), **kw: Any) -> NodeProcess:
        """Start ``python -m module args`` (this interpreter), logging to ``log_dir/name.log``."""
        return self.start(NodeProcess.python_module(name, module, list(args), self.log_dir / f"{name}.log", **kw))

    def start_exe(self, name: str, argv: Sequence[str], **kw: Any) -> NodeProcess:
        """Start an executable (``argv[0]``), logging to ``log_dir/name.log``."""
        return self.start(NodeProcess(name, argv, self.log_dir / f"{name}.log", **kw))

    def dead(self) -> list[NodeProcess]:
        """Processes that have exited."""
        return [p for p in self.procs if p.poll() is not None]

    def stop_all(self, order: Iterable[NodeProcess] | None = None, timeout_s: float = 5.0) -> dict[str, int | None]:
        """Stop every process (reverse start order unless ``order`` is given); return exit codes by name."""
        seq = list(order) if order is not None else list(reversed(self.procs))
        seq += [p for p in reversed(self.procs) if p not in seq]
        return {p.name: p.stop(timeout_s) for p in seq}

    def __enter__(self) -> ProcessGroup:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop_all()
