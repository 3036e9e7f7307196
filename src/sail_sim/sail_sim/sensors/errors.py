"""Errors of the sensor-emulation cores."""

from __future__ import annotations

from sail_sim.errors import SailSimError


class SensorError(SailSimError):
    """Base class of every error raised by :mod:`sail_sim.sensors`."""


class SensorConfigError(SensorError, ValueError):
    """A sensor configuration value is missing, unknown or outside its allowed range."""
