"""What every sensor emulator shares: validated config fields, YAML-style dicts, and the sampling clock.

Config dataclasses hold SI values (radians, m/s). :func:`config_from_dict` also accepts the
user-facing spellings ``<name>_deg`` for a ``<name>_rad`` field and ``<name>_kn`` for a
``<name>_mps`` field, and rejects unknown keys with the list of allowed ones.
No rclpy import.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any, TypeVar

from sail_msgs_py.frames import KNOT_MPS
from sail_sim.sensors.errors import SensorConfigError

C = TypeVar("C")

EPS_S = 1e-9
"""Slack on the sampling clock, s: a sample due at t is taken when the truth time is >= t - EPS_S."""


def check_range(where: str, name: str, value: float, lo: float, hi: float, unit: str = "") -> None:
    """Raise :class:`SensorConfigError` unless ``lo <= value <= hi`` (and finite)."""
    u = f" {unit}" if unit else ""
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise SensorConfigError(f"{where}.{name}: {value!r} is not a finite number; allowed: [{lo}, {hi}]{u}")
    if not lo <= value <= hi:
        raise SensorConfigError(f"{where}.{name}: {value!r}{u} is outside the allowed range [{lo}, {hi}]{u}")


def check_positive(where: str, name: str, value: float, hi: float, unit: str = "") -> None:
    """Raise :class:`SensorConfigError` unless ``0 < value <= hi``."""
    check_range(where, name, value, 0.0, hi, unit)
    if value <= 0.0:
        u = f" {unit}" if unit else ""
        raise SensorConfigError(f"{where}.{name}: {value!r}{u} must be > 0 (allowed: (0, {hi}]{u})")


def config_from_dict(cls: type[C], data: Mapping[str, Any] | None, where: str) -> C:
    """Build the config dataclass ``cls`` from a mapping, converting ``_deg``/``_kn`` keys to SI.

    ``where`` is the dotted path used in error messages (``mission.yaml: sensors.gps``).
    """
    if data is None:
        return cls()
    if not isinstance(data, Mapping):
        raise SensorConfigError(f"{where}: expected a mapping of sensor settings, got {data!r}")
    fields = {f.name for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        if key in fields:
            kwargs[key] = value
        elif key.endswith("_deg") and key[:-4] + "_rad" in fields:
            kwargs[key[:-4] + "_rad"] = _scaled(where, key, value, math.pi / 180.0)
        elif key.endswith("_kn") and key[:-3] + "_mps" in fields:
            kwargs[key[:-3] + "_mps"] = _scaled(where, key, value, KNOT_MPS)
        else:
            allowed = sorted(fields | {_user_name(f) for f in fields})
            raise SensorConfigError(f"{where}.{key}: unknown setting (value {value!r}); allowed: {', '.join(allowed)}")
    try:
        return cls(**kwargs)
    except SensorConfigError as exc:
        raise SensorConfigError(f"{where}: {exc}") from None
    except TypeError as exc:
        raise SensorConfigError(f"{where}: {exc}") from None


def _scaled(where: str, key: str, value: Any, factor: float) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise SensorConfigError(f"{where}.{key}: {value!r} is not a number")
    return float(value) * factor


def _user_name(field: str) -> str:
    if field.endswith("_rad"):
        return field[:-4] + "_deg"
    if field.endswith("_mps"):
        return field[:-4] + "_kn"
    return field


class SampleClock:
    """When a sensor of rate ``rate_hz`` takes its next sample.

    The k-th sample is due at ``t0 + k / rate_hz`` where t0 is the time of the first truth seen
    (no float drift over long runs). If the caller's steps are coarser than the period, missed
    samples are skipped, not bunched: a call takes at most one sample.
    """

    __slots__ = ("_k", "_period_s", "_t0_s")

    def __init__(self, rate_hz: float) -> None:
        self._period_s = 1.0 / rate_hz
        self._t0_s: float | None = None
        self._k = 0

    @property
    def period_s(self) -> float:
        return self._period_s

    def next_due_s(self) -> float:
        """Time of the next sample, s (-inf before the first call: the first truth is always sampled)."""
        if self._t0_s is None:
            return -math.inf
        return self._t0_s + self._k * self._period_s

    def take(self, t_s: float) -> bool:
        """True (and advance) when a sample is due at ``t_s``."""
        if self._t0_s is None:
            self._t0_s = t_s
            self._k = 1
            return True
        due = self._t0_s + self._k * self._period_s
        if t_s < due - EPS_S:
            return False
        # skip any samples the caller stepped over
        self._k = max(self._k + 1, math.floor((t_s - self._t0_s) / self._period_s + EPS_S) + 1)
        return True
