"""Fixtures shared by the sail_drivers tests."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from sail_drivers.bridge.ptylink import PtyEnd


@pytest.fixture
def ptys(tmp_path: Path) -> Iterator[dict[str, PtyEnd]]:
    """One real pty per microcontroller link (``gps``, ``wind``, ``compass``), removed after the test."""
    ends = {p: PtyEnd(tmp_path / p) for p in ("gps", "wind", "compass")}
    yield ends
    for e in ends.values():
        e.remove()
