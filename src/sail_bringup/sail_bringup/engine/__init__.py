"""Mission engines: the deterministic in-process engine and the registry ``sailbot run --engine`` uses.

``from sail_bringup.engine import get_engine, RunOptions``; ``get_engine("inprocess")(mission, out_dir,
RunOptions())`` runs a :class:`~sail_bringup.mission.Mission` and writes trajectory.csv, events.csv,
summary.json, track.png and vmg.png to ``out_dir``. No rclpy import.
"""

from sail_bringup.engine.registry import (
    DEFAULT_ENGINE,
    ENGINES,
    RunOptions,
    RunResult,
    engine_names,
    get_engine,
    register_engine,
)

__all__ = ["DEFAULT_ENGINE", "ENGINES", "RunOptions", "RunResult", "engine_names", "get_engine", "register_engine"]
