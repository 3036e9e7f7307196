"""StopSignals in-process, and a node stopped by SIGINT in the middle of a callback (a real process)."""

from __future__ import annotations

import os
import signal
import sys
import textwrap
from pathlib import Path

import pytest

from sail_msgs_py.procs import ProcessGroup, ros_env
from sail_msgs_py.rosutil import READY_PATTERN
from sail_msgs_py.stopsignals import StopSignals


def test_a_first_signal_is_a_request_a_second_an_interrupt() -> None:
    before = signal.getsignal(signal.SIGINT)
    with StopSignals() as stop:
        assert not stop.requested
        os.kill(os.getpid(), signal.SIGTERM)
        assert stop.requested and stop.received == signal.SIGTERM
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
    assert signal.getsignal(signal.SIGINT) is before


BUSY_NODE = textwrap.dedent('''
    import sys, time
    import rclpy
    from std_msgs.msg import String
    from sail_msgs_py.rosutil import spin_node

    class Busy:
        """A node whose timer callback is busy 80 ms and then publishes: a signal lands inside it."""
        def __init__(self):
            self.node = rclpy.create_node("busy_node")
            self.pub = self.node.create_publisher(String, "busy", 10)
            self.node.create_timer(0.01, self.tick)
            self.ticks = 0
        def tick(self):
            self.ticks += 1
            if self.ticks == 1:
                print("busy: first tick", flush=True)
            t = time.monotonic()
            while time.monotonic() - t < 0.08:
                pass
            self.pub.publish(String(data=str(self.ticks)))

    class Node:
        def __new__(cls):
            b = Busy()
            b.node.close = lambda: print(f"closed after {b.ticks} ticks; last publish ok: "
                                         f"{b.pub.publish(String(data='bye')) is None}", flush=True)
            return b.node

    sys.exit(spin_node(Node))
''')


@pytest.mark.ros
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_inside_a_callback_stops_the_node_after_it(tmp_path: Path, sig: int) -> None:
    """The callback runs to its end (no KeyboardInterrupt inside it, no shut-down context under its publish):
    exit code 0, no '[FATAL] Exception in ... callback', and the node still publishes while it closes."""
    script = tmp_path / "busy_node.py"
    script.write_text(BUSY_NODE)
    with ProcessGroup(tmp_path / "logs") as group:
        p = group.start_exe("busy", [sys.executable, str(script)], env=ros_env())
        p.wait_for_log(READY_PATTERN, 60)
        p.wait_for_log("busy: first tick", 30)
        p.signal(sig)
        assert p.wait(20) == 0
        log = p.log_text()
    assert "FATAL" not in log and "Traceback" not in log and "Exception in" not in log, log
    assert "last publish ok: True" in log, log
