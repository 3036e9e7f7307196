"""Expand an experiment into runs and validate every run's mission before any run starts.

A run is one setting of the grid with one seed. Its mission is the base mission with the experiment's
``set`` overrides, then the setting's values, then ``seed``, checked by
:func:`sail_bringup.mission.apply_overrides` (unknown keys) and
:func:`sail_bringup.mission.mission_from_dict` (values, boat, environment and pilot sections).
No rclpy import.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sail_bringup.mission import MissionError, apply_overrides, mission_from_dict, read_mission_dict
from sail_bringup.mission.model import Mission
from sail_bringup.sweep.errors import SweepError
from sail_bringup.sweep.experiment import Experiment, Setting, to_override


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: its id (also its folder under ``runs/``), setting, seed and mission mapping."""

    run_id: str
    setting: Setting
    seed: int
    mission: dict[str, Any]
    """The mission mapping after every override and the seed (what the engine runs, and mission.yaml)."""
    source: str
    """The base mission file, for messages."""


def run_id(setting_index: int, seed_index: int, n_settings: int, n_seeds: int) -> str:
    """``s02-r07``: zero-padded so that sorting the ids sorts by setting, then by seed order."""
    ws, wr = max(2, len(str(n_settings - 1))), max(2, len(str(n_seeds - 1)))
    return f"s{setting_index:0{ws}d}-r{seed_index:0{wr}d}"


def expand(exp: Experiment, extra_overrides: Sequence[str] = ()) -> list[RunSpec]:
    """Every run of ``exp`` (settings in grid order, seeds in the file's order), missions overridden.

    ``extra_overrides`` (``key=value``, e.g. from ``sailbot sweep --set``) apply after the experiment's
    ``set`` and before the grid. Raises :class:`SweepError` naming the run for an unknown key.
    """
    if not exp.settings or not exp.seeds:
        raise SweepError(f"{exp.source}: the grid expands to no run ({len(exp.settings)} settings, "
                         f"{len(exp.seeds)} seeds); give at least one value per grid key and one seed")
    try:
        base, source = read_mission_dict(exp.base_mission)
    except MissionError as exc:
        raise SweepError(f"{exp.source}: base_mission: {exc}") from None
    base.setdefault("name", Path(source).stem)
    common = [to_override(k, v) for k, v in exp.common.items()] + list(extra_overrides)
    try:
        base = apply_overrides(base, common, source=source)
    except MissionError as exc:
        raise SweepError(f"{exp.source}: set: {exc}") from None
    runs = []
    for setting in exp.settings:
        try:
            mission = apply_overrides(base, setting.overrides(), source=source)
        except MissionError as exc:
            raise SweepError(f"{exp.source}: grid setting {setting.index} ({setting.label}): {exc}") from None
        for j, seed in enumerate(exp.seeds):
            m = copy.deepcopy(mission)
            m["seed"] = seed
            rid = run_id(setting.index, j, len(exp.settings), len(exp.seeds))
            runs.append(RunSpec(rid, setting, seed, m, source))
    return runs


def validate(runs: Sequence[RunSpec], check_external: bool = True) -> list[Mission]:
    """Validate every run's mission; the first invalid one raises :class:`SweepError` naming the run.

    ``check_external`` also runs the boat, environment and pilot validators (as ``sailbot run`` does).
    """
    out = []
    for r in runs:
        try:
            out.append(mission_from_dict(r.mission, r.source, check_external=check_external))
        except MissionError as exc:
            raise SweepError(f"run {r.run_id} ({r.setting.label}, seed {r.seed}): {exc}") from None
    return out
