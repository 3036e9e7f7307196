"""Command-line options of ``bag_recorder`` / ``bag_player`` (and ``sailbot bag record|play``).

One definition serves the console scripts and the ``sailbot`` CLI. Options are
parsed into frozen dataclasses and validated here, before any ROS process or
file is started, so bad input fails with a clear message and nothing half-made.
No rclpy import.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from sail_bringup.bag.errors import BagOptionError
from sail_bringup.bag.pacing import check_rate
from sail_bringup.bag.selection import TopicFilter, parse_remaps

if TYPE_CHECKING:  # the writer (rosbags) is imported only when options are built: `sailbot --help` stays fast
    from sail_bringup.bag.writer import WriterSettings

DEFAULT_BAG_ROOT = Path("bags")
DEFAULT_QUEUE_DEPTH = 5000
"""Messages DDS may hold per topic for the recorder: ~0.35 s at 14 kHz, ~1 MB of NavSatFix."""


def default_output_dir(now: float | None = None) -> Path:
    """``bags/rosbag2_YYYY_MM_DD-HH_MM_SS`` (ros2 bag's naming, under the workspace's bags/ folder)."""
    return DEFAULT_BAG_ROOT / time.strftime("rosbag2_%Y_%m_%d-%H_%M_%S", time.localtime(now))


@dataclass(frozen=True)
class RecordOptions:
    """Everything the recorder needs; see :func:`add_record_arguments` for the meaning."""

    output: Path
    selection: TopicFilter
    writer: WriterSettings = field(default_factory=lambda: _writer_settings())
    overwrite: bool = False
    poll_period_s: float = 0.2
    queue_depth: int = DEFAULT_QUEUE_DEPTH
    duration_s: float = 0.0
    status_period_s: float = 0.0


@dataclass(frozen=True)
class PlayOptions:
    """Everything the player needs; see :func:`add_play_arguments` for the meaning."""

    bag: Path
    selection: TopicFilter = field(default_factory=TopicFilter)
    rate: float = 1.0
    loop: bool = False
    start_offset_s: float = 0.0
    remaps: dict[str, str] = field(default_factory=dict)
    clock_hz: float = 0.0
    delay_s: float = 0.0
    wait_for_subscribers_s: float = 0.0
    ack_timeout_s: float = 2.0
    progress: bool = True


def _positive(option: str, value: float, allow_zero: bool = True) -> float:
    if value < 0.0 or (value == 0.0 and not allow_zero):
        raise BagOptionError(f"{option} {value} must be {'>= 0' if allow_zero else '> 0'}")
    return value


def add_record_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``sailbot bag record`` / ``bag_recorder``, modelled on ``ros2 bag record``."""
    parser.add_argument("-o", "--output", type=Path, default=None,
                        help="bag directory to create (default: bags/rosbag2_<date-time>); must not exist")
    sel = parser.add_mutually_exclusive_group()
    sel.add_argument("-a", "--all", action="store_true",
                     help="record every topic, including topics that appear later (default if no topic is given)")
    sel.add_argument("--topics", nargs="+", default=[], metavar="TOPIC", help="record these topics")
    sel.add_argument("-e", "--regex", default=None, metavar="REGEX", help="record topics matching this regex")
    parser.add_argument("-x", "--exclude", default=None, metavar="REGEX", help="do not record topics matching this")
    parser.add_argument("--include-hidden-topics", action="store_true", help="also record hidden topics (/_x)")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing bag directory at --output")
    parser.add_argument("-b", "--max-bag-size", type=int, default=0, metavar="BYTES",
                        help="split the bag when a file reaches this size (0 = no split; >= 65536)")
    parser.add_argument("-d", "--max-bag-duration", type=float, default=0.0, metavar="S",
                        help="split the bag when a file spans this many seconds (0 = no split)")
    parser.add_argument("--chunk-size", type=int, default=1 << 20, metavar="BYTES",
                        help="MCAP chunk size, uncompressed (default 1048576)")
    parser.add_argument("--flush-period", type=float, default=0.5, metavar="S",
                        help="write buffered messages to disk at least this often; bounds what a crash loses "
                             "(default 0.5 s)")
    parser.add_argument("--fsync", action="store_true", help="fsync on every flush (survives power loss; slower)")
    parser.add_argument("--compression", choices=("none", "zstd"), default="none", help="chunk compression")
    parser.add_argument("--polling-interval", type=float, default=0.2, metavar="S",
                        help="how often the graph is searched for new topics (default 0.2 s)")
    parser.add_argument("--queue-depth", type=int, default=DEFAULT_QUEUE_DEPTH, metavar="N",
                        help=f"subscription queue depth per topic; absorbs moments when the recorder is not "
                             f"scheduled (default {DEFAULT_QUEUE_DEPTH})")
    parser.add_argument("--duration", type=float, default=0.0, metavar="S",
                        help="stop by itself after this many seconds (0 = until SIGINT/SIGTERM)")
    parser.add_argument("--status-period", type=float, default=0.0, metavar="S",
                        help="log the message counts this often (0 = only at the end)")


def _writer_settings(**kw) -> WriterSettings:
    from sail_bringup.bag.writer import WriterSettings

    return WriterSettings(**kw)


def record_options(args: argparse.Namespace) -> RecordOptions:
    """Validate parsed record arguments into :class:`RecordOptions` (raises BagOptionError)."""
    if args.queue_depth < 1:
        raise BagOptionError(f"--queue-depth {args.queue_depth} must be >= 1")
    return RecordOptions(
        output=args.output if args.output is not None else default_output_dir(),
        selection=TopicFilter(tuple(args.topics), args.regex, args.exclude, args.include_hidden_topics),
        writer=_writer_settings(
            chunk_size_bytes=args.chunk_size, flush_period_s=args.flush_period, fsync=args.fsync,
            max_bag_size_bytes=args.max_bag_size, max_bag_duration_s=args.max_bag_duration,
            compression=args.compression,
        ),
        overwrite=args.overwrite,
        poll_period_s=_positive("--polling-interval", args.polling_interval, allow_zero=False),
        queue_depth=args.queue_depth,
        duration_s=_positive("--duration", args.duration),
        status_period_s=_positive("--status-period", args.status_period),
    )


def add_play_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``sailbot bag play`` / ``bag_player``, modelled on ``ros2 bag play``."""
    parser.add_argument("bag", type=Path, help="bag directory (metadata.yaml + .mcap/.db3) or a .mcap/.db3 file")
    parser.add_argument("-r", "--rate", type=float, default=1.0, help="playback speed factor (default 1)")
    parser.add_argument("--topics", nargs="+", default=[], metavar="TOPIC", help="play only these topics")
    parser.add_argument("-e", "--regex", default=None, metavar="REGEX", help="play only topics matching this")
    parser.add_argument("-x", "--exclude", default=None, metavar="REGEX", help="do not play topics matching this")
    parser.add_argument("-l", "--loop", action="store_true", help="play the bag again and again until stopped")
    parser.add_argument("--start-offset", type=float, default=0.0, metavar="S",
                        help="skip the first S seconds of the bag")
    parser.add_argument("-m", "--remap", nargs="+", default=[], metavar="OLD:=NEW",
                        help="publish topic OLD under the name NEW")
    parser.add_argument("--clock", nargs="?", type=float, const=40.0, default=0.0, metavar="HZ",
                        help="publish /clock from the bag time at HZ (default 40 when given)")
    parser.add_argument("--delay", type=float, default=0.0, metavar="S", help="wait S seconds before playing")
    parser.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                        help="wait up to S seconds until every played topic (and /clock with --clock) "
                             "has a subscriber")
    parser.add_argument("--ack-timeout", type=float, default=2.0, metavar="S",
                        help="at the end, wait up to S seconds for reliable subscribers to acknowledge")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def play_options(args: argparse.Namespace) -> PlayOptions:
    """Validate parsed play arguments into :class:`PlayOptions` (raises BagOptionError)."""
    clock_hz = _positive("--clock", args.clock)
    if clock_hz > 1000.0:
        raise BagOptionError(f"--clock {clock_hz} Hz is outside [0, 1000]")
    return PlayOptions(
        bag=args.bag,
        selection=TopicFilter(tuple(args.topics), args.regex, args.exclude, include_hidden=True),
        rate=check_rate(args.rate),
        loop=args.loop,
        start_offset_s=_positive("--start-offset", args.start_offset),
        remaps=parse_remaps(args.remap),
        clock_hz=clock_hz,
        delay_s=_positive("--delay", args.delay),
        wait_for_subscribers_s=_positive("--wait-for-subscribers", args.wait_for_subscribers),
        ack_timeout_s=_positive("--ack-timeout", args.ack_timeout),
        progress=not args.no_progress,
    )


def split_ros_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """Split ``[prog, *opts, --ros-args, *ros, --, *more]`` into (our options, ``[prog, --ros-args, ...]``).

    rclpy's own ``remove_ros_args`` would also eat ``OLD:=NEW`` values of ``--remap`` (legacy remap
    syntax), so only explicit ``--ros-args`` sections go to rclpy.
    """
    prog, rest = argv[:1], argv[1:]
    ours: list[str] = []
    ros: list[str] = []
    i = 0
    while i < len(rest):
        if rest[i] == "--ros-args":
            j = i + 1
            while j < len(rest) and rest[j] != "--":
                j += 1
            ros += rest[i:j]
            i = j + 1
        else:
            ours.append(rest[i])
            i += 1
    return ours, prog + ros
