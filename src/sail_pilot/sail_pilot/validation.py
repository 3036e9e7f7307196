"""Validation of the pilot's config dataclasses, with errors that name the field, value and range.

A config dataclass derives from :class:`Validated` and describes each numeric
field with :func:`param`: its allowed range and unit. ``__post_init__`` then
checks every field, so a bad value fails at construction with a message like::

    HeadingControllerConfig.kp = -1.0 is outside [0, 50] (rudder rad per heading rad)

:func:`from_mapping` builds a dataclass from a plain dict (a parsed YAML
section). Unknown keys are refused with the list of allowed ones, and a key
``x_deg`` is accepted for a field ``x_rad`` (converted to radians): degrees
only exist at this user-facing edge; likewise ``x_kn`` (knots) for ``x_mps``.
Nested sections are built recursively.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import MISSING, Field, dataclass, field, fields
from typing import Any, TypeVar

from sail_msgs_py.frames import knots_to_mps
from sail_pilot.errors import PilotConfigError

T = TypeVar("T")


def param(
    default: Any = MISSING,
    *,
    lo: float = -math.inf,
    hi: float = math.inf,
    unit: str = "",
    optional: bool = False,
    integer: bool = False,
    lo_open: bool = False,
    doc: str = "",
) -> Any:
    """A numeric dataclass field with an allowed range ``[lo, hi]`` (open ends with ``lo_open``).

    ``optional=True`` also allows None (meaning "take it from elsewhere", e.g. the polar).
    """
    meta = {"lo": lo, "hi": hi, "unit": unit, "optional": optional, "integer": integer, "lo_open": lo_open,
            "doc": doc}
    return field(default=default, metadata=meta)


def choice(default: str, choices: tuple[str, ...], doc: str = "") -> Any:
    """A string dataclass field restricted to ``choices``."""
    return field(default=default, metadata={"choices": choices, "doc": doc})


def flag(default: bool, doc: str = "") -> Any:
    """A boolean dataclass field (a real bool, not 0/1 or "yes")."""
    return field(default=default, metadata={"bool": True, "doc": doc})


def _fmt_range(meta: Mapping[str, Any]) -> str:
    lo, hi = meta["lo"], meta["hi"]
    left = "]" if meta.get("lo_open") else "["
    unit = f" {meta['unit']}" if meta["unit"] else ""
    return f"{left}{lo:g}, {hi:g}]{unit}"


def check_field(owner: str, f: Field, value: Any) -> Any:
    """Check one value against a field's metadata; return it normalised (float, int) or raise."""
    meta = f.metadata
    where = f"{owner}.{f.name}"
    if "choices" in meta:
        if value not in meta["choices"]:
            raise PilotConfigError(f"{where} = {value!r} is not allowed; allowed: {', '.join(meta['choices'])}")
        return value
    if meta.get("bool"):
        if not isinstance(value, bool):
            raise PilotConfigError(f"{where} = {value!r} must be true or false")
        return value
    if "lo" not in meta:
        return value
    if value is None:
        if meta["optional"]:
            return None
        raise PilotConfigError(f"{where} is required: a number in {_fmt_range(meta)}")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise PilotConfigError(f"{where} = {value!r} must be a number in {_fmt_range(meta)}")
    v = float(value)
    deg = f" ({math.degrees(v):.4g} deg)" if f.name.endswith("_rad") and math.isfinite(v) else ""
    bad_lo = v <= meta["lo"] if meta["lo_open"] else v < meta["lo"]
    if math.isnan(v) or bad_lo or v > meta["hi"]:
        raise PilotConfigError(f"{where} = {value!r}{deg} is outside {_fmt_range(meta)}")
    if meta["integer"]:
        if v != int(v):
            raise PilotConfigError(f"{where} = {value!r} must be a whole number in {_fmt_range(meta)}")
        return int(v)
    return v


@dataclass(frozen=True)
class Validated:
    """Base of the config dataclasses: every field is checked against its metadata at construction."""

    def __post_init__(self) -> None:
        owner = type(self).__name__
        for f in fields(self):
            value = getattr(self, f.name)
            if "nested" in f.metadata:
                if not isinstance(value, f.metadata["nested"]):
                    raise PilotConfigError(
                        f"{owner}.{f.name} must be a {f.metadata['nested'].__name__}, got {type(value).__name__}"
                    )
                continue
            object.__setattr__(self, f.name, check_field(owner, f, value))
        self.check()

    def check(self) -> None:
        """Cross-field checks; subclasses override (raise :class:`PilotConfigError`)."""

    def to_dict(self) -> dict[str, Any]:
        """A plain dict (nested sections as dicts), the inverse of :func:`from_mapping`."""
        out: dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            out[f.name] = v.to_dict() if isinstance(v, Validated) else v
        return out


def from_mapping(cls: type[T], data: Mapping[str, Any] | T | None, where: str = "") -> T:
    """Build the dataclass ``cls`` from a mapping (or return an instance unchanged).

    ``where`` prefixes error messages (e.g. ``"missions/default.yaml: pilot.heading"``).
    Keys ``name_deg`` become fields ``name_rad``, ``name_kn`` fields ``name_mps``. Unknown keys are refused.
    """
    if data is None:
        data = {}
    if isinstance(data, cls):
        return data
    prefix = f"{where}: " if where else ""
    if not isinstance(data, Mapping):
        raise PilotConfigError(f"{prefix}{cls.__name__} must be a mapping, got {type(data).__name__} {data!r}")
    known = {f.name: f for f in fields(cls)}  # type: ignore[arg-type]
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        name = key
        for suffix, si, convert in _EDGE_UNITS:
            if key not in known and isinstance(key, str) and key.endswith(suffix) \
                    and key[: -len(suffix)] + si in known:
                name = key[: -len(suffix)] + si
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    value = convert(value)
        if name not in known:
            allowed = ", ".join(_user_names(known.values()))
            raise PilotConfigError(f"{prefix}{cls.__name__}: unknown key {key!r}; allowed: {allowed}")
        if name in kwargs:
            raise PilotConfigError(f"{prefix}{cls.__name__}: {key!r} given twice (in two units)")
        f = known[name]
        if "nested" in f.metadata:
            value = from_mapping(f.metadata["nested"], value, f"{where}.{name}" if where else name)
        kwargs[name] = value
    try:
        return cls(**kwargs)
    except PilotConfigError as e:
        raise type(e)(f"{prefix}{e}") from None


_EDGE_UNITS = (("_deg", "_rad", math.radians), ("_kn", "_mps", knots_to_mps))


def _user_names(fs: Any) -> list[str]:
    out = []
    for f in fs:
        alt = [f.name[: -len(si)] + suffix for suffix, si, _ in _EDGE_UNITS if f.name.endswith(si)]
        out.append(f"{f.name} (or {alt[0]})" if alt else f.name)
    return out
