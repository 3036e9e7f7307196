"""Errors of the mission loader."""

from __future__ import annotations

from sail_bringup.errors import BringupError


class MissionError(BringupError, ValueError):
    """A mission file or override is invalid. The message names the file, the dotted field, the value
    and what is allowed."""
