"""The experiment file (``config/experiments/<name>.yaml``): a base mission, a grid of overrides, seeds.

Format::

    name: compass_period                 # optional, defaults to the file stem
    description: Paper 2 table 2 ...     # optional
    base_mission: default                # preset in config/missions/, or a file path (tried relative to this
                                         # file's folder first, then to the current directory)
    set:                                 # optional: overrides applied to every run (any mission/pilot key)
      duration_s: 1823
    grid:                                # dotted mission key -> list of values; every combination is a setting
      pilot.periods.compass_s: [0.5, 1.0, 2.0, 4.0, 5.0]
    # or, for settings that are not a product:  cases: [{label: apparent, set: {pilot.wind.source: apparent}}]
    seeds: [1, 2, 3]                     # or {first: 1, count: 10}: each setting runs once per seed
    labels:                              # optional column titles of table.md
      pilot.periods.compass_s: compass period (s)

The seed is the mission's ``seed``: it drives the gusts and the sensor noise. The first grid key varies
slowest. Values are any YAML value an override takes (numbers, strings, lists). No rclpy import.
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sail_bringup.sweep.errors import SweepError
from sail_msgs_py.errors import SailMsgsError
from sail_msgs_py.paths import ConfigNotFoundError, read_config_yaml, resolve_config

TOP_KEYS = ("name", "description", "base_mission", "set", "grid", "cases", "seeds", "labels")
MAX_RUNS = 100_000
MAX_SEED = 2**63 - 1


@dataclass(frozen=True)
class Setting:
    """One point of the grid: the values of the grid keys (dotted mission keys), and a short label."""

    index: int
    label: str
    values: Mapping[str, Any]
    """Dotted mission key -> value, in the grid's key order."""

    def overrides(self) -> list[str]:
        """The values as ``key=value`` strings for :func:`sail_bringup.mission.apply_overrides`."""
        return [to_override(k, v) for k, v in self.values.items()]


@dataclass(frozen=True)
class Experiment:
    """A validated experiment file (see the module docstring)."""

    name: str
    source: str
    """The file it came from (or ``<dict>``), for messages."""
    base_mission: str
    """Path of the base mission file."""
    common: Mapping[str, Any]
    """Dotted key -> value applied to every run before the setting's values."""
    keys: tuple[str, ...]
    """The grid keys (the table's setting columns), in order."""
    settings: tuple[Setting, ...]
    seeds: tuple[int, ...]
    labels: Mapping[str, str] = field(default_factory=dict)
    description: str = ""

    @property
    def n_runs(self) -> int:
        return len(self.settings) * len(self.seeds)

    def label_of(self, key: str) -> str:
        """Column title of a grid key (``labels`` entry, else the key itself)."""
        return self.labels.get(key, key)


def to_override(key: str, value: Any) -> str:
    """``key=value`` with the value as JSON (a YAML flow value that parses back to the same thing)."""
    return f"{key}={json.dumps(value, sort_keys=True)}"


def format_value(value: Any) -> str:
    """A grid value as it appears in labels, folder names and tables: ``0.5``, ``layline``, ``[1, 2]``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return value
    return json.dumps(value, sort_keys=True)


def load_experiment(name_or_path: str | Path) -> Experiment:
    """Read and validate an experiment file (preset name in ``config/experiments/`` or a path)."""
    try:
        data, path = read_config_yaml("experiments", name_or_path)
    except SailMsgsError as exc:
        raise SweepError(str(exc)) from None
    return experiment_from_dict(data, str(path), default_name=path.stem, base_dir=path.parent)


def experiment_from_dict(data: Any, source: str = "<dict>", default_name: str = "experiment",
                         base_dir: Path | None = None) -> Experiment:
    """Validate an experiment mapping; ``base_dir`` is where a relative ``base_mission`` path is looked up."""
    if not isinstance(data, Mapping):
        raise SweepError(f"{source}: an experiment file must be a mapping of sections, got {type(data).__name__}")
    for key in data:
        if key not in TOP_KEYS:
            raise SweepError(f"{source}: {key!r} is an unknown key; allowed keys: {', '.join(TOP_KEYS)}")
    name = _string(data, "name", source, default_name)
    base = _base_mission(data.get("base_mission"), source, base_dir)
    common = _key_map(data.get("set"), source, "set", allow_empty=True)
    if ("grid" in data) == ("cases" in data):
        raise SweepError(f"{source}: give exactly one of 'grid' (key -> list of values) or 'cases' "
                         f"(list of {{label, set}}); got {'both' if 'grid' in data else 'neither'}")
    keys, settings = _grid(data["grid"], source) if "grid" in data else _cases(data["cases"], source)
    seeds = _seeds(data.get("seeds"), source)
    if len(settings) * len(seeds) > MAX_RUNS:
        raise SweepError(f"{source}: {len(settings)} settings x {len(seeds)} seeds = "
                         f"{len(settings) * len(seeds)} runs; at most {MAX_RUNS} are allowed")
    labels_raw = data.get("labels") or {}
    if not isinstance(labels_raw, Mapping) or not all(isinstance(v, str) for v in labels_raw.values()):
        raise SweepError(f"{source}: labels: {labels_raw!r} must be a mapping of grid key -> column title")
    for k in labels_raw:
        if k not in keys:
            raise SweepError(f"{source}: labels: {k!r} is not a grid key; grid keys: {', '.join(keys)}")
    return Experiment(name=name, source=source, base_mission=base, common=common, keys=keys,
                      settings=settings, seeds=seeds, labels=dict(labels_raw),
                      description=str(data.get("description") or ""))


def _string(data: Mapping[str, Any], key: str, source: str, default: str) -> str:
    v = data.get(key, default)
    if not isinstance(v, str) or not v.strip():
        raise SweepError(f"{source}: {key}: {v!r} must be a non-empty string")
    return v


def _base_mission(raw: Any, source: str, base_dir: Path | None) -> str:
    if raw is None:
        raise SweepError(f"{source}: base_mission: missing; give a preset name in config/missions/ "
                         "(e.g. default) or a mission file path")
    if not isinstance(raw, str) or not raw.strip():
        raise SweepError(f"{source}: base_mission: {raw!r} must be a preset name or a file path")
    p = Path(raw).expanduser()
    if base_dir is not None and not p.is_absolute() and (p.suffix or len(p.parts) > 1) and (base_dir / p).is_file():
        return str(base_dir / p)
    try:
        return str(resolve_config("missions", p))
    except ConfigNotFoundError as exc:
        raise SweepError(f"{source}: base_mission: {exc}") from None


def _key_map(raw: Any, source: str, where: str, allow_empty: bool) -> dict[str, Any]:
    if raw is None:
        raw = {}
    if not isinstance(raw, Mapping):
        raise SweepError(f"{source}: {where}: {raw!r} must be a mapping of dotted mission key -> value")
    for k in raw:
        if not isinstance(k, str) or not k or any(not p for p in k.split(".")):
            raise SweepError(f"{source}: {where}: {k!r} is not a dotted mission key (e.g. pilot.periods.compass_s)")
    if not raw and not allow_empty:
        raise SweepError(f"{source}: {where}: is empty; give at least one dotted mission key")
    return dict(raw)


def _grid(raw: Any, source: str) -> tuple[tuple[str, ...], tuple[Setting, ...]]:
    grid = _key_map(raw, source, "grid", allow_empty=False)
    for k, vals in grid.items():
        if not isinstance(vals, list) or not vals:
            raise SweepError(f"{source}: grid.{k}: {vals!r} must be a non-empty list of values")
        seen = [to_override(k, v) for v in vals]
        if len(set(seen)) != len(seen):
            raise SweepError(f"{source}: grid.{k}: {vals!r} lists a value twice; each value must be distinct")
        for v in vals:
            if isinstance(v, float) and not math.isfinite(v):
                raise SweepError(f"{source}: grid.{k}: {v!r} must be a finite number")
    keys = tuple(grid)
    settings = []
    for i, combo in enumerate(itertools.product(*(grid[k] for k in keys))):
        values = dict(zip(keys, combo, strict=True))
        label = ", ".join(f"{k.rsplit('.', 1)[-1]}={format_value(v)}" for k, v in values.items())
        settings.append(Setting(i, label, values))
    return keys, tuple(settings)


def _cases(raw: Any, source: str) -> tuple[tuple[str, ...], tuple[Setting, ...]]:
    if not isinstance(raw, list) or not raw:
        raise SweepError(f"{source}: cases: {raw!r} must be a non-empty list of {{label: ..., set: {{key: value}}}}")
    settings, keys, labels = [], [], set()
    for i, case in enumerate(raw):
        where = f"cases[{i}]"
        if not isinstance(case, Mapping) or set(case) - {"label", "set"} or "label" not in case:
            raise SweepError(f"{source}: {where}: {case!r} must be a mapping with 'label' and 'set' only")
        label = case["label"]
        if not isinstance(label, str) or not label.strip() or label in labels:
            raise SweepError(f"{source}: {where}.label: {label!r} must be a non-empty string unique among the cases")
        labels.add(label)
        values = _key_map(case.get("set"), source, f"{where}.set", allow_empty=True)
        keys += [k for k in values if k not in keys]
        settings.append(Setting(i, label, values))
    return ("case", *keys), tuple(settings)


def _seeds(raw: Any, source: str) -> tuple[int, ...]:
    def bad(why: str) -> SweepError:
        return SweepError(f"{source}: seeds: {raw!r} {why}")

    if raw is None:
        raise bad("is missing: give a list of integers, e.g. [1, 2, 3], or {first: 1, count: 10}")
    if isinstance(raw, Mapping):
        if set(raw) - {"first", "count"} or "count" not in raw:
            raise bad("must be {first: N, count: M} (first defaults to 1)")
        first, count = raw.get("first", 1), raw["count"]
        if not _is_int(first) or not _is_int(count) or count < 1 or first < 0 or first + count - 1 > MAX_SEED:
            raise bad(f"must have integers first >= 0 and count >= 1 (seeds in [0, {MAX_SEED}])")
        return tuple(range(first, first + count))
    if not isinstance(raw, list) or not raw:
        raise bad("must be a non-empty list of integers or {first: N, count: M}")
    for s in raw:
        if not _is_int(s) or not 0 <= s <= MAX_SEED:
            raise bad(f"has {s!r}: every seed must be an integer in [0, {MAX_SEED}]")
    if len(set(raw)) != len(raw):
        raise bad("lists a seed twice; each seed must be distinct")
    return tuple(raw)


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def parse_seeds(text: str, where: str = "--seeds") -> tuple[int, ...]:
    """Seeds from the command line: ``1,2,5`` or ``1-10`` (inclusive) or a mix, e.g. ``1-3,7``."""
    out: list[int] = []
    for part in filter(None, (p.strip() for p in text.split(","))):
        lo, sep, hi = part.partition("-")
        try:
            a = int(lo)
            b = int(hi) if sep else a
        except ValueError:
            raise SweepError(f"{where} {text!r}: {part!r} is not an integer or a range like 1-10") from None
        if a < 0 or b < a:
            raise SweepError(f"{where} {text!r}: {part!r} must be seeds >= 0, ranges low-high")
        out += range(a, b + 1)
    if not out or len(set(out)) != len(out):
        raise SweepError(f"{where} {text!r}: must list at least one seed, each once")
    return tuple(out)


def with_seeds(exp: Experiment, seeds: Sequence[int]) -> Experiment:
    """The same experiment with other seeds (``sailbot sweep --seeds``)."""
    from dataclasses import replace

    return replace(exp, seeds=tuple(seeds))
