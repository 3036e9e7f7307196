"""Progress bars on stderr (tqdm), imported only when a bar is shown.

A disabled bar is ``None``, so a short run never pays tqdm's import (about 40 ms of a 0.3 s command).
The mission bars of both engines (in-process and graph) count simulated seconds.
"""

from __future__ import annotations

import sys
from typing import Any


def progress_bar(enabled: bool, **options: Any) -> Any:
    """``tqdm(**options)`` on stderr, cleared when it closes (``leave=False``); ``None`` when not enabled."""
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(**{"file": sys.stderr, "leave": False, **options})


def sim_seconds_bar(enabled: bool, total_s: float, name: str, *, postfix: bool = False) -> Any:
    """A mission's bar: ``total_s`` simulated seconds, the elapsed wall time, and either the time left
    or (``postfix``) what the caller sets with ``set_postfix_str``; ``None`` when not enabled."""
    tail = "{postfix}" if postfix else "<{remaining}"
    fmt = "{desc}: {percentage:3.0f}%|{bar}| {n:.0f}/{total:.0f} sim s [{elapsed}" + tail + "]"
    return progress_bar(enabled, total=round(total_s, 3), unit="sim s", desc=name,
                        mininterval=1.0 if postfix else 0.1, bar_format=fmt)
