"""Two-process DDS self-test used by ``sailbot doctor``.

``python -m sail_bringup.selftest pub TOPIC`` publishes std_msgs/String at 10 Hz
until stopped; ``python -m sail_bringup.selftest sub TOPIC N TIMEOUT_S`` exits 0
after receiving N messages, 1 on timeout. Both use reliable QoS.
"""

from __future__ import annotations

import sys
import time


def _pub(topic: str) -> int:
    import rclpy
    from std_msgs.msg import String

    from sail_msgs_py.rosutil import spin_node

    def make() -> rclpy.node.Node:
        node = rclpy.create_node("sailbot_doctor_pub")
        pub = node.create_publisher(String, topic, 10)
        count = [0]

        def tick() -> None:
            count[0] += 1
            pub.publish(String(data=f"sailbot doctor {count[0]}"))

        node.create_timer(0.1, tick)
        return node

    return spin_node(make)


def _sub(topic: str, want: int, timeout_s: float) -> int:
    import rclpy
    from std_msgs.msg import String

    from sail_msgs_py.rosutil import ros_session

    got: list[str] = []
    with ros_session():
        node = rclpy.create_node("sailbot_doctor_sub")
        node.create_subscription(String, topic, lambda m: got.append(m.data), 10)
        deadline = time.monotonic() + timeout_s
        while len(got) < want and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
    print(f"received {len(got)} of {want}", flush=True)
    return 0 if len(got) >= want else 1


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) >= 2 and args[0] == "pub":
        return _pub(args[1])
    if len(args) == 4 and args[0] == "sub":
        return _sub(args[1], int(args[2]), float(args[3]))
    print("usage: python -m sail_bringup.selftest pub TOPIC | sub TOPIC N TIMEOUT_S", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
