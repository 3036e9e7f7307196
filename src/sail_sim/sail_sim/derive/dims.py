"""The DIMS file of ``sailbot boat derive``: a flat YAML mapping in SI units with the ORC certificate's names.

Required (DESIGN section 6): ``name``; ``loa``, ``beam``, ``draft`` (m);
``displacement``, ``crew`` (kg, the crew weight on the rail); ``main``, ``genoa``,
``spinnaker`` (symmetric), ``spinnaker_asym`` (m^2, 0 = the boat has none).
``wetted_surface`` (m^2) may be 0 or absent: then it is estimated.

Optional refinements (:data:`OPTIONAL_KEYS`), each replacing one rule of
:mod:`sail_sim.derive.rules`: ``lwl`` and ``bwl`` (m, waterline length and beam),
``canoe_draft`` (m), ``cp`` (prismatic coefficient), ``lcb`` (centre of buoyancy,
fraction of LWL from the bow), ``keel_area``, ``rudder_area`` (m^2, lateral
planform), ``rig_span`` (m, effective span of the rig), ``gm`` (m, metacentric
height), ``hoist_time`` (s, spinnaker hoist or drop), ``reef_min`` (the deepest reef, fraction
of full hoist; 1 = the boat never reefs), ``reef_time`` (s, from full hoist to ``reef_min``),
``description`` (text).

Every error names the file, the dotted field, its value and what is allowed
(``file: dotted.path: value: what is allowed``), and is a
:class:`~sail_msgs_py.errors.SailbotError` (exit code 2 at the CLI).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from sail_msgs_py.errors import SailMsgsError
from sail_msgs_py.paths import read_config_yaml
from sail_msgs_py.validation import NO_VALUE, Section, Spec, ValidationError
from sail_sim.errors import SailSimError


class DimsError(SailSimError, ValidationError):
    """A DIMS file is unreadable, has a missing/unknown key or a value out of range; the message says which
    (``file: dotted.path: value: what is allowed``, :mod:`sail_msgs_py.validation`)."""


# key -> (unit, lower bound, lower inclusive, upper bound)
DIMS_KEYS: dict[str, tuple[str, float, bool, float]] = {
    "loa": ("m", 0.5, True, 40.0),
    "beam": ("m", 0.1, True, 12.0),
    "draft": ("m", 0.05, True, 6.0),
    "displacement": ("kg", 1.0, True, 200000.0),
    "crew": ("kg", 0.0, True, 5000.0),
    "main": ("m2", 0.05, True, 1000.0),
    "genoa": ("m2", 0.0, True, 1000.0),
    "spinnaker": ("m2", 0.0, True, 2000.0),
    "spinnaker_asym": ("m2", 0.0, True, 2000.0),
    "wetted_surface": ("m2", 0.0, True, 1000.0),
}
"""The required numeric keys: SI unit and accepted range [lower, upper]."""
OPTIONAL_KEYS: dict[str, tuple[str, float, bool, float]] = {
    "lwl": ("m", 0.3, True, 40.0),
    "bwl": ("m", 0.1, True, 12.0),
    "canoe_draft": ("m", 0.01, True, 3.0),
    "cp": ("1", 0.45, True, 0.70),
    "lcb": ("1", 0.45, True, 0.62),
    "keel_area": ("m2", 0.001, True, 100.0),
    "rudder_area": ("m2", 0.001, True, 50.0),
    "rig_span": ("m", 0.3, True, 60.0),
    "gm": ("m", 0.01, True, 10.0),
    "hoist_time": ("s", 1.0, True, 120.0),
    "reef_min": ("1", 0.5, True, 1.0),
    "reef_time": ("s", 1.0, True, 600.0),
}
"""Optional refinements: SI unit and accepted range."""
MAY_BE_ABSENT = {"wetted_surface"}


@dataclass(frozen=True)
class Dims:
    """Validated dimensions (SI); ``extra`` holds the optional refinements that were given."""

    name: str
    loa: float
    beam: float
    draft: float
    displacement: float
    crew: float
    main: float
    genoa: float
    spinnaker: float
    spinnaker_asym: float
    wetted_surface: float
    description: str = ""
    extra: dict[str, float] = field(default_factory=dict)
    source_path: str = "<dict>"


class _DimsSection(Section):
    """The DIMS mapping read by the one validation mechanism (:mod:`sail_msgs_py.validation`)."""

    error = DimsError


def _spec(spec: tuple[str, float, bool, float]) -> Spec:
    unit, lo, _, hi = spec
    return Spec("number", lo, hi, unit=unit)


def dims_from_dict(data: Mapping[str, Any] | object, path: str = "<dict>") -> Dims:
    """Validate a parsed DIMS mapping (anything else is refused; see the module docstring); errors in the format of
    :mod:`sail_msgs_py.validation` (``file: dotted.path: value: what is allowed``)."""
    allowed = ("name", "description", *DIMS_KEYS, *OPTIONAL_KEYS)
    sec = _DimsSection(path, "", data, allowed)
    name = sec.value("name", Spec("text"))
    if not isinstance(name, str) or not name.strip():
        raise sec.fail("name", name, "a non-empty string")
    vals: dict[str, float] = {}
    for key, spec in DIMS_KEYS.items():
        vals[key] = float(sec.value(key, _spec(spec), 0.0 if key in MAY_BE_ABSENT else NO_VALUE))
    extra = {k: float(sec.value(k, _spec(spec))) for k, spec in OPTIONAL_KEYS.items() if sec.has(k)}
    desc = sec.value("description", Spec("text"), "")
    # a certificate may list both spinnakers: the VPP flies the larger (sail_sim.derive.rules)
    return Dims(name=name.strip(), description=str(desc), extra=extra, source_path=path, **vals)


def load_dims(path: str | os.PathLike[str]) -> Dims:
    """Read and validate a DIMS YAML file."""
    try:
        data, p = read_config_yaml("boats", path)
    except SailMsgsError as exc:
        raise DimsError(str(exc)) from exc
    return dims_from_dict(data, str(p))
