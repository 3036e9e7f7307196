"""The seam between the environment configuration and the field files: one mission key -> one source.

:func:`field_source` validates a ``{file: PATH, margin_deg: ..., ...}`` mapping of the environment
section and returns the :class:`~sail_sim.fields.sources.FieldWind`, ``FieldCurrent`` or
``FieldWaves`` for it. Loaded windows are cached (keyed by file identity, window and start time), so
that validating a mission and then running it reads each file once.
"""

from __future__ import annotations

from collections import OrderedDict
from pathlib import Path
from typing import Any

import numpy as np

from sail_sim.errors import EnvironmentConfigError
from sail_sim.fields.grid import FieldGrid
from sail_sim.fields.site import FieldSite, parse_time
from sail_sim.fields.sources import FieldCurrent, FieldWaves, FieldWind, load_field

__all__ = ["FieldCurrent", "FieldWaves", "FieldWind", "field_source"]

_CACHE: OrderedDict[tuple[Any, ...], FieldGrid] = OrderedDict()
CACHE_SIZE = 6


def _grid(kind: str, path: Path, site: FieldSite, start: np.datetime64, margin: float) -> FieldGrid:
    try:
        st = path.stat()
        ident: Any = (st.st_mtime_ns, st.st_size)
    except OSError:
        ident = None
    key = (kind, str(path.resolve()), ident, site, str(start), margin)
    if ident is not None and key in _CACHE:
        _CACHE.move_to_end(key)
        return _CACHE[key]
    grid = load_field(path, kind, site, start, margin)
    _CACHE[key] = grid
    while len(_CACHE) > CACHE_SIZE:
        _CACHE.popitem(last=False)
    return grid


def field_source(kind: str, path: Path, site: FieldSite | None, start_time: Any, margin_deg: float,
                 update_s: float = 60.0, depth_m: float | None = None) -> FieldWind | FieldCurrent | FieldWaves:
    """The source of ``kind`` (wind, current, waves) read from the field file ``path``.

    The values come validated from the environment section's declarations
    (:mod:`sail_sim.env_config`): ``margin_deg`` (area loaded around the track, each side),
    ``update_s`` (waves: how often the train is re-sampled at the boat, s), ``depth_m`` (waves:
    water depth, m; None = deep water).
    """
    if site is None:
        raise EnvironmentConfigError(f"{kind}.file {path}: a field file needs the mission's origin, track and "
                                     "duration (run it from a mission, or give the node origin parameters)")
    start = parse_time(start_time, "environment.start_time") if start_time is not None else np.datetime64("NaT", "ns")
    grid = _grid(kind, path, site, start, float(margin_deg))
    if kind == "wind":
        return FieldWind(grid)
    if kind == "current":
        return FieldCurrent(grid)
    return FieldWaves(grid, float(update_s), depth_m)
