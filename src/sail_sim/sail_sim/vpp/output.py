"""Write a :class:`~sail_sim.vpp.result.PolarResult` as ``polar.csv`` and ``polar.json`` (``sailbot-polar/1``).

The format is the one :class:`sail_pilot.polar.Polar` reads (DESIGN section 6):

- ``polar.csv``: header ``tws_mps,<twa_deg...>``, one row per TWS, boat speed in
  m/s; an EMPTY cell = not converged (never a silent zero: a 0 is a converged
  "no drive" cell).
- ``polar.json``: ``format, boat, method, model_version, tws_mps, twa_deg,
  boat_speed_mps`` (null = not converged), ``sheet_rad, heel_rad, leeway_rad,
  rudder_rad`` (port tack, see :mod:`sail_sim.vpp.result`), ``converged``, and ``vmg``
  (per TWS the best upwind and downwind angle and VMG; a TWS whose grid has no
  converged angle on one side of the beam is left out). Extra keys the reader
  ignores: ``cell_status`` (converged / no_drive / failed), ``tack``, ``vpp``
  (grid, timing, solver figures, the cross-check when both methods ran).
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from sail_sim.kernel_cache import sources_digest
from sail_sim.vpp.result import PolarResult

FORMAT = "sailbot-polar/1"


def model_version(boat_file: str = "") -> str:
    """Which physics made a polar: ``sail_sim <version> kernels <h> params <h> boat <h>``.

    Each ``<h>`` is 12 hex digits of a SHA-1: the numba kernel sources, ``params.py`` and
    ``boat.py`` (the derived coefficients), and the boat file's bytes (``-`` when unknown).
    """
    try:
        ver = metadata.version("sail_sim")
    except metadata.PackageNotFoundError:
        ver = "unknown"
    here = Path(__file__).resolve().parents[1]
    ph = hashlib.sha1()
    for name in ("params.py", "boat.py"):
        ph.update((here / name).read_bytes())
    try:
        bh = hashlib.sha1(Path(boat_file).read_bytes()).hexdigest()[:12] if boat_file else "-"
    except OSError:
        bh = "-"
    return f"sail_sim {ver} kernels {sources_digest()[:12]} params {ph.hexdigest()[:12]} boat {bh}"


def _cells(a: np.ndarray) -> list[list[float | None]]:
    return [[None if not math.isfinite(float(v)) else round(float(v), 9) for v in row] for row in a]


def _num(x: float) -> float | None:
    return None if not math.isfinite(x) else round(float(x), 9)


def polar_document(res: PolarResult, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """The JSON document of ``res`` (see the module docstring)."""
    doc: dict[str, Any] = {
        "format": FORMAT, "boat": res.boat, "method": res.method,
        "model_version": model_version(res.info.get("boat_file", "")),
        "tws_mps": [round(float(x), 9) for x in res.grid.tws_mps],
        "twa_deg": [round(float(x), 6) for x in res.grid.twa_deg],
        "boat_speed_mps": _cells(res.speed_mps), "sheet_rad": _cells(res.sheet_rad),
        "heel_rad": _cells(res.heel_rad), "leeway_rad": _cells(res.leeway_rad), "rudder_rad": _cells(res.rudder_rad),
        "converged": res.converged.tolist(),
        "vmg": [{"tws_mps": _num(v.tws_mps), "upwind_twa_deg": _num(math.degrees(v.upwind_twa_rad)),
                 "upwind_vmg_mps": _num(v.upwind_vmg_mps),
                 "downwind_twa_deg": _num(math.degrees(v.downwind_twa_rad)),
                 "downwind_vmg_mps": _num(v.downwind_vmg_mps)}
                for v in res.vmg() if math.isfinite(v.upwind_twa_rad) and math.isfinite(v.downwind_twa_rad)],
        "cell_status": res.status_names(),
        "tack": f"{res.info.get('tack', 'port')} (port: wind over the port side, heel > 0, leeway < 0; "
                "the other tack mirrors the signs)",
        "vpp": {"wall_s": round(res.wall_s, 3), **res.info, **(extra or {})},
    }
    return doc


def write_polar(res: PolarResult, folder: str | Path, extra: dict[str, Any] | None = None) -> tuple[Path, Path]:
    """Write ``polar.csv`` and ``polar.json`` into ``folder`` (created); returns both paths."""
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    csv_path, json_path = out / "polar.csv", out / "polar.json"
    with csv_path.open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["tws_mps", *(f"{a:g}" for a in res.grid.twa_deg)])
        for tws, row in zip(res.grid.tws_mps, res.speed_mps, strict=True):
            w.writerow([f"{tws:.6g}", *("" if not math.isfinite(v) else f"{v:.6g}" for v in row)])
    json_path.write_text(json.dumps(polar_document(res, extra), indent=1, allow_nan=False) + "\n",
                         encoding="utf-8")
    return csv_path, json_path
