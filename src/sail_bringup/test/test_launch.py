"""GraphLaunch with real node processes: parameter files, readiness, death detection, ordered stop."""

from __future__ import annotations

import signal
from pathlib import Path

import pytest
import yaml

from sail_bringup.errors import BringupError
from sail_bringup.launch import GraphLaunch, NodeDiedError, NodeSpec
from sail_bringup.mission import load_mission
from sail_msgs_py.rosutil import READY_PATTERN


def specs() -> list[NodeSpec]:
    return [
        NodeSpec("talker_a", "sail_bringup.selftest", {}, extra_args=["pub", "launch_test_a"]),
        NodeSpec("talker_b", "sail_bringup.selftest", {}, extra_args=["pub", "launch_test_b"], namespace="/boat2"),
    ]


def test_param_files_nodes_and_ordered_stop(tmp_path: Path) -> None:
    with GraphLaunch(tmp_path, specs()) as g:
        files = g.write_param_files()
        doc = yaml.safe_load(files["talker_a"].read_text())
        assert doc == {"talker_a": {"ros__parameters": {"use_sim_time": True}}}
        assert "Reproduce: python -m sail_bringup.selftest" in files["talker_a"].read_text()
        g.start()
        g.wait_for_logs({"talker_a": READY_PATTERN, "talker_b": READY_PATTERN}, timeout_s=20)
        assert sorted(g.alive()) == ["talker_a", "talker_b"]
        g.check_alive()
        codes = g.stop(order=["talker_a"])
        assert list(codes) == ["talker_a", "talker_b"]
        assert g.alive() == []
        assert all(c == 0 for c in codes.values()), codes  # SIGINT is a clean exit for spin_node


def test_a_dead_node_is_named_with_its_log(tmp_path: Path) -> None:
    with GraphLaunch(tmp_path, specs()) as g:
        g.start()
        g.procs["talker_b"].signal(signal.SIGKILL)
        g.procs["talker_b"].wait(10)
        with pytest.raises(NodeDiedError, match=r"node 'talker_b' exited with code -9") as info:
            g.check_alive()
        assert info.value.name == "talker_b"
    assert g.alive() == []


def test_readiness_timeout_and_duplicates(tmp_path: Path) -> None:
    with GraphLaunch(tmp_path, specs()[:1]) as g:
        g.start()
        with pytest.raises(BringupError, match="nodes not ready after 1 s: talker_a"):
            g.wait_for_logs({"talker_a": "this never appears"}, timeout_s=1.0)
    with pytest.raises(BringupError, match="duplicate node names: talker_a"):
        GraphLaunch(tmp_path, [specs()[0], specs()[0]])


def test_only_nodes_that_read_the_clock_get_sim_time(tmp_path: Path) -> None:
    """The sensor emulators stamp from /sim/odom and read no clock: without use_sim_time they do not
    subscribe to /clock (one reader fewer per tick); the simulator and the pilot nodes keep it."""
    from sail_bringup.engine.world import build_world
    from sail_bringup.graph.specs import SENSOR_NODES, graph_specs
    from sail_bringup.mission import load_mission

    specs = graph_specs(build_world(load_mission("default")), tmp_path, rtf=10.0)
    files = GraphLaunch(tmp_path, specs).write_param_files()
    sim_time = {name: yaml.safe_load(p.read_text())[name]["ros__parameters"]["use_sim_time"]
                for name, p in files.items()}
    assert {n for n, v in sim_time.items() if not v} == set(SENSOR_NODES.values())
    assert sim_time["sim_node"] and sim_time["guidance_node"] and sim_time["heading_controller_node"]


def test_the_timed_nodes_are_marked_realtime_and_the_observers_are_not(tmp_path: Path) -> None:
    """--realtime raises the nodes whose timing is the run (simulator, sensors, pilot, HIL bridge and
    virtual MCU), never the observers (the recorder, the live view), which run at a lower priority instead."""
    from sail_bringup.engine.world import build_world
    from sail_bringup.graph.hil import HilSetup, hil_specs
    from sail_bringup.graph.live import live_spec
    from sail_bringup.graph.specs import PILOT_NODES, SENSOR_NODES, graph_specs, recorder_spec

    world = build_world(load_mission("default"))
    specs = graph_specs(world, tmp_path, rtf=10.0)
    ports = dict.fromkeys(("gps", "wind", "compass"), "/dev/null")
    specs += hil_specs(HilSetup(), ports, ports, tmp_path / "m.yaml", (48.0, -4.0), 1.0, tmp_path)
    specs += [recorder_spec(tmp_path / "bag"), live_spec(8765, world=world)]
    timed = {"sim_node", *SENSOR_NODES.values(), *PILOT_NODES, "serial_bridge_node", "virtual_mcu"}
    assert {s.name for s in specs if s.realtime} == timed
    assert all(s.nice > 0 for s in specs if not s.realtime)
    launch = GraphLaunch(tmp_path, specs)
    assert launch.realtime_report() is None  # not asked for


@pytest.mark.parametrize("overrides, rtf, period_s", [
    ((), 50.0, 0.5),  # GPS, vane, log at 1 Hz, IMU at 2 Hz, rows every 1 s: 0.5 s fits all
    ((), 10.0, 0.1),  # up to 10x the truth stays at 10 Hz (a live view at real time sees smooth poses)
    ((), 200.0, 0.5),  # the sensors' grids bound it, not the real-time factor
    (("sensors.imu.rate_hz=10",), 50.0, 0.1),
    (("sensors.imu.rate_hz=4", "sensors.gps.latency_s=0.25"), 50.0, 0.25),
    (("sensors.imu.rate_hz=3",), 50.0, 0.1),  # 1/3 s is on no longer grid of the 0.05 s step: today's 0.1 s
])
def test_free_running_truth_period_fits_every_readers_grid(overrides: tuple[str, ...], rtf: float,
                                                           period_s: float) -> None:
    from sail_bringup.engine.world import build_world
    from sail_bringup.graph.specs import truth_period_s
    from sail_bringup.mission import load_mission

    world = build_world(load_mission("default", overrides=overrides))
    assert truth_period_s(world, rtf) == pytest.approx(period_s, abs=1e-12)


@pytest.mark.parametrize("overrides, rtf, period_s", [
    ((), 50.0, 0.5),  # compass 0.5 s, rudder and GPS 1 s, wind and log 5 s, course 60 s
    ((), 30.0, 0.25),  # at most 100 ticks a wall second: 0.3 s, and 0.25 s is the longest that fits
    ((), 20.0, 0.1),
    (("pilot.periods.compass_s=0.3",), 50.0, 0.1),  # 0.15 fits 0.3 but not the 1 s rudder task
    (("pilot.periods.compass_s=1.0",), 200.0, 0.5),  # never longer than CLOCK_PERIOD_MAX_S
])
def test_free_running_clock_period_fits_the_pilot_task_grid(overrides: tuple[str, ...], rtf: float,
                                                            period_s: float) -> None:
    from sail_bringup.engine.world import build_world
    from sail_bringup.graph.specs import clock_period_s
    from sail_bringup.mission import load_mission

    world = build_world(load_mission("default", overrides=overrides))
    assert clock_period_s(world, rtf) == pytest.approx(period_s, abs=1e-12)


def test_the_simulator_starts_once_every_expected_reader_has_matched(tmp_path: Path) -> None:
    """sim_node's start_readers: /clock counts every other node on sim time (the recorder too; the sensor
    emulators have none), each truth topic the readers the launcher waits for (the registry's links)."""
    from sail_bringup.graph.run import _expected_links
    from sail_bringup.graph.specs import recorder_spec, with_start_readers
    from sail_sim.nodes.sim_params import start_readers

    specs = graph_specs_default(tmp_path)
    specs.append(recorder_spec(tmp_path / "bag"))
    out = with_start_readers(specs, _expected_links(True, True, []))
    sim = next(s for s in out if s.name == "sim_node")
    readers = start_readers(sim.params["start_readers"], ("clock", "sim/odom", "sim/true_wind", "sim/current",
                                                           "sim/accel", "sim/joint_states", "sim/stopped"))
    # guidance, sail, heading and the recorder read /clock; four emulators and the recorder read the odometry
    assert readers == {"clock": 4, "sim/odom": 5, "sim/true_wind": 2, "sim/current": 2, "sim/accel": 2,
                       "sim/joint_states": 1, "sim/stopped": 1}
    # the pilot nodes wait for their inputs' writers among the node processes (not /clock: counted above)
    inputs = {s.name: s.params.get("start_inputs") for s in out if s.name.endswith(("guidance_node",
                                                                                  "controller_node"))}
    assert inputs["heading_controller_node"] is not None
    assert {"imu/data=1", "pilot/desired_heading=1"} <= set(inputs["heading_controller_node"])
    assert {"gps/fix=1", "gps/vel=1", "wind/apparent=1", "imu/data=1"} <= set(inputs["guidance_node"])
    assert not any(e.startswith("clock=") for entries in inputs.values() for e in entries)
    unchanged = ("sim_node", *inputs)
    assert [s.params for s in out if s.name not in unchanged] == [s.params for s in specs if s.name not in unchanged]


def test_in_lockstep_a_controller_waits_for_every_acknowledgement_writer(tmp_path: Path) -> None:
    """In lock-step the heading and sail controllers read /sim/step_ack from the four emulators and the three
    pilot nodes (the launcher's monitor publishes later and is not counted)."""
    from sail_bringup.graph.run import _expected_links
    from sail_bringup.graph.specs import with_start_readers

    out = with_start_readers(graph_specs_default(tmp_path), _expected_links(False, True, [], lockstep=True))
    for name in ("heading_controller_node", "sail_controller_node"):
        entries = next(s for s in out if s.name == name).params["start_inputs"]
        assert "sim/step_ack=7" in entries and "sim/step=1" in entries, entries


def graph_specs_default(tmp_path: Path) -> list[NodeSpec]:
    from sail_bringup.engine.world import build_world
    from sail_bringup.graph.specs import graph_specs
    from sail_bringup.mission import load_mission

    return graph_specs(build_world(load_mission("default")), tmp_path, rtf=50.0)


def test_lockstep_links_add_no_start_reader_the_simulator_does_not_know(tmp_path: Path) -> None:
    from sail_bringup.graph.run import _expected_links
    from sail_bringup.graph.specs import with_start_readers

    out = with_start_readers(graph_specs_default(tmp_path), _expected_links(False, True, [], lockstep=True))
    entries = next(s for s in out if s.name == "sim_node").params["start_readers"]
    assert entries == ["clock=3", "sim/odom=4", "sim/true_wind=1", "sim/current=1", "sim/accel=1"]


@pytest.mark.parametrize("rtf, phase_s", [(50.0, 0.1), (30.0, 0.1), (10.0, 0.0)])
def test_the_free_running_clock_grid_sits_one_input_delay_past_the_task_grid(rtf: float, phase_s: float) -> None:
    """Ticks at k * period + input delay (0.1 s): a task due on the grid runs at its due time plus the delay;
    at 10x the period is the delay itself, so the grid is the plain one."""
    from sail_bringup.engine.world import build_world
    from sail_bringup.graph.specs import clock_phase_s
    from sail_bringup.mission import load_mission

    world = build_world(load_mission("default"))
    assert clock_phase_s(world, rtf) == pytest.approx(phase_s, abs=1e-12)
