"""Helper processes for the bag tests and bench/bag.py (run as ``python -m bag_procs`` from this folder).

``pub``: publish ``--count`` sensor_msgs/NavSatFix at ``--rate`` Hz on ``--topic``. Message i has
``header.stamp = (i, 0)``, ``latitude = 10 + i*1e-6``, ``longitude = -20 - i*1e-6``,
``altitude = 0.5*i``, ``position_covariance[0] = i`` and ``frame_id = "gps"``: see :func:`expected`.
``sub``: receive NavSatFix (or ``--kind clock``: /clock) on ``--topic`` until ``--count`` arrived or
``--idle-timeout`` passed, then write ``[[seq or clock_ns, recv_monotonic_ns], ...]`` to ``--out`` (JSON).
Receive times are CLOCK_MONOTONIC, the same clock in every process of the machine.
"""

from __future__ import annotations

import argparse
import json
import sys
import time


def expected(i: int) -> dict[str, float]:
    """The field values of message ``i`` (what the tests compare the decoded bag with)."""
    return {"sec": i, "latitude": 10.0 + i * 1e-6, "longitude": -20.0 - i * 1e-6, "altitude": 0.5 * i,
            "cov0": float(i)}


def _qos(kind: str, depth: int, latched: bool = False):
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    rel = ReliabilityPolicy.RELIABLE if kind == "reliable" else ReliabilityPolicy.BEST_EFFORT
    dur = DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE
    return QoSProfile(depth=depth, reliability=rel, durability=dur)


def _subscribers_ready(node, pubr, args: argparse.Namespace) -> bool:
    """At least ``--min-subs`` matched; with ``--wait-node``, also a subscription of that node discovered
    on the topic and every discovered subscription matched (so a stray subscriber of the same topic in
    the domain cannot be the one that lets the publishing start)."""
    matched = pubr.get_subscription_count()
    if matched < args.min_subs:
        return False
    if args.wait_node is None:
        return True
    infos = node.get_subscriptions_info_by_topic(args.topic)
    return any(i.node_name == args.wait_node for i in infos) and matched >= len(infos)


def pub(args: argparse.Namespace) -> int:
    import rclpy
    from sensor_msgs.msg import NavSatFix

    from sail_msgs_py.rosutil import ros_session

    with ros_session():
        node = rclpy.create_node("bag_test_pub")
        pubr = node.create_publisher(NavSatFix, args.topic, _qos(args.qos, args.depth))
        deadline = time.monotonic() + args.wait_subs
        while not _subscribers_ready(node, pubr, args) and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(args.settle)
        msg = NavSatFix()
        msg.header.frame_id = "gps"
        msg.status.status = 0  # STATUS_FIX
        t0 = time.monotonic()
        print(f"publishing {args.count} at {args.rate} Hz (subscribers {pubr.get_subscription_count()}) "
              f"t0_monotonic={t0:.6f}", flush=True)
        i = 0
        try:
            while i < args.count:
                due = min(args.count, int((time.monotonic() - t0) * args.rate) + 1)
                while i < due:
                    e = expected(i)
                    msg.header.stamp.sec = i
                    msg.latitude, msg.longitude, msg.altitude = e["latitude"], e["longitude"], e["altitude"]
                    msg.position_covariance[0] = e["cov0"]
                    pubr.publish(msg)
                    i += 1
                next_due = t0 + i / args.rate
                time.sleep(max(0.0, min(0.002, next_due - time.monotonic())))
        except KeyboardInterrupt:
            pass
        elapsed = time.monotonic() - t0
        print(f"published {i} in {elapsed:.3f} s ({i / max(elapsed, 1e-9):.0f} msg/s)", flush=True)
        if args.qos == "reliable":
            pubr.wait_for_all_acked(rclpy.duration.Duration(seconds=args.linger))
        time.sleep(0.2)
        node.destroy_node()
    return 0


def sub(args: argparse.Namespace) -> int:
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from sensor_msgs.msg import NavSatFix

    from sail_msgs_py.rosutil import ros_session

    got: list[tuple[int, int]] = []
    with ros_session():
        node = rclpy.create_node("bag_test_sub")
        if args.kind == "clock":
            from rosgraph_msgs.msg import Clock

            node.create_subscription(
                Clock, args.topic,
                lambda m: got.append((m.clock.sec * 1_000_000_000 + m.clock.nanosec, time.monotonic_ns())),
                _qos(args.qos, args.depth),
            )
        else:
            node.create_subscription(
                NavSatFix, args.topic, lambda m: got.append((m.header.stamp.sec, time.monotonic_ns())),
                _qos(args.qos, args.depth, args.latched),
            )
        print("subscribed", flush=True)
        last = time.monotonic()
        start = last
        try:
            while len(got) < args.count:
                n = len(got)
                rclpy.spin_once(node, timeout_sec=0.01)
                now = time.monotonic()
                if len(got) != n:
                    last = now
                elif (got and now - last > args.idle_timeout) or (not got and now - start > args.start_timeout):
                    break
        except (KeyboardInterrupt, ExternalShutdownException):  # stopped by a signal: write what arrived
            pass
        node.destroy_node()
    with open(args.out, "w") as fh:
        json.dump(got, fh)
    print(f"received {len(got)}", flush=True)
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="bag_procs")
    p.add_argument("mode", choices=("pub", "sub"))
    p.add_argument("--topic", default="/gps/fix")
    p.add_argument("--count", type=int, default=1000)
    p.add_argument("--rate", type=float, default=1000.0)
    p.add_argument("--qos", choices=("reliable", "best_effort"), default="reliable")
    p.add_argument("--depth", type=int, default=100)
    p.add_argument("--wait-subs", type=float, default=10.0)
    p.add_argument("--min-subs", type=int, default=1)
    p.add_argument("--wait-node", default=None,
                   help="pub: also wait until this node's subscription is discovered and all are matched")
    p.add_argument("--settle", type=float, default=0.3)
    p.add_argument("--linger", type=float, default=5.0)
    p.add_argument("--idle-timeout", type=float, default=10.0, help="sub: stop this long after the last message")
    p.add_argument("--start-timeout", type=float, default=30.0, help="sub: give up if nothing came in this long")
    p.add_argument("--out", default="received.json")
    p.add_argument("--latched", action="store_true", help="sub: transient local durability")
    p.add_argument("--kind", choices=("navsat", "clock"), default="navsat",
                   help="sub: NavSatFix (records header.stamp.sec) or rosgraph_msgs/Clock (records clock ns)")
    args = p.parse_args(argv)
    return pub(args) if args.mode == "pub" else sub(args)


if __name__ == "__main__":
    sys.exit(main())
