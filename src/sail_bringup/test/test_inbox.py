"""RawInbox over real DDS: nothing is handled until a poll, a poll hands over every queued message in order,
and a subscription keeps only its depth's newest messages between two polls."""

from __future__ import annotations

from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from std_msgs.msg import Float64

from sail_bringup.bag.inbox import RawInbox
from sail_msgs_py.rosutil import Probe, ros_session

TOPIC = "/inbox_test"


def test_a_poll_takes_what_is_queued_and_the_depth_bounds_it() -> None:
    with ros_session([]):
        probe = Probe("inbox_probe")
        inbox = RawInbox("inbox_under_test", probe.node.context)
        got: list[float] = []
        qos = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)
        inbox.open(TOPIC, Float64, qos, lambda data: got.append(deserialize_message(data, Float64).data))
        assert TOPIC in inbox and inbox.topics == [TOPIC]
        pub = probe.node.create_publisher(Float64, TOPIC, qos)
        assert probe.spin_until(lambda: pub.get_subscription_count() >= 1, 30)
        for x in (1.0, 2.0, 3.0):
            pub.publish(Float64(data=x))
        probe.spin_for(0.5)  # a spun node beside the inbox: the inbox's own handler still waits for a poll
        assert got == []
        assert inbox.poll() == 3 and got == [1.0, 2.0, 3.0]
        assert inbox.poll() == 0
        for k in range(12):  # more than the depth between two polls: the newest five are kept
            pub.publish(Float64(data=10.0 + k))
        probe.spin_for(0.5)
        assert inbox.poll() == 5 and got[3:] == [17.0, 18.0, 19.0, 20.0, 21.0]
        assert inbox.taken(TOPIC) == 8
        inbox.close(TOPIC)
        assert TOPIC not in inbox and inbox.poll() == 0
        inbox.destroy()
        probe.close()


def test_the_inbox_keeps_its_name_under_the_launchers_node_remap() -> None:
    """Launchers start a node with a global ``-r __node:=<name>``, which renames every node of the process:
    without its own remap the inbox would be a second node with its host's name."""
    from rclpy.node import Node

    from sail_bringup.bag.inbox import INBOX_SUFFIX

    with ros_session(["--ros-args", "-r", "__node:=inbox_host"]):
        host = Node("anything")
        inbox = RawInbox("inbox_host" + INBOX_SUFFIX, host.context)
        assert host.get_name() == "inbox_host"
        assert inbox.node.get_name() == "inbox_host_inbox"
        inbox.destroy()
        host.destroy_node()
