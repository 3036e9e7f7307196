"""XDR (transducer) type/unit pairs that the codec converts to SI, and back.

The key is (transducer type, unit letter) as on the wire. ``to_si`` multiplies the
wire number; ``decimals`` is what :func:`~sail_drivers.nmea.emit.emit` writes.
Pairs not listed here pass through unchanged (wire number, 3 decimals).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class XdrUnit:
    """How one (type, unit) pair maps to SI."""

    to_si: float
    """SI value = wire value * to_si."""
    decimals: int
    si_unit: str


XDR_UNITS: dict[tuple[str, str], XdrUnit] = {
    ("A", "D"): XdrUnit(math.pi / 180.0, 1, "rad"),  # angular displacement, degrees
    ("P", "B"): XdrUnit(1.0e5, 5, "Pa"),  # pressure, bar
    ("P", "P"): XdrUnit(1.0, 0, "Pa"),  # pressure, pascal
    ("C", "C"): XdrUnit(1.0, 1, "degC"),  # temperature stays Celsius (sensor_msgs/Temperature)
    ("U", "V"): XdrUnit(1.0, 2, "V"),  # voltage
    ("I", "A"): XdrUnit(1.0, 2, "A"),  # current
    ("T", "R"): XdrUnit(2.0 * math.pi / 60.0, 1, "rad/s"),  # tachometer, rpm
    ("N", "N"): XdrUnit(1.0, 1, "N"),  # force, newton
    ("H", "P"): XdrUnit(0.01, 1, "1"),  # humidity, percent -> fraction
}
GENERIC_DECIMALS = 3


def wire_to_si(kind: str, unit: str, value: float) -> float:
    """Convert a wire number of this (type, unit) to SI (unknown pairs pass through)."""
    spec = XDR_UNITS.get((kind, unit))
    return value if spec is None else value * spec.to_si


def si_to_wire(kind: str, unit: str, value: float) -> float:
    """Convert an SI value of this (type, unit) back to the wire number."""
    spec = XDR_UNITS.get((kind, unit))
    return value if spec is None else value / spec.to_si


def wire_decimals(kind: str, unit: str) -> int:
    """Decimals written for this (type, unit)."""
    spec = XDR_UNITS.get((kind, unit))
    return GENERIC_DECIMALS if spec is None else spec.decimals
