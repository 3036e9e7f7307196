"""ROS parameters declared from specs: every parameter has a description, a unit and a range.

A node lists its parameters as :class:`ParamSpec` values; :func:`declare_params`
declares them on the node (with rclpy descriptors carrying the description and
the range, so ``ros2 param describe`` shows them), validates the values that
came from ``--ros-args --params-file`` or ``-p``, and raises
:class:`ParameterError` naming the node, the parameter, the value and what is
allowed. A parameter in the params file that the node does not declare (a typo)
is an error too.

:func:`validate` and :func:`params_yaml` are pure (no rclpy): the launcher uses
them to check and write per-node parameter files before it starts anything.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import yaml

from sail_msgs_py.errors import SailMsgsError
from sail_msgs_py.validation import Spec, ValidationError, join_path, spec_of

Value = bool | int | float | str | list[float] | list[int] | list[str]
BUILTIN_PARAMS = frozenset({"use_sim_time", "start_type_description_service"})


class ParameterError(SailMsgsError, ValidationError):
    """A ROS parameter has a value outside what its spec allows, or is unknown.

    The message is ``node: parameter: value: what is allowed`` (:mod:`sail_msgs_py.validation`).
    """


@dataclass(frozen=True)
class ParamSpec:
    """One ROS parameter: name, default, description, unit and allowed values.

    ``min``/``max`` bound numbers (and every element of numeric lists); ``choices``
    lists the allowed strings. ``unit`` is appended to the description.
    """

    name: str
    default: Value
    description: str
    unit: str = ""
    min: float | None = None
    max: float | None = None
    choices: tuple[str, ...] | None = None
    read_only: bool = False
    optional: bool = False
    """A number that may be "not set": NaN (``.nan`` in YAML) stands for None."""
    element: str = "double"
    """Element type of a list parameter whose default is empty: ``double``, ``integer`` or ``string``."""
    min_open: bool = False
    """``min`` itself is not allowed (the range is ``(min, max]``)."""

    @property
    def allowed(self) -> str:
        """Human-readable allowed values, e.g. ``[0.0, 100.0] Hz``."""
        if self.choices is not None:
            return "one of: " + ", ".join(self.choices)
        if isinstance(self.default, bool):
            return "true or false"
        if isinstance(self.default, str):
            return "a string"
        if isinstance(self.default, list) and self.min is None and self.max is None:
            return "a list"
        def num(x: float | None, inf: str) -> str:
            if x is None:
                return inf
            return str(int(x)) if isinstance(self.default, int) else f"{x:g}"

        lo, hi = num(self.min, "-inf"), num(self.max, "inf")
        kind = type(self.default).__name__ if not isinstance(self.default, list) else "list of numbers each"
        unset = " or .nan (not set)" if self.optional else ""
        left = "(" if self.min_open else "["
        return f"{kind} in {left}{lo}, {hi}]" + (f" {self.unit}" if self.unit else "") + unset

    @property
    def full_description(self) -> str:
        return f"{self.description} ({self.unit})" if self.unit else self.description


def _coerce(spec: ParamSpec, value: Any, where: str) -> Value:
    def bad(why: str) -> ParameterError:
        return ParameterError(source=where, path=spec.name, value=value, allowed=spec.allowed)

    d = spec.default
    if isinstance(d, bool):
        if not isinstance(value, bool):
            raise bad("is not a boolean")
        return value
    if isinstance(d, int | float) and not isinstance(d, bool):
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise bad("is not a number")
        if isinstance(d, int) and not isinstance(value, int):
            raise bad("is not an integer")
        v: float | int = float(value) if isinstance(d, float) else int(value)
        if isinstance(v, float) and math.isnan(v):
            if spec.optional:
                return v
            raise bad("is not a number (NaN)")
        low = spec.min is not None and (v <= spec.min if spec.min_open else v < spec.min)
        if low or (spec.max is not None and v > spec.max):
            raise bad("is out of range")
        return v
    if isinstance(d, str):
        if not isinstance(value, str):
            raise bad("is not a string")
        if spec.choices is not None and value not in spec.choices:
            raise bad("is not allowed")
        return value
    if isinstance(d, list):
        if not isinstance(value, list | tuple):
            raise bad("is not a list")
        out = list(value)
        for x in out:
            numeric = isinstance(x, int | float) and not isinstance(x, bool)
            if numeric and ((spec.min is not None and x < spec.min) or (spec.max is not None and x > spec.max)):
                raise bad(f"has an element {x!r} out of range")
        return out
    raise bad("has a spec default of an unsupported type")


def validate(specs: Sequence[ParamSpec], values: Mapping[str, Any], where: str = "node") -> dict[str, Value]:
    """Check ``values`` against ``specs``; return every parameter (defaults filled in).

    Raises :class:`ParameterError` for an unknown name or a value that is not allowed.
    """
    by_name = {s.name: s for s in specs}
    unknown = sorted(set(values) - set(by_name) - BUILTIN_PARAMS)
    if unknown:
        raise ParameterError(source=where, path=unknown[0], value=values[unknown[0]],
                             allowed=f"an unknown parameter; known: {', '.join(sorted(by_name))}")
    out: dict[str, Value] = {}
    for s in specs:
        out[s.name] = _coerce(s, values[s.name], where) if s.name in values else s.default
    return out


def declare_params(node: Any, specs: Sequence[ParamSpec]) -> dict[str, Value]:
    """Declare ``specs`` on an rclpy node, validate their values, and return them by name."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.exceptions import ParameterException

    where = node.get_fully_qualified_name()
    overrides = getattr(node, "_parameter_overrides", {}) or {}
    known = {s.name for s in specs}
    unknown = sorted(k for k in overrides if k not in known and k not in BUILTIN_PARAMS and "." not in k)
    if unknown:
        raise ParameterError(source=where, path=unknown[0], value=overrides[unknown[0]].value,
                             allowed=f"an unknown parameter; known: {', '.join(sorted(known))}")
    raw: dict[str, Any] = {}
    for s in specs:
        bounded = s.min is not None or s.max is not None
        desc = ParameterDescriptor(
            description=s.full_description, read_only=s.read_only,
            additional_constraints=f"allowed: {s.allowed}",
            dynamic_typing=isinstance(s.default, float),  # accept `10` for a float parameter
        )
        if isinstance(s.default, float) and bounded and not s.optional:  # rclpy's range check refuses NaN
            lo = -1e308 if s.min is None else float(s.min)
            desc.floating_point_range = [FloatingPointRange(
                from_value=math.nextafter(lo, math.inf) if s.min_open else lo,
                to_value=1e308 if s.max is None else float(s.max), step=0.0)]
        elif isinstance(s.default, int) and not isinstance(s.default, bool) and bounded:
            desc.integer_range = [IntegerRange(
                from_value=-(2**63) if s.min is None else int(s.min),
                to_value=2**63 - 1 if s.max is None else int(s.max), step=1)]
        try:
            if isinstance(s.default, list) and not s.default:
                from rclpy.parameter import Parameter

                kind = {"double": Parameter.Type.DOUBLE_ARRAY, "integer": Parameter.Type.INTEGER_ARRAY,
                        "string": Parameter.Type.STRING_ARRAY}[s.element]
                value = node.declare_parameter(s.name, kind, desc).value
                raw[s.name] = [] if value is None else list(value)
            else:
                raw[s.name] = node.declare_parameter(s.name, s.default, desc).value
        except ParameterException as exc:
            given = overrides[s.name].value if s.name in overrides else s.default
            _coerce(s, given, where)  # raises the precise message (type, NaN, range, choice) when it applies
            raise ParameterError(source=where, path=s.name, value=given,
                                 allowed=f"{s.allowed} (rclpy: {type(exc).__name__})") from exc
    return validate(specs, raw, where)


def spec_param(name: str, spec: Spec, default: Any, description: str = "") -> ParamSpec:
    """The ROS parameter ``name`` for a field declared with ``spec`` (:mod:`sail_msgs_py.validation`).

    Optional numbers are NaN when not set; vectors become lists with the range on every element.
    """
    doc = description or spec.doc or name.rsplit(".", 1)[-1].replace("_", " ")
    if spec.kind == "choice":
        return ParamSpec(name, default, doc, choices=spec.choices)
    if spec.kind == "flag":
        return ParamSpec(name, bool(default), doc)
    if spec.kind == "text":
        return ParamSpec(name, str(default), doc)
    lo: float | None = spec.lo
    hi: float | None = spec.hi
    if spec.integer:  # an integer range cannot be infinite
        lo, hi = (None if x is not None and math.isinf(x) else x for x in (lo, hi))
    if spec.kind == "vector":
        return ParamSpec(name, [float(x) for x in default], doc, spec.unit, lo, hi)
    if spec.kind != "number":
        raise ParameterError(path=name, value=spec.kind, allowed="a number, choice, flag, text or vector field")
    if default is None:
        default = math.nan
    value: int | float = int(default) if spec.integer else float(default)
    return ParamSpec(name, value, doc, spec.unit, lo, hi, optional=spec.optional, min_open=spec.lo_open)


def specs_from(cls: type, prefix: str = "", skip: Iterable[str] = ()) -> list[ParamSpec]:
    """One :class:`ParamSpec` per declared field of a :class:`~sail_msgs_py.validation.Validated` dataclass.

    Nested sections become dotted names (``heading.kp``). Fields declared ``free`` and names in
    ``skip`` are left out (the owner declares those by hand).
    """
    out: list[ParamSpec] = []
    skipped = set(skip)
    for f in dataclasses.fields(cls):
        spec = spec_of(f)
        if spec is None or spec.kind == "free" or f.name in skipped:
            continue
        name = join_path(prefix.rstrip("."), f.name) if prefix else f.name
        if spec.kind == "nested":
            out += specs_from(spec.cls, name + ".", skip)
            continue
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[operator]
        out.append(spec_param(name, spec, default))
    return out


def params_yaml(node_name: str, values: Mapping[str, Any], header: Iterable[str] = ()) -> str:
    """A ROS 2 parameter file (``<node>: ros__parameters: ...``) with optional comment lines."""
    lines = [f"# {h}" for h in header]
    # rcl's parameter-file parser cannot type an empty list: leave those out (the node's default applies)
    kept = {k: v for k, v in values.items() if not (isinstance(v, list | tuple) and len(v) == 0)}
    body = yaml.safe_dump({node_name: {"ros__parameters": kept}}, sort_keys=False)
    return "\n".join([*lines, body]) if lines else body


def specs_yaml(node_name: str, specs: Sequence[ParamSpec]) -> str:
    """The default parameter file of a node, each parameter preceded by its description and range."""
    out = [f"{node_name}:", "  ros__parameters:"]
    for s in specs:
        out.append(f"    # {s.full_description}; allowed: {s.allowed}")
        line = yaml.safe_dump({s.name: s.default}, default_flow_style=True).strip().strip("{}")
        # an empty list cannot be typed by rcl's parser: show it commented out
        out.append(("    # " if isinstance(s.default, list) and not s.default else "    ") + line)
    return "\n".join(out) + "\n"


TOPIC_COUNT_MAX = 1000
"""Largest count of a ``'topic=count'`` entry (``start_readers``, ``start_inputs``)."""


def topic_counts(param: str, entries: Sequence[str], known: Sequence[str]) -> dict[str, int]:
    """Parse a list parameter of ``'topic=count'`` entries (relative names, as in ``known``) into
    ``{topic: count}``; empty entries are skipped. A malformed entry, an unknown topic or a count outside
    [0, :data:`TOPIC_COUNT_MAX`] raises :class:`ParameterError` naming the parameter, the entry and what is
    allowed."""
    out: dict[str, int] = {}
    allowed = f"allowed: 'topic=count' with topic one of {', '.join(known)} and count in [0, {TOPIC_COUNT_MAX}]"
    for raw in entries:
        entry = str(raw).strip()
        if not entry:
            continue
        topic, sep, count = entry.partition("=")
        topic = topic.strip().lstrip("/")
        if not sep or topic not in known:
            raise ParameterError(f"parameter {param!r}: entry {entry!r} is not valid; {allowed}")
        try:
            n = int(count)
        except ValueError:
            n = -1
        if not 0 <= n <= TOPIC_COUNT_MAX:
            raise ParameterError(f"parameter {param!r}: entry {entry!r} has count {count.strip()!r}; {allowed}")
        out[topic] = n
    return out
