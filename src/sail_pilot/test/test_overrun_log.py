"""Watchdog overruns in the pilot nodes' logs: one warning line, then a count, per report interval."""

from __future__ import annotations

from sail_pilot.events import WatchdogOverrun
from sail_pilot.nodes.host import OverrunLog


class Logger:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def warning(self, text: str) -> None:
        self.lines.append(text)


class NodeStandIn:
    """What OverrunLog uses of a node: its logger."""

    def __init__(self) -> None:
        self.logger = Logger()

    def get_logger(self) -> Logger:
        return self.logger


def overrun(t_s: float, late_s: float = 0.7, missed: int = 1) -> WatchdogOverrun:
    return WatchdogOverrun(t_s, "compass", "late", late_s, 0.0, 0.5, missed)


def test_the_first_overrun_is_logged_in_full() -> None:
    node = NodeStandIn()
    OverrunLog(node)([overrun(12.4, 1.9, 3)])  # type: ignore[arg-type]
    assert node.logger.lines == ["watchdog: task compass ran 1.90 s late at t = 12.40 s (3 period(s) missed, late)"]


def test_a_burst_is_one_line_and_the_next_report_counts_the_rest() -> None:
    node = NodeStandIn()
    log = OverrunLog(node, every_s=0.2)  # type: ignore[arg-type]
    log([overrun(1.0), overrun(1.5), overrun(2.0)])
    assert len(node.logger.lines) == 1
    import time

    time.sleep(0.25)
    log([overrun(9.0)])
    assert len(node.logger.lines) == 2
    assert node.logger.lines[1].endswith("(2 more since the last report)")
    assert "at t = 9.00 s" in node.logger.lines[1]
