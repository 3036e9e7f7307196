"""A supervised process dies with its supervisor, even when the supervisor is killed with SIGKILL.

:class:`sail_msgs_py.procs.NodeProcess` starts every child through this trampoline::

    python -m sail_msgs_py.lifeline --parent PID [--nice N | --realtime P] -m MODULE ARGS...   # as __main__
    python -m sail_msgs_py.lifeline --parent PID [--nice N] -- PROGRAM ARGS...  # exec PROGRAM

It runs in the child after ``exec``, as an ordinary process with one thread, and:

1. asks the kernel to send it SIGTERM when its parent dies (Linux ``prctl(PR_SET_PDEATHSIG)``);
2. checks that the parent is still ``PID`` (it may have died before step 1) and otherwise stops at once;
3. sets its CPU priority, if asked: lower (``--nice N``, :func:`lower_priority`) or real-time
   (``--realtime P``, :func:`raise_to_realtime`, modules only, with the guard of
   :mod:`sail_msgs_py.rtguard`), before any thread exists, so that every thread of the program has it;
4. runs ``MODULE`` as ``__main__`` (as ``python -m`` does) or ``exec``s ``PROGRAM`` (the death signal is
   kept across ``execve``).

Why not ``preexec_fn``: Python documents it as not safe in a process with threads (the
launcher runs rclpy's and tqdm's threads), because the child could deadlock before ``exec``
on a lock (malloc's, the dynamic loader's) that another thread held at ``fork``. Loading
libc here, after ``exec``, has no such hazard. The supervisor starts children with
``start_new_session=True`` only, which ``subprocess`` does in C.

Linux sends the death signal when the *thread* that started the child exits: start
children from a thread that lives as long as they should (the launcher uses its main thread).

No rclpy import.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import runpy
import signal
import sys
import time
from collections.abc import Sequence

PR_SET_PDEATHSIG = 1
"""``prctl`` option: the signal this process gets when its parent dies (linux/prctl.h)."""
DEATH_SIGNAL = signal.SIGTERM
"""What a child gets when its supervisor dies: rclpy nodes shut down cleanly on it, and the bag recorder
finalises its bag."""


MAX_NICE = 19
"""The lowest CPU priority (highest nice value) Linux has."""
MAX_RT_PRIORITY = 99
"""The highest ``SCHED_FIFO`` priority Linux has (1 is the lowest; every real-time thread runs before any
ordinary one)."""
DEFAULT_RT_PRIORITY = 10
"""The ``SCHED_FIFO`` priority of ``sailbot run --realtime``: above every ordinary process, below the
kernel's interrupt threads (50) and watchdogs (99)."""


def trampoline_argv(parent_pid: int, module: str | None, argv: Sequence[str], nice: int = 0,
                    realtime_priority: int = 0) -> list[str]:
    """The command line that runs ``module`` (with ``argv`` as its arguments), or the program ``argv``,
    under this trampoline, with this interpreter; ``nice`` > 0 runs it at a lower CPU priority
    (:func:`lower_priority`), ``realtime_priority`` > 0 at that real-time priority where the machine
    allows it (:func:`raise_to_realtime`). Not both."""
    if not 0 <= nice <= MAX_NICE:
        raise ValueError(f"nice {nice} is outside 0-{MAX_NICE} (a child can only be given a lower priority)")
    if not 0 <= realtime_priority <= MAX_RT_PRIORITY:
        raise ValueError(f"real-time priority {realtime_priority} is outside 1-{MAX_RT_PRIORITY} (0: none)")
    if nice and realtime_priority:
        raise ValueError(f"nice {nice} and real-time priority {realtime_priority}: a process gets one or the other")
    if realtime_priority and module is None:
        raise ValueError("a real-time priority needs a module: its guard (sail_msgs_py.rtguard) runs in the process")
    head = [sys.executable, "-m", __name__, "--parent", str(parent_pid)]
    if nice:
        head += ["--nice", str(nice)]
    if realtime_priority:
        head += ["--realtime", str(realtime_priority)]
    return [*head, "-m", module, *argv] if module is not None else [*head, "--", *argv]

AUTOGROUP = "/proc/self/autogroup"
AUTOGROUP_TRIES = 10
"""Linux lets an unprivileged process change an autogroup's nice once per 100 ms system-wide (EAGAIN
otherwise): observers that start or stop together try again, 0.11 s apart, this many times."""



def lower_priority(nice: int) -> None:
    """Lower the CPU priority of this process and of every thread it will start: its nice value rises by
    ``nice`` (up to 19) and its autogroup's is set to ``nice`` (0-19; neither needs privilege).

    Linux keeps a nice value per thread (threads inherit their creator's), and with autogroup scheduling
    (``/proc/sys/kernel/sched_autogroup_enabled``) it shares the CPU between *sessions* first: every
    supervised child is a session of its own, so the session's nice (``/proc/self/autogroup``) is what
    ranks it against the others. Both are set; either may be missing (not Linux, no autogroup).
    """
    if nice <= 0:
        return
    os.nice(nice)
    _set_autogroup_nice(nice)


def restore_priority() -> None:
    """Give this process's session its default CPU share again (autogroup nice 0), if it had been lowered.

    Called as a node stops: an observer at nice 10 (the bag recorder) must still finish its bag and exit
    promptly on a busy machine, where a session at nice 10 gets a tenth of another's share. Raising an
    autogroup's nice back to 0 needs no privilege (only a negative one does); the thread nice stays (it only
    ranks the process's own threads against each other within its session). Only a process that leads its
    own session (a supervised child) does it: a node run from a terminal leaves that session's nice alone.
    """
    if os.getsid(0) != os.getpid():
        return
    try:
        with open(AUTOGROUP) as f:
            words = f.read().split()  # "/autogroup-123 nice 10"
    except OSError:
        return
    if words[-2:-1] == ["nice"] and words[-1].lstrip("-").isdigit() and int(words[-1]) > 0:
        _set_autogroup_nice(0)


def _set_autogroup_nice(nice: int) -> bool:
    """Set this session's autogroup nice; False if the kernel has no autogroup or keeps refusing."""
    for _ in range(AUTOGROUP_TRIES):
        try:
            with open(AUTOGROUP, "w") as f:
                f.write(str(nice))
            return True
        except BlockingIOError:  # EAGAIN: another process changed one less than 100 ms ago
            time.sleep(0.11)
        except OSError:  # no autogroup in this kernel: the thread nice alone ranks it
            return False
    return False


def raise_to_realtime(priority: int) -> str | None:
    """Run this process, and every thread it will start, under ``SCHED_FIFO`` at ``priority`` (1-99): it then
    runs as soon as it is ready, before any ordinary process, on whichever CPU is free. None when done, else
    why not (the process goes on at its normal priority). The trampoline then starts the process's guard
    (:mod:`sail_msgs_py.rtguard`), which drops it back to normal priority if it hogs a core.

    It needs root, ``CAP_SYS_NICE`` or an ``RLIMIT_RTPRIO`` of at least ``priority`` (``ulimit -r``; e.g. a
    line ``@realtime - rtprio 99`` in ``/etc/security/limits.conf``, as for ros2_control). Linux caps what
    all real-time threads may take at ``/proc/sys/kernel/sched_rt_runtime_us`` per second (95 % by default),
    so a process that cannot keep up still leaves the rest of the machine a share.
    """
    if not hasattr(os, "sched_setscheduler"):
        return "this system has no sched_setscheduler (not Linux)"
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except PermissionError:
        limit = _rtprio_limit()
        return (f"SCHED_FIFO {priority} is not permitted here (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO "
                f"of at least {priority}; this process has {limit}: see `ulimit -r`)")
    except OSError as exc:
        return f"SCHED_FIFO {priority}: {exc.strerror}"
    return None


def _rtprio_limit() -> str:
    import resource

    soft, _hard = resource.getrlimit(resource.RLIMIT_RTPRIO)
    return "unlimited" if soft == resource.RLIM_INFINITY else str(soft)


def die_with_parent(parent_pid: int) -> bool:
    """Get :data:`DEATH_SIGNAL` when the parent dies; False if the parent (``parent_pid``) is already gone.

    Where ``prctl`` does not exist (not Linux) only the check is done.
    """
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, int(DEATH_SIGNAL), 0, 0, 0) != 0:
            err = ctypes.get_errno()
            raise OSError(err, f"prctl(PR_SET_PDEATHSIG): {os.strerror(err)}")
    return os.getppid() == parent_pid


USAGE = """usage: python -m sail_msgs_py.lifeline --parent PID [--nice N | --realtime P] -m MODULE [ARGS...]
       python -m sail_msgs_py.lifeline --parent PID [--nice N] -- PROGRAM [ARGS...]

Run MODULE as __main__ (like python -m), or exec PROGRAM, so that it gets SIGTERM when this
process's parent dies; it stops at once if its parent is not (or no longer) PID. --nice N (0-19)
runs it at a lower CPU priority; --realtime P (1-99, with -m only) at real-time priority SCHED_FIFO P
where the machine permits it (root, CAP_SYS_NICE or `ulimit -r` >= P), else at its normal priority with
a note; a process that then takes more than 90 % of a core for 10 s is dropped to normal priority.
"""
PRIORITY_OPTIONS = {"--nice": MAX_NICE, "--realtime": MAX_RT_PRIORITY}


def main(argv: Sequence[str] | None = None) -> int:
    """Parse by hand: everything after ``-m MODULE`` or ``--`` belongs to the child (``--ros-args`` included)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args[:1] in (["-h"], ["--help"]):
        print(USAGE, end="")
        return 0
    chosen: dict[str, int] = {}
    while len(args) >= 4 and args[2] in PRIORITY_OPTIONS:
        opt, value, top = args[2], args[3], PRIORITY_OPTIONS[args[2]]
        low = 1 if opt == "--realtime" else 0
        if not value.isdigit() or not low <= int(value) <= top:
            print(USAGE + f"lifeline: error: {opt} {value!r}: allowed {low}-{top}", file=sys.stderr)
            return 2
        chosen[opt], args = int(value), args[:2] + args[4:]
    if len(chosen) > 1:
        print(USAGE + "lifeline: error: --nice and --realtime: give one or the other", file=sys.stderr)
        return 2
    if len(args) < 4 or args[0] != "--parent" or not args[1].isdigit() or args[2] not in ("-m", "--"):
        print(USAGE + f"lifeline: error: bad arguments {args[:4]!r}", file=sys.stderr)
        return 2
    parent, module = int(args[1]), (args[3] if args[2] == "-m" else None)
    rest = args[4:] if module is not None else args[3:]
    if chosen.get("--realtime") and module is None:
        print(USAGE + "lifeline: error: --realtime runs a Python module (-m MODULE), whose guard lives in the "
              "process (sail_msgs_py.rtguard); an exec'd program would have none", file=sys.stderr)
        return 2
    if not die_with_parent(parent):
        print(f"lifeline: parent {parent} is gone; not starting {module or rest[0]}", file=sys.stderr)
        return 128 + int(DEATH_SIGNAL)
    lower_priority(chosen.get("--nice", 0))
    if chosen.get("--realtime"):
        why_not = raise_to_realtime(chosen["--realtime"])
        if why_not is not None:
            print(f"lifeline: real-time priority: {why_not}; running at normal priority", file=sys.stderr)
        else:
            from sail_msgs_py.rtguard import start_guard

            start_guard(chosen["--realtime"])  # a thread that hogs a core drops the process to normal priority
    if module is None:
        try:
            os.execvp(rest[0], rest)
        except OSError as exc:
            print(f"lifeline: cannot start {rest[0]!r}: {exc}", file=sys.stderr)
            return 127
    sys.argv = [sys.argv[0], *rest]
    runpy.run_module(module, run_name="__main__", alter_sys=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
