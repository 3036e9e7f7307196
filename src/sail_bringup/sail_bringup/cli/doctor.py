"""``sailbot doctor``: check that this machine can run sailbot, and say how to fix what is not."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

NAME = "doctor"
HELP = "check the ROS 2 installation, DDS discovery and a two-process pub/sub on loopback"

PACKAGES = ("sail_msgs_py", "sail_sim", "sail_pilot", "sail_drivers", "sail_bringup")
PY_DEPS = (
    "numpy", "scipy", "yaml", "serial", "pynmea2", "pymap3d", "rosbags", "mcap", "mcap_ros2", "matplotlib", "tqdm",
)
VALID_RANGES = ("LOCALHOST", "SUBNET", "OFF", "SYSTEM_DEFAULT")


@dataclass
class Check:
    name: str
    status: str  # PASS, WARN or FAIL
    detail: str
    fix: str = ""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--timeout", type=float, default=8.0, metavar="S",
        help="seconds the pub/sub self-test may take (default: 8)",
    )
    parser.add_argument("--skip-selftest", action="store_true", help="skip the two-process pub/sub self-test")


def check_python() -> Check:
    ok = sys.version_info >= (3, 10)
    return Check("python", "PASS" if ok else "FAIL", f"{sys.version.split()[0]} at {sys.executable}",
                 "" if ok else "use Python 3.10 or newer (ROS 2 Jazzy wheels need it)")


def check_rclpy() -> Check:
    try:
        rclpy = importlib.import_module("rclpy")
        from rclpy.utilities import get_rmw_implementation_identifier
    except Exception as exc:  # any import failure is what we report
        return Check("rclpy import", "FAIL", f"{type(exc).__name__}: {exc}",
                     "run `make setup` (installs ros-jazzy-rclpy[fastrtps] into .venv), "
                     "or source a ROS 2 Jazzy install")
    return Check("rclpy import", "PASS", f"rclpy from {Path(rclpy.__file__).parent}; "
                 f"RMW {get_rmw_implementation_identifier()}")


def check_rmw() -> Check:
    want = os.environ.get("RMW_IMPLEMENTATION", "")
    try:
        from rclpy.utilities import get_rmw_implementation_identifier
        got = get_rmw_implementation_identifier()
    except Exception as exc:
        return Check("RMW implementation", "FAIL", f"cannot load the RMW: {exc}",
                     "install ros-jazzy-rclpy[fastrtps], or unset RMW_IMPLEMENTATION")
    detail = f"{got}" + (f" (RMW_IMPLEMENTATION={want})" if want else " (default)")
    return Check("RMW implementation", "PASS", detail)


def check_discovery() -> Check:
    raw = os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE")
    fix_local = "export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST"
    if raw is None:
        return Check("discovery range", "PASS", "unset: sailbot commands use LOCALHOST")
    value = raw.strip().upper()
    if value not in VALID_RANGES:
        return Check("discovery range", "FAIL", f"ROS_AUTOMATIC_DISCOVERY_RANGE={raw!r} is not one of "
                     f"{', '.join(VALID_RANGES)}", fix_local)
    if value == "OFF":
        return Check("discovery range", "FAIL", "ROS_AUTOMATIC_DISCOVERY_RANGE=OFF: no process can discover another",
                     fix_local)
    if value != "LOCALHOST":
        return Check("discovery range", "WARN", f"{value}: DDS traffic may leave the loopback interface",
                     fix_local + " (keeps all traffic on this machine)")
    return Check("discovery range", "PASS", "LOCALHOST")


def check_domain() -> Check:
    raw = os.environ.get("ROS_DOMAIN_ID", "0")
    try:
        dom = int(raw)
    except ValueError:
        dom = -1
    if not 0 <= dom <= 101:
        return Check("domain id", "FAIL", f"ROS_DOMAIN_ID={raw!r} is not an integer in 0-101",
                     "export ROS_DOMAIN_ID=<0..101>, e.g. export ROS_DOMAIN_ID=42")
    return Check("domain id", "PASS", str(dom))


def check_python_deps() -> Check:
    missing = []
    for mod in PY_DEPS:
        try:
            importlib.import_module(mod)
        except Exception as exc:
            missing.append(f"{mod} ({type(exc).__name__})")
    if missing:
        return Check("python packages", "FAIL", "missing: " + ", ".join(missing), "run `make setup`")
    return Check("python packages", "PASS", ", ".join(PY_DEPS))


def check_ament_index() -> Check:
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    except Exception as exc:
        return Check("ament index", "FAIL", f"ament_index_python missing: {exc}", "run `make setup`")
    from sail_msgs_py.paths import ament_prefix_path

    os.environ["AMENT_PREFIX_PATH"] = ament_prefix_path()
    missing = []
    for pkg in PACKAGES:
        try:
            get_package_share_directory(pkg)
        except PackageNotFoundError:
            missing.append(pkg)
    if missing:
        return Check("ament index", "FAIL", "not registered: " + ", ".join(missing),
                     "run `make setup` (venv) or `colcon build && source install/setup.bash` (ROS install)")
    return Check("ament index", "PASS", f"all five sailbot packages registered ({os.environ['AMENT_PREFIX_PATH']})")


def check_kernels() -> Check:
    """The ahead-of-time physics kernels (sail_sim.aot): WARN when stale or missing (numba's JIT runs instead)."""
    from sail_sim.aot import loader

    if loader.in_use():
        return Check("physics kernels", "PASS", loader.status())
    return Check("physics kernels", "WARN", loader.status() + "; commands start about 1 s slower (numba's JIT)",
                 "run `make setup` (or `.venv/bin/python -m sail_sim.aot.build`)")


def check_pty() -> Check:
    try:
        master, slave = os.openpty()
        name = os.ttyname(slave)
        os.close(master)
        os.close(slave)
    except OSError as exc:
        return Check("pseudo-terminals", "FAIL", f"os.openpty failed: {exc}",
                     "mount devpts (/dev/pts); the virtual microcontroller and HIL tests need pty pairs")
    return Check("pseudo-terminals", "PASS", f"pty pair available ({name})")


def check_selftest(timeout_s: float) -> Check:
    from sail_msgs_py.procs import NodeProcess, ProcessGroup, ros_env

    topic = f"sailbot_doctor_{os.getpid()}"
    env = ros_env()
    fix = ("export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, check that the loopback interface is up "
           "(`ip link show lo`), and that no firewall blocks UDP on 127.0.0.1 (ports 7400-7700)")
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="sailbot-doctor-") as tmp, ProcessGroup() as group:
        pub = group.start(NodeProcess.python_module("pub", "sail_bringup.selftest", ["pub", topic],
                                                    Path(tmp) / "pub.log", env=env))
        sub = group.start(NodeProcess.python_module("sub", "sail_bringup.selftest",
                                                    ["sub", topic, "3", str(timeout_s)],
                                                    Path(tmp) / "sub.log", env=env))
        try:
            code = sub.wait(timeout_s + 5.0)
        except Exception:
            code = -1
        elapsed = time.monotonic() - t0
        detail_tail = " | ".join(sub.tail(3) + pub.tail(3))
    rng = env.get("ROS_AUTOMATIC_DISCOVERY_RANGE")
    if code == 0:
        return Check("pub/sub self-test", "PASS", f"2 processes, 3 messages in {elapsed:.1f} s "
                     f"(discovery {rng}, domain {env.get('ROS_DOMAIN_ID', '0')})")
    return Check("pub/sub self-test", "FAIL", f"subscriber got fewer than 3 messages in {elapsed:.1f} s "
                 f"(discovery {rng}); {detail_tail}", fix)


def run(args: argparse.Namespace) -> int:
    checks: list[Callable[[], Check]] = [
        check_python, check_rclpy, check_rmw, check_discovery, check_domain,
        check_python_deps, check_ament_index, check_kernels, check_pty,
    ]
    if not args.skip_selftest:
        checks.append(lambda: check_selftest(args.timeout))
    failed = 0
    for fn in checks:
        c = fn()
        failed += c.status == "FAIL"
        print(f"{c.status:4}  {c.name:20} {c.detail}", flush=True)
        if c.fix and c.status != "PASS":
            print(f"{'':4}  {'':20} fix: {c.fix}", flush=True)
    print(f"\n{'all checks passed' if not failed else f'{failed} check(s) failed'}")
    return 1 if failed else 0
