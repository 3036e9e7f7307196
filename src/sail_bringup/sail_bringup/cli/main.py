"""Entry point of the ``sailbot`` command.

Each subcommand lives in its own module, listed in :data:`SUBCOMMANDS`. A
subcommand module defines:

- ``NAME`` (str) and ``HELP`` (one line);
- ``add_arguments(parser: argparse.ArgumentParser) -> None``;
- ``run(args: argparse.Namespace) -> int`` (the exit code).

Modules import only argparse-level things at import time; heavy imports
(rclpy, matplotlib, numpy-heavy cores) go inside ``run`` so that
``sailbot --help`` stays fast. A command names its module (``open-loop`` is
``sail_bringup.cli.open_loop``), so ``sailbot open-loop ...`` imports that one
module and builds that one subparser; ``--help``, an unknown command or none
build them all. Any :class:`~sail_msgs_py.errors.SailbotError`
escaping ``run`` becomes ``sailbot <cmd>: error: <message>`` and exit code 2.
SIGTERM and SIGHUP stop a command as Ctrl-C does (exit code 130): ``sailbot run``
then stops its nodes in order and finalises the bag.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
from collections.abc import Sequence

from sail_bringup import __version__
from sail_msgs_py.errors import SailbotError

SUBCOMMANDS: tuple[str, ...] = (
    "sail_bringup.cli.doctor",
    "sail_bringup.cli.run",
    "sail_bringup.cli.params",
    "sail_bringup.cli.bag",
    "sail_bringup.cli.live",
    "sail_bringup.cli.sweep",
    "sail_bringup.cli.open_loop",
    "sail_bringup.cli.mcu",
    "sail_bringup.cli.nmea",
    "sail_bringup.cli.vpp",
    "sail_bringup.cli.weather",
    "sail_bringup.cli.boat",
)
"""Module paths of the subcommands, in the order ``--help`` lists them."""


def command_name(path: str) -> str:
    """The command a subcommand module implements: its last name, ``_`` as ``-`` (its ``NAME``, tested)."""
    return path.rsplit(".", 1)[-1].replace("_", "-")


def _command_in(argv: Sequence[str]) -> str | None:
    """The known command ``argv`` starts with, or None (``sailbot -h open-loop`` lists every command)."""
    if argv and argv[0] in map(command_name, SUBCOMMANDS):
        return argv[0]
    return None


EXIT_USAGE = 2
EXIT_INTERRUPTED = 130
BLAS_THREADS_ENV = ("OPENBLAS_NUM_THREADS", "1")
"""Set (unless the user set it) before numpy loads, for this process and the nodes it starts: OpenBLAS
would start a thread per core that spins about 0.1 s of CPU at numpy's import, in every process, and
sailbot's linear algebra (a VPP's batched 3x3 and 4x4 solves, small dot products) never uses them."""


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The ``sailbot`` parser: every subcommand, or only ``command`` (then only its module is imported)."""
    parser = argparse.ArgumentParser(
        prog="sailbot",
        description=(
            "sailbot: simulate an autonomous sailboat, run its pilot, put its microcontroller in the loop, "
            "record and analyse bags, compute polars and run experiments."
        ),
    )
    parser.add_argument("--version", action="version", version=f"sailbot {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for path in SUBCOMMANDS:
        if command is not None and command_name(path) != command:
            continue
        mod = importlib.import_module(path)
        p = sub.add_parser(mod.NAME, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def _stop_like_ctrl_c(signum: int, frame: object) -> None:
    raise KeyboardInterrupt(signal.Signals(signum).name)


def main(argv: Sequence[str] | None = None) -> int:
    if argv is None and threading.current_thread() is threading.main_thread():  # the command, not a test calling it
        for sig in (signal.SIGTERM, signal.SIGHUP):
            signal.signal(sig, _stop_like_ctrl_c)
    # DDS stays on this machine unless the user chose otherwise (this process and every child it starts)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault(*BLAS_THREADS_ENV)
    words = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_command_in(words))
    args = parser.parse_args(words)
    if not getattr(args, "_run", None):
        parser.print_help()
        return EXIT_USAGE
    try:
        return int(args._run(args))
    except SailbotError as exc:
        print(f"sailbot {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"sailbot {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
