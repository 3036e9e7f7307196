"""``bag_player``: replay a bag onto the ROS graph with its original timing (``ros2 bag play``).

Usage: ``bag_player BAG [--rate R] [--topics T ... | --regex R] [--exclude R] [--loop]
[--start-offset S] [--remap OLD:=NEW ...] [--clock [HZ]] [--ros-args ...]``
(``sailbot bag play`` takes the same options). It reads our bags, real rosbag2
bags (MCAP or sqlite3, through rosbags) and bare MCAP files, and publishes each
message's raw CDR bytes at ``first_wall + (t - t_first) / rate``. Publisher QoS
comes from the bag's ``offered_qos_profiles``. With ``--clock`` it publishes
``/clock`` from the bag time. SIGINT/SIGTERM stop playback cleanly (exit 0).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from typing import Any

import rclpy
from rclpy.duration import Duration
from rclpy.node import Node

from sail_bringup.bag.discovery import msg_class
from sail_bringup.bag.errors import BagOptionError, UnknownTypeError
from sail_bringup.bag.options import PlayOptions, add_play_arguments, play_options, split_ros_args
from sail_bringup.bag.pacing import Pacer, offset_start_ns
from sail_bringup.bag.qos import playback_choice
from sail_bringup.bag.reader import BagReader, open_bag
from sail_msgs_py import topics as contract
from sail_msgs_py.errors import SailbotError
from sail_msgs_py.rosutil import ros_session

NODE_NAME = "bag_player"
MATCH_SETTLE_S = 0.3
"""Pause after every publisher has matched a subscriber, before playing (s)."""
SLEEP_SLICE_S = 0.05
"""Longest single sleep, so that a shutdown is noticed quickly (s)."""


class BagPlayer(Node):
    """Publishers for the selected topics of an open bag, and the paced playback loop."""

    def __init__(self, options: PlayOptions, bag: BagReader) -> None:
        super().__init__(NODE_NAME)
        self.options = options
        self.bag = bag
        self.topics = options.selection.select(bag.topics)
        if not self.topics:
            raise BagOptionError(
                f"--topics/--regex/--exclude select no topic of bag {bag.path} (it has: {', '.join(bag.topics)})"
            )
        self.publishers_by_topic = {}
        for topic in self.topics:
            info = bag.topics[topic]
            try:
                cls = msg_class(info.msgtype)
            except UnknownTypeError as exc:
                raise UnknownTypeError(
                    f"bag {bag.path}, topic {topic}: {exc}; install the message package or use --exclude"
                ) from None
            spec = playback_choice(info.qos)
            name = options.remaps.get(topic, topic)
            self.publishers_by_topic[topic] = self.create_publisher(cls, name, spec.to_rclpy())
        self.clock_pub = None
        if options.clock_hz:
            from rosgraph_msgs.msg import Clock

            self.clock_pub = self.create_publisher(Clock, contract.CLOCK.name, contract.CLOCK.qos.to_rclpy())
        self.played = 0

    def _waited(self) -> dict[str, Any]:
        """The publishers a start waits for: every played topic's, and /clock's with ``--clock``."""
        pubs = {self.options.remaps.get(t, t): p for t, p in self.publishers_by_topic.items()}
        if self.clock_pub is not None:
            pubs[contract.CLOCK.name] = self.clock_pub
        return pubs

    def missing_subscribers(self) -> list[str]:
        """The published topics (names as published) that have no matched subscription yet."""
        return [name for name, p in self._waited().items() if p.get_subscription_count() == 0]

    def wait_for_subscribers(self, timeout_s: float) -> bool:
        """Wait until every publisher (/clock's too) has a subscriber, at most ``timeout_s``; True if all have one."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and rclpy.ok(context=self.context):
            if not self.missing_subscribers():
                # Our side has matched; give the subscribers' side of discovery a moment as well, or
                # the first samples arrive late (repaired by a heartbeat) or not at all (best effort).
                time.sleep(MATCH_SETTLE_S)
                return True
            time.sleep(0.02)
        return not self.missing_subscribers()

    def _publish_clock(self, t_ns: int) -> None:
        from rosgraph_msgs.msg import Clock

        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = divmod(int(t_ns), 1_000_000_000)
        self.clock_pub.publish(msg)

    def _sleep_until(self, due_s: float, pacer: Pacer) -> bool:
        """Sleep until ``due_s`` (monotonic), publishing /clock ticks meanwhile; False on shutdown."""
        period = 1.0 / self.options.clock_hz if self.clock_pub is not None else None
        while True:
            if not rclpy.ok(context=self.context):
                return False
            now = time.monotonic()
            if period is not None and now >= self._next_clock_s:
                self._publish_clock(pacer.bag_time_ns(now))
                self._next_clock_s += period * max(1, int((now - self._next_clock_s) / period) + 1)
            wake = due_s if period is None else min(due_s, self._next_clock_s)
            if now >= due_s:
                return True
            time.sleep(min(SLEEP_SLICE_S, max(0.0, wake - now)))

    def play_once(self, progress) -> bool:
        """One pass through the bag; False if playback was stopped."""
        start_ns = offset_start_ns(self.bag.start_ns, self.bag.end_ns, self.options.start_offset_s)
        pacer = Pacer(start_ns, time.monotonic(), self.options.rate)
        self._next_clock_s = pacer.wall_start_s
        for msg in self.bag.messages(self.topics, start_ns=start_ns):
            if not self._sleep_until(pacer.due_s(msg.t_ns), pacer):
                return False
            self.publishers_by_topic[msg.topic].publish(msg.data)
            self.played += 1
            if progress is not None:
                progress.update(1)
        return True

    def play(self) -> None:
        """Play (``--loop``: again and again), then let reliable subscribers acknowledge."""
        from tqdm import tqdm

        opts = self.options
        if opts.delay_s:
            time.sleep(opts.delay_s)
        if opts.wait_for_subscribers_s and not self.wait_for_subscribers(opts.wait_for_subscribers_s):
            self.get_logger().warning(f"no subscriber after {opts.wait_for_subscribers_s} s on: "
                                      f"{', '.join(self.missing_subscribers())}")
        total = sum(self.bag.topics[t].count for t in self.topics)
        show = opts.progress and sys.stderr.isatty()
        t0 = time.monotonic()
        with tqdm(total=None if opts.loop else total, unit="msg", disable=not show, file=sys.stderr) as bar:
            while self.play_once(bar) and opts.loop:
                pass
        for pub in self.publishers_by_topic.values():
            if rclpy.ok(context=self.context):
                pub.wait_for_all_acked(Duration(seconds=opts.ack_timeout_s))
        print(f"bag_player: played {self.played} messages on {len(self.topics)} topics in "
              f"{time.monotonic() - t0:.3f} s", flush=True)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="bag_player", description=__doc__.split("\n\n")[0])
    add_play_arguments(parser)
    return parser


def run(options: PlayOptions, ros_args: Sequence[str] | None = None) -> int:
    """Open the bag, check its types, play it; SailbotError for bad input (the caller prints it)."""
    import os

    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    with open_bag(options.bag) as bag:
        offset_start_ns(bag.start_ns, bag.end_ns, options.start_offset_s)  # validate before ROS starts
        with ros_session(ros_args):
            node = BagPlayer(options, bag)
            try:
                node.play()
            except KeyboardInterrupt:
                print(f"bag_player: interrupted after {node.played} messages", flush=True)
            finally:
                node.destroy_node()
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    full = list(sys.argv if argv is None else [sys.argv[0], *argv])
    ours, ros_args = split_ros_args(full)
    args = build_parser().parse_args(ours)
    try:
        return run(play_options(args), ros_args)
    except SailbotError as exc:
        print(f"bag_player: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
