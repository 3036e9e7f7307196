"""The start handshake's reader side in a pilot node process: 'clock matched' waits for the start inputs."""

from __future__ import annotations

import time

from sail_msgs_py import topics
from sail_msgs_py.procs import ProcessGroup
from sail_msgs_py.rosutil import CLOCK_MATCHED_MESSAGE, CLOCK_MATCHED_PATTERN, READY_PATTERN, Probe, ros_session

NODE = "sail_pilot.nodes.sail_controller_node"


def test_clock_matched_waits_until_each_start_input_has_its_writers(node_procs: ProcessGroup) -> None:
    node = node_procs.start_python("sail_start", NODE, [
        "--ros-args", "-p", "use_sim_time:=true", "-p", "start_inputs:=['pilot/sail_request=1']"])
    node.wait_for_log(READY_PATTERN, 60)
    with ros_session([]):
        probe = Probe("start_inputs_probe")
        clock = probe.publisher(topics.CLOCK)
        assert probe.spin_until(lambda: clock.get_subscription_count() >= 1, 30)
        probe.spin_for(2.0)  # 200 looks of the node's watch: its /clock has a writer, its input none
        assert CLOCK_MATCHED_MESSAGE not in node.log_text()
        probe.publisher(topics.PILOT_SAIL_REQUEST)
        node.wait_for_log(CLOCK_MATCHED_PATTERN, 30)
        probe.close()


def test_a_start_input_the_node_does_not_read_is_refused_by_name(node_procs: ProcessGroup) -> None:
    node = node_procs.start_python("sail_bad_start", NODE, [
        "--ros-args", "-p", "start_inputs:=['imu/data=1']"])
    t0 = time.monotonic()
    while node.poll() is None and time.monotonic() - t0 < 60.0:
        time.sleep(0.05)
    assert node.poll() == 2
    text = node.log_text()
    assert "parameter 'start_inputs': entry 'imu/data=1' is not valid; allowed: 'topic=count' with topic one of" in text
    assert "pilot/sail_request" in text
