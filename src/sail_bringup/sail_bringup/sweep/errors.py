"""Errors of the experiment sweeps."""

from __future__ import annotations

from sail_bringup.errors import BringupError


class SweepError(BringupError, ValueError):
    """An experiment file, its grid, its seeds or a sweep option is invalid, or the executor cannot start.

    The message names the file, the field, the value and what is allowed. It is raised before any run
    starts; a run that fails once the sweep is going is recorded in ``results.csv`` instead."""
