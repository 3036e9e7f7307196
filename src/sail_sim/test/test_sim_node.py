"""sim_node as a real process: clock and ground truth, pause service, rudder sign, bad parameters."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from sail_msgs_py import msgconv, topics
from sail_msgs_py.frames import rpy_from_quaternion
from sail_msgs_py.procs import ProcessGroup
from sail_msgs_py.rosutil import READY_PATTERN, Probe, ros_session

pytestmark = pytest.mark.ros
REPO = Path(__file__).resolve().parents[3]


def yaw_of(odom: object) -> float:
    o = odom.pose.pose.orientation  # type: ignore[attr-defined]
    return rpy_from_quaternion(o.x, o.y, o.z, o.w)[2]


def call_pause(probe: Probe, paused: bool) -> str:
    from std_srvs.srv import SetBool

    cli = probe.node.create_client(SetBool, topics.SIM_PAUSE_SERVICE.lstrip("/"))
    assert probe.spin_until(cli.service_is_ready, 20), "pause service not available"
    fut = cli.call_async(SetBool.Request(data=paused))
    assert probe.spin_until(fut.done, 10)
    return fut.result().message


def test_paused_start_then_run_and_rudder_turns_to_port(node_procs: ProcessGroup) -> None:
    sim = node_procs.start_python("sim", "sail_sim.nodes.sim_node", [
        "--ros-args", "--params-file", str(REPO / "config" / "nodes" / "sim_node.yaml"),
        "-p", "paused:=true", "-p", "real_time_factor:=20.0", "-p", "start_speed_mps:=2.0",
        "-p", "wind_speed_mps:=0.0"])
    sim.wait_for_log(READY_PATTERN, 60)
    with ros_session([]):
        probe = Probe("sim_probe")
        clocks = probe.collect(topics.CLOCK)
        odoms = probe.collect(topics.SIM_ODOM)
        joints = probe.collect(topics.SIM_JOINT_STATES)
        rudder = probe.publisher(topics.CMD_RUDDER)
        probe.spin_for(1.5)
        # Paused: time stands still.
        assert all(msgconv.stamp_to_s(c.clock) == 0.0 for c in clocks)
        assert "running" in call_pause(probe, False)
        from std_msgs.msg import Float64

        assert probe.spin_until(lambda: len(odoms) > 5, 20)
        yaw0 = yaw_of(odoms[-1])
        t0 = msgconv.stamp_to_s(odoms[-1].header.stamp)
        ok = probe.spin_until(lambda: (rudder.publish(Float64(data=math.radians(20.0))) or True)
                              and msgconv.stamp_to_s(odoms[-1].header.stamp) > t0 + 10.0, 20)
        assert ok
        turned = yaw_of(odoms[-1]) - yaw0
        assert turned > 0.2, f"positive rudder must raise the ENU yaw (turned {turned:.3f} rad)"
        assert joints[-1].name == ["rudder_joint", "sail_joint"]
        assert joints[-1].position[0] == pytest.approx(math.radians(20.0), abs=1e-6)
        stamp = msgconv.stamp_to_s(clocks[-1].clock)
        assert "paused" in call_pause(probe, True)
        probe.spin_for(1.0)
        held = msgconv.stamp_to_s(clocks[-1].clock)
        probe.spin_for(1.0)
        assert msgconv.stamp_to_s(clocks[-1].clock) == held >= stamp
        probe.close()
    # the node ran its physics on the ahead-of-time kernels (sail_sim.aot): numba never came in
    assert sim.pid is not None
    maps = Path(f"/proc/{sim.pid}/maps").read_text()
    assert "/numba/" not in maps and "llvmlite" not in maps, "sim_node imported numba"


def test_unknown_boat_is_refused(node_procs: ProcessGroup) -> None:
    p = node_procs.start_python("sim_bad", "sail_sim.nodes.sim_node", ["--ros-args", "-p", "boat:=no_such_boat"])
    assert p.wait(60) == 2
    assert "no_such_boat" in p.log_text() and "first_class_8" in p.log_text()


def test_an_unknown_executor_is_refused_before_the_node_starts(node_procs: ProcessGroup) -> None:
    import os

    env = dict(os.environ, SAILBOT_EXECUTOR="multi")
    p = node_procs.start_python("sim_exec", "sail_sim.nodes.sim_node", ["--ros-args", "-p", "paused:=true"], env=env)
    assert p.wait(60) == 2
    assert "SAILBOT_EXECUTOR = 'multi': allowed: events, single" in p.log_text()


def test_the_python_executor_still_runs_the_node(node_procs: ProcessGroup) -> None:
    import os

    env = dict(os.environ, SAILBOT_EXECUTOR="single")
    sim = node_procs.start_python("sim_single", "sail_sim.nodes.sim_node", [
        "--ros-args", "-p", "real_time_factor:=20.0"], env=env)
    sim.wait_for_log(READY_PATTERN, 60)
    with ros_session([]):
        probe = Probe("sim_single_probe")
        odoms = probe.collect(topics.SIM_ODOM)
        assert probe.spin_until(lambda: len(odoms) >= 20, 30), f"{len(odoms)} odometry messages"
        stamps = [msgconv.stamp_to_s(o.header.stamp) for o in odoms]
        assert stamps == sorted(stamps) and stamps[-1] > stamps[0]
        probe.close()
    assert sim.stop() == 0


def test_a_diverging_integration_stops_the_node_with_time_state_and_culprit(node_procs: ProcessGroup) -> None:
    # every value is allowed, but a 0.5 s RK4 step is unstable for the 1.8 m robot in 40 m/s of wind
    sim = node_procs.start_python("sim_diverge", "sail_sim.nodes.sim_node", [
        "--ros-args", "-p", "boat:=robot_1m8", "-p", "dt_s:=0.5", "-p", "wind_speed_mps:=40.0",
        "-p", "real_time_factor:=10.0"])
    assert sim.wait(60) == 2
    log = sim.log_text()
    assert "error: the simulation diverged at t = " in log
    assert "state: east_m=" in log and "inputs: wind 40 m/s" in log
    assert "most likely at fault: dt_s, the physics step (0.5 s)" in log
    assert "Traceback" not in log


def test_an_implausible_environment_file_is_refused_naming_the_field(node_procs: ProcessGroup, tmp_path: Path) -> None:
    env_file = tmp_path / "environment.yaml"
    env_file.write_text("environment:\n  wind: {from_deg: 150, speed_mps: 1.0e+6}\n")
    p = node_procs.start_python("sim_gale", "sail_sim.nodes.sim_node", [
        "--ros-args", "-p", f"environment_file:={env_file}"])
    assert p.wait(60) == 2
    assert f"error: {env_file}: environment.wind.speed_mps: 1000000.0: a number in [0, 60] m/s" in p.log_text()


def test_start_readers_entries_are_checked() -> None:
    from sail_msgs_py.params import ParameterError
    from sail_sim.nodes.sim_params import start_readers

    known = ("clock", "sim/odom")
    assert start_readers(["", "clock=3", "/sim/odom = 0"], known) == {"clock": 3, "sim/odom": 0}
    for bad, what in (("clock", "'clock'"), ("sim/wind=1", "'sim/wind=1'"), ("clock=x", "count 'x'"),
                      ("clock=1001", "count '1001'"), ("clock=-1", "count '-1'")):
        with pytest.raises(ParameterError, match=f"parameter 'start_readers': entry .*{what}") as e:
            start_readers([bad], known)
        assert "allowed: 'topic=count' with topic one of clock, sim/odom and count in [0, 1000]" in str(e.value)


def test_a_start_waits_for_the_matched_readers_it_was_told_of(node_procs: ProcessGroup) -> None:
    """Resuming is refused, naming what is missing, until /clock has matched two readers; a node on sim time
    logs 'clock matched' once its own /clock reader has matched a publisher (here: its own)."""
    from sail_msgs_py.rosutil import CLOCK_MATCHED_MESSAGE, CLOCK_MATCHED_PATTERN

    sim = node_procs.start_python("sim_readers", "sail_sim.nodes.sim_node", [
        "--ros-args", "-p", "paused:=true", "-p", "start_readers:=['clock=2', 'sim/odom=1']"])
    sim.wait_for_log(READY_PATTERN, 60)
    with ros_session([]):
        probe = Probe("readers_probe")
        probe.collect(topics.CLOCK)
        probe.collect(topics.SIM_ODOM)
        # once both probe readers have matched, exactly the second /clock reader is missing (never a start)
        one_missing = "not started: waiting for matched subscriptions: /clock 1 of 2"
        answers: list[str] = []
        assert probe.spin_until(lambda: answers.append(call_pause(probe, False)) or answers[-1] == one_missing, 20), \
            answers[-3:]
        assert all(a.startswith("not started: waiting for matched subscriptions: /clock") for a in answers)
        probe.collect(topics.CLOCK)  # the second reader
        assert probe.spin_until(lambda: "running" in call_pause(probe, False), 20)
        probe.close()
    assert CLOCK_MATCHED_MESSAGE not in sim.log_text()  # not on sim time: no /clock reader
    timed = node_procs.start_python("sim_timed", "sail_sim.nodes.sim_node", [
        "--ros-args", "-p", "paused:=true", "-p", "use_sim_time:=true"])
    timed.wait_for_log(CLOCK_MATCHED_PATTERN, 60)


def test_the_clock_grid_with_a_phase() -> None:
    """/clock after t = 0 at k * period + phase; a time summed from 0.05 s steps still finds its tick."""
    from sail_sim.nodes.sim_node import next_clock_s

    t = 0.0
    ticks = []
    nxt = next_clock_s(t, 0.25, 0.1)
    for _ in range(40):  # 2 s of 0.05 s steps, as sim_node's loop compares them
        t += 0.05
        if t + 1e-9 >= nxt:
            ticks.append(round(t, 9))
            nxt = next_clock_s(t, 0.25, 0.1)
    assert ticks == [0.1, 0.35, 0.6, 0.85, 1.1, 1.35, 1.6, 1.85]
    assert next_clock_s(0.25, 0.25, 0.0) == 0.5 and next_clock_s(0.0, 0.1, 0.0) == 0.1
