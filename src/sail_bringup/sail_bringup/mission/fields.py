"""Typed field readers for the mission loader: every failure names the file, the dotted field,
the value and what is allowed."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from sail_bringup.mission.errors import MissionError

_MISSING = object()


class Fields:
    """Reads fields of one mapping at dotted path ``path`` of mission file ``source``."""

    def __init__(self, source: str, path: str, data: Any, allowed: tuple[str, ...] | None = None) -> None:
        self.source = source
        self.path = path
        if not isinstance(data, Mapping):
            self.fail(None, data, "a mapping (key: value section)")
        self.data: Mapping[str, Any] = data
        if allowed is not None:
            for key in data:
                if key not in allowed:
                    self.fail(key, data[key], f"an unknown key; allowed keys: {', '.join(allowed)}", verb="is")

    def dotted(self, key: str | int | None) -> str:
        if key is None:
            return self.path or "(top level)"
        if isinstance(key, int):
            return f"{self.path}[{key}]"
        return f"{self.path}.{key}" if self.path else key

    def fail(self, key: str | int | None, value: Any, allowed: str, verb: str = "must be") -> None:
        tail = f"{verb} {allowed}" if verb else allowed
        raise MissionError(f"{self.source}: {self.dotted(key)}: {value!r} {tail}")

    def has(self, key: str) -> bool:
        return key in self.data and self.data[key] is not None

    def sub(self, key: str, allowed: tuple[str, ...] | None = None, default: Any = _MISSING) -> Fields:
        if not self.has(key):
            if default is _MISSING:
                self.fail(key, None, "given (a required section)")
            return Fields(self.source, self.dotted(key), default, allowed)
        return Fields(self.source, self.dotted(key), self.data[key], allowed)

    def number(
        self,
        key: str,
        lo: float = -math.inf,
        hi: float = math.inf,
        unit: str = "",
        default: Any = _MISSING,
        lo_open: bool = False,
        integer: bool = False,
    ) -> Any:
        """A finite number in [lo, hi] (``lo_open``: (lo, hi]); ``default`` when absent (None allowed)."""
        if not self.has(key):
            if default is _MISSING:
                self.fail(key, None, f"given: a number in {self._range(lo, hi, unit, lo_open)}")
            return default
        v = self.data[key]
        kind = "an integer" if integer else "a number"
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
            self.fail(key, v, f"{kind} in {self._range(lo, hi, unit, lo_open)}")
        if not math.isfinite(v) or v < lo or v > hi or (lo_open and v <= lo):
            self.fail(key, v, f"{kind} in {self._range(lo, hi, unit, lo_open)}")
        return int(v) if integer else float(v)

    def string(self, key: str, default: Any = _MISSING, choices: tuple[str, ...] | None = None) -> Any:
        if not self.has(key):
            if default is _MISSING:
                self.fail(key, None, "given (a string)" if choices is None else f"one of: {', '.join(choices)}")
            return default
        v = self.data[key]
        if not isinstance(v, str) or not v:
            self.fail(key, v, "a non-empty string")
        if choices is not None and v not in choices:
            self.fail(key, v, f"one of: {', '.join(choices)}", verb="is unknown; allowed:")
        return v

    @staticmethod
    def _range(lo: float, hi: float, unit: str, lo_open: bool) -> str:
        u = f" {unit}" if unit else ""
        return f"{'(' if lo_open else '['}{lo:g}, {hi:g}]{u}"
