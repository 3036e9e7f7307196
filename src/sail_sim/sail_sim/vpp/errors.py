"""Exception hierarchy of the VPP, under :class:`sail_sim.errors.SailSimError`."""

from __future__ import annotations

from sail_sim.errors import SailSimError


class VppError(SailSimError):
    """Base class of every error raised on purpose by :mod:`sail_sim.vpp`."""


class VppInputError(VppError, ValueError):
    """Bad VPP input: an empty or malformed grid, TWS <= 0, a TWA outside [0, 180] deg, a bad option.

    The message names the parameter, the value and what is allowed.
    """
