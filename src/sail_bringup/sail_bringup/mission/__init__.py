"""Missions: the scenario file format (DESIGN section 6), its loader/validator and ``--set`` overrides.

No rclpy import. ``load_mission("default")`` reads ``config/missions/default.yaml``;
``apply_overrides(dict, ["pilot.periods.compass_s=2.0"])`` edits a mission mapping.
"""

from sail_bringup.mission.errors import MissionError
from sail_bringup.mission.loader import known_strategies, load_mission, mission_from_dict, read_mission_dict
from sail_bringup.mission.model import SUCCESS_RULES, Mission, Outcome, StartPose, SuccessRule, Waypoint
from sail_bringup.mission.overrides import apply_overrides, known_keys

__all__ = [
    "SUCCESS_RULES",
    "Mission",
    "MissionError",
    "Outcome",
    "StartPose",
    "SuccessRule",
    "Waypoint",
    "apply_overrides",
    "known_keys",
    "known_strategies",
    "load_mission",
    "mission_from_dict",
    "read_mission_dict",
]
