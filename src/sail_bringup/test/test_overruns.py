"""Missed periods read back from the nodes' stop reports, as the nodes themselves write them."""

from __future__ import annotations

from pathlib import Path

from sail_bringup.graph.overruns import node_overruns, overrun_warning
from sail_pilot.nodes.host import task_report
from sail_pilot.scheduler import TaskScheduler
from sail_sim.nodes.sim_node import stop_report


def late_scheduler(late_periods: int) -> TaskScheduler:
    """A scheduler whose 0.5 s compass task first runs ``late_periods`` periods after it was due."""
    s = TaskScheduler(0.0)
    s.add("compass", 0.5, lambda t: None)
    s.add("gps", 1.0, lambda t: None)
    s.run_due(0.0)
    s.run_due(0.5 * (1 + late_periods))
    return s


def test_the_counts_of_the_nodes_own_reports(tmp_path: Path) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    late = late_scheduler(3)
    assert sum(t.overruns for t in late.tasks) > 0
    (logs / "guidance_node.log").write_text(
        "[INFO] [1.0] [guidance_node]: node ready\n"
        f"guidance_node: {task_report(late)}\n")
    (logs / "heading_controller_node.log").write_text(f"heading_controller_node: {task_report(late_scheduler(0))}\n")
    (logs / "sim_node.log").write_text(stop_report(12000, 600.0, 2, 50.0, 0.012) + "\n")
    (logs / "gps_node.log").write_text("[INFO] [1.0] [gps_node]: node ready\n")  # no report: absent
    got = node_overruns(logs)
    assert got == {"guidance_node": sum(t.overruns for t in late.tasks), "heading_controller_node": 0,
                   "sim_node": 2}
    warning = overrun_warning(got, 50.0)
    assert warning is not None and "--rtf 50" in warning
    assert "guidance_node" in warning and "sim_node 2" in warning and "heading_controller_node" not in warning
    assert "--realtime, a lower --rtf" in warning
    already = overrun_warning(got, 50.0, realtime=True)  # the nodes already ran at real-time priority
    assert already is not None and "--realtime" not in already and "a lower --rtf, or --lockstep" in already


def test_no_warning_when_every_count_is_zero(tmp_path: Path) -> None:
    assert overrun_warning({"guidance_node": 0, "sim_node": 0}, 20.0) is None
    assert overrun_warning({}, None) is None
    assert node_overruns(tmp_path) == {}
