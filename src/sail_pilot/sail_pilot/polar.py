"""The boat's polar: reader, writer, bilinear interpolation and best-VMG angles.

Files (DESIGN section 6), in a folder such as ``config/polars/<boat>/``:

- ``polar.csv``: header ``tws_mps,<twa_deg_1>,<twa_deg_2>,...``, then one row per
  true wind speed: the TWS in m/s, then the boat speed in m/s for each TWA.
  An EMPTY cell means the VPP did not converge there.
- ``polar.json``: ``{"format": "sailbot-polar/1", "boat", "method", "model_version",
  "tws_mps": [..], "twa_deg": [..], "boat_speed_mps": [[..]]`` (null = not converged),
  ``"sheet_rad", "heel_rad", "leeway_rad", "rudder_rad": [[..]], "converged": [[bool]],
  "vmg": [{"tws_mps", "upwind_twa_deg", "upwind_vmg_mps", "downwind_twa_deg",
  "downwind_vmg_mps"}, ...]}``, and from the VPP ``"vpp": {"sail_set": [["upwind" | "spinnaker",
  ..]], "reef": [[..]]}`` (the fastest sail set and reef factor per cell, 1 = full hoist; kept as
  :attr:`Polar.sail_sets` and :attr:`Polar.reef`, written back by :meth:`Polar.save`).
  Grids are indexed ``[i_tws][j_twa]``.

:meth:`Polar.load` takes the folder (JSON preferred, else CSV), or either file.
Lookups take (TWS m/s, TWA rad); the TWA sign is ignored (the polar is
symmetric) and both coordinates are clamped to the grid. Interpolation is
bilinear over the converged corners only (their weights renormalised); a point
whose converged corners all have zero weight gives NaN. The best upwind and
downwind VMG angles come from the file's ``vmg`` table, or are computed from
the grid, and are interpolated linearly in TWS.
"""

from __future__ import annotations

import bisect
import csv
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sail_pilot.errors import PolarError

FORMAT = "sailbot-polar/1"
GRID_FIELDS = ("sheet_rad", "heel_rad", "leeway_rad", "rudder_rad")


@dataclass(frozen=True, slots=True)
class VmgRow:
    """Best VMG angles and values at one true wind speed (angles rad, speeds m/s)."""

    tws_mps: float
    upwind_twa_rad: float
    upwind_vmg_mps: float
    downwind_twa_rad: float
    downwind_vmg_mps: float


def _grid(name: str, src: str, values: Any, shape: tuple[int, int]) -> np.ndarray:
    try:
        arr = np.array([[math.nan if v is None else float(v) for v in row] for row in values], dtype=float)
    except (TypeError, ValueError) as e:
        raise PolarError(f"{src}: {name} must be a list of rows of numbers or null ({e})") from None
    if arr.shape != shape:
        raise PolarError(f"{src}: {name} has shape {arr.shape}, expected {shape} (tws x twa)")
    return arr


def _sail_sets(doc: dict[str, Any], src: str) -> list[list[str]] | None:
    """``vpp.sail_set`` of a polar document (None when absent)."""
    vpp = doc.get("vpp")
    sets = vpp.get("sail_set") if isinstance(vpp, dict) else None
    if sets is None:
        return None
    if not isinstance(sets, list) or not all(isinstance(r, list) for r in sets):
        raise PolarError(f"{src}: vpp.sail_set must be a list of rows of set names, got {type(sets).__name__}")
    return sets


def _reef(doc: dict[str, Any], src: str, shape: tuple[int, int]) -> np.ndarray | None:
    """``vpp.reef`` of a polar document (None when absent); every cell a fraction in [0, 1] or null."""
    vpp = doc.get("vpp")
    reef = vpp.get("reef") if isinstance(vpp, dict) else None
    if reef is None:
        return None
    return _grid("vpp.reef", src, reef, shape)


def interp1(x: float, xs: list[float], ys: list[float]) -> float:
    """``float(numpy.interp(x, xs, ys))`` for one float, bit for bit, without numpy's per-call cost.

    ``xs`` strictly increasing (at least one point). numpy's steps: NaN stays NaN, held at the ends,
    ``ys[j]`` on a grid point, else ``slope * (x - xs[j]) + ys[j]`` (and, if that is NaN, from the right
    end of the interval).
    """
    n = len(xs)
    if n == 1:  # numpy: fp[0] whatever x is, NaN included
        return ys[0]
    if x != x:
        return x
    if x < xs[0]:
        return ys[0]
    if x > xs[-1]:
        return ys[-1]
    j = bisect.bisect_right(xs, x) - 1  # xs[j] <= x < xs[j + 1], or j = n - 1 at the last point
    if j == n - 1 or xs[j] == x:
        return ys[j]
    slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
    y = slope * (x - xs[j]) + ys[j]
    if y != y:
        y = slope * (x - xs[j + 1]) + ys[j + 1]
        if y != y and ys[j] == ys[j + 1]:
            y = ys[j]
    return y


class Polar:
    """Boat speed (and trim) over a (TWS, TWA) grid; see the module docstring."""

    def __init__(self, tws_mps: Sequence[float] | np.ndarray, twa_rad: Sequence[float] | np.ndarray,
                 boat_speed_mps: Any, *,
                 sheet_rad: Any = None, extra: dict[str, np.ndarray] | None = None,
                 vmg: Sequence[VmgRow] | None = None, boat: str = "", method: str = "",
                 model_version: str = "", source: str = "<memory>",
                 sail_sets: Sequence[Sequence[str]] | None = None, reef: Any = None) -> None:
        self.source = source
        self.tws_mps = np.array(tws_mps, dtype=float)  # copies, read-only below: the lookups keep lists of them
        self.twa_rad = np.array(twa_rad, dtype=float)
        n, m = self.tws_mps.size, self.twa_rad.size
        if self.tws_mps.ndim != 1 or n < 1 or not np.all(np.isfinite(self.tws_mps)) or np.any(self.tws_mps < 0):
            raise PolarError(f"{source}: tws_mps must be a non-empty list of finite speeds >= 0 m/s")
        if np.any(np.diff(self.tws_mps) <= 0):
            raise PolarError(f"{source}: tws_mps must be strictly increasing, got {self.tws_mps.tolist()}")
        if self.twa_rad.ndim != 1 or m < 1 or np.any(~np.isfinite(self.twa_rad)) or np.any(self.twa_rad < 0) \
                or np.any(self.twa_rad > math.pi + 1e-9):
            raise PolarError(f"{source}: twa_deg must be a non-empty list of angles in [0, 180] deg")
        if np.any(np.diff(self.twa_rad) <= 0):
            raise PolarError(f"{source}: twa_deg must be strictly increasing, got "
                             f"{np.degrees(self.twa_rad).round(3).tolist()}")
        self.speed_mps = _grid("boat_speed_mps", source, boat_speed_mps, (n, m))
        if np.any(self.speed_mps < 0):
            raise PolarError(f"{source}: boat_speed_mps has negative values")
        if not np.any(np.isfinite(self.speed_mps)):
            raise PolarError(f"{source}: boat_speed_mps has no converged cell")
        self.sheet = None if sheet_rad is None else _grid("sheet_rad", source, sheet_rad, (n, m))
        if self.sheet is not None:
            self.sheet.flags.writeable = False  # read-only, so that has_sheet is computed once
        self._has_sheet = self.sheet is not None and bool(np.any(np.isfinite(self.sheet)))
        self.extra = dict(extra or {})
        self.boat, self.method, self.model_version = boat, method, model_version
        self.vmg: list[VmgRow] = list(vmg) if vmg else self._vmg_from_grid()
        self.sail_sets: list[list[str]] | None = None
        """The fastest sail set per cell (``[i_tws][j_twa]``, names such as ``"upwind"``, ``"spinnaker"``);
        None: the VPP tried one set only."""
        if sail_sets is not None:
            rows = [[str(c) for c in row] for row in sail_sets]
            if len(rows) != n or any(len(r) != m for r in rows):
                raise PolarError(f"{source}: vpp.sail_set must be {n} rows of {m} set names (tws x twa)")
            self.sail_sets = rows
        self.reef: np.ndarray | None = None if reef is None else _grid("vpp.reef", source, reef, (n, m))
        """The fastest reef factor per cell (fraction of full hoist, 1 = full sail); None: not in the file."""
        if self.reef is not None and np.any(np.isfinite(self.reef) & ((self.reef < 0.0) | (self.reef > 1.0))):
            raise PolarError(f"{source}: vpp.reef must hold fractions of full hoist in [0, 1]")
        self._vmg_tables: dict[str, tuple[list[float], list[float]]] = {}
        self.tws_mps.flags.writeable = self.twa_rad.flags.writeable = self.speed_mps.flags.writeable = False
        if self.reef is not None:
            self.reef.flags.writeable = False
        # the lookups read lists of these read-only grids: float arithmetic, the bits of numpy's scalars
        self._tws_list: list[float] = self.tws_mps.tolist()
        self._twa_list: list[float] = self.twa_rad.tolist()
        self._speed_rows: list[list[float]] = self.speed_mps.tolist()
        self._sheet_rows: list[list[float]] | None = None if self.sheet is None else self.sheet.tolist()
        self._reef_rows: list[list[float]] | None = None if self.reef is None else self.reef.tolist()

    # -- reading ----------------------------------------------------------------------------------
    @classmethod
    def load(cls, path: str | Path) -> Polar:
        """Load a polar folder (``polar.json`` preferred, else ``polar.csv``) or one of the files."""
        p = Path(path)
        if p.is_dir():
            if (p / "polar.json").is_file():
                return cls.from_json(p / "polar.json")
            if (p / "polar.csv").is_file():
                return cls.from_csv(p / "polar.csv")
            raise PolarError(f"{p}: no polar.json or polar.csv in this folder")
        if not p.is_file():
            raise PolarError(f"{p}: polar file does not exist")
        if p.suffix == ".json":
            return cls.from_json(p)
        if p.suffix == ".csv":
            return cls.from_csv(p)
        raise PolarError(f"{p}: a polar is a .csv or .json file (or a folder holding them)")

    @classmethod
    def from_csv(cls, path: str | Path) -> Polar:
        """Read ``polar.csv`` (boat speed only: the sheet then comes from the fallback law)."""
        src = str(path)
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and any(c.strip() for c in r)]
        if not rows or rows[0][0].strip() != "tws_mps":
            raise PolarError(f"{src}: the header must start with 'tws_mps', got {rows[0][:1] if rows else 'nothing'}")
        try:
            twa_deg = [float(c) for c in rows[0][1:]]
        except ValueError as e:
            raise PolarError(f"{src}: header: TWA columns must be numbers in degrees ({e})") from None
        tws, speed = [], []
        for k, row in enumerate(rows[1:], start=2):
            if len(row) != len(twa_deg) + 1:
                raise PolarError(f"{src}: line {k} has {len(row)} cells, expected {len(twa_deg) + 1}")
            try:
                tws.append(float(row[0]))
                speed.append([float(c) if c.strip() else math.nan for c in row[1:]])
            except ValueError as e:
                raise PolarError(f"{src}: line {k}: {e}") from None
        return cls(tws, np.radians(twa_deg), speed, source=src)

    @classmethod
    def from_json(cls, path: str | Path) -> Polar:
        """Read ``polar.json`` (speed, trim grids, VMG table)."""
        src = str(path)
        try:
            d = json.loads(Path(path).read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise PolarError(f"{src}: cannot read JSON ({e})") from None
        if not isinstance(d, dict) or d.get("format") != FORMAT:
            got = d.get("format") if isinstance(d, dict) else type(d).__name__
            raise PolarError(f"{src}: format = {got!r}, expected {FORMAT!r}")
        for key in ("tws_mps", "twa_deg", "boat_speed_mps"):
            if key not in d:
                raise PolarError(f"{src}: missing field {key!r}")
        shape = (len(d["tws_mps"]), len(d["twa_deg"]))
        extra = {k: _grid(k, src, d[k], shape) for k in GRID_FIELDS[1:] if d.get(k) is not None}
        if d.get("converged") is not None:
            extra["converged"] = _grid("converged", src, d["converged"], shape) > 0.5
        vmg = None
        if d.get("vmg"):
            try:
                vmg = [VmgRow(float(r["tws_mps"]), math.radians(r["upwind_twa_deg"]), float(r["upwind_vmg_mps"]),
                              math.radians(r["downwind_twa_deg"]), float(r["downwind_vmg_mps"]))
                       for r in d["vmg"]]
            except (KeyError, TypeError, ValueError) as e:
                raise PolarError(f"{src}: vmg rows need tws_mps, upwind_twa_deg, upwind_vmg_mps, "
                                 f"downwind_twa_deg, downwind_vmg_mps ({e!r})") from None
        return cls(d["tws_mps"], np.radians(np.asarray(d["twa_deg"], dtype=float)), d["boat_speed_mps"],
                   sheet_rad=d.get("sheet_rad"), extra=extra, vmg=vmg, boat=str(d.get("boat", "")),
                   method=str(d.get("method", "")), model_version=str(d.get("model_version", "")), source=src,
                   sail_sets=_sail_sets(d, src), reef=_reef(d, src, shape))

    # -- writing ----------------------------------------------------------------------------------
    def save(self, folder: str | Path) -> tuple[Path, Path]:
        """Write ``polar.csv`` and ``polar.json`` into ``folder`` (created); returns both paths."""
        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        twa_deg = [round(float(math.degrees(a)), 6) for a in self.twa_rad]

        def cells(arr: np.ndarray) -> list[list[float | None]]:
            return [[None if not math.isfinite(v) else float(v) for v in row] for row in arr]

        with open(out / "polar.csv", "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["tws_mps", *(f"{a:g}" for a in twa_deg)])
            for tws, row in zip(self.tws_mps, self.speed_mps, strict=True):
                w.writerow([f"{tws:g}", *("" if not math.isfinite(v) else f"{v:.6g}" for v in row)])
        doc: dict[str, Any] = {"format": FORMAT, "boat": self.boat, "method": self.method,
                               "model_version": self.model_version, "tws_mps": self.tws_mps.tolist(),
                               "twa_deg": twa_deg, "boat_speed_mps": cells(self.speed_mps)}
        if self.sheet is not None:
            doc["sheet_rad"] = cells(self.sheet)
        for k in GRID_FIELDS[1:]:
            if k in self.extra:
                doc[k] = cells(self.extra[k])
        doc["converged"] = self.extra.get("converged", np.isfinite(self.speed_mps)).tolist()
        doc["vmg"] = [{"tws_mps": r.tws_mps, "upwind_twa_deg": math.degrees(r.upwind_twa_rad),
                       "upwind_vmg_mps": r.upwind_vmg_mps, "downwind_twa_deg": math.degrees(r.downwind_twa_rad),
                       "downwind_vmg_mps": r.downwind_vmg_mps} for r in self.vmg]
        if self.sail_sets is not None:
            doc["vpp"] = {"sail_set": self.sail_sets}
        if self.reef is not None:
            doc.setdefault("vpp", {})["reef"] = cells(self.reef)
        (out / "polar.json").write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n")
        return out / "polar.csv", out / "polar.json"

    # -- lookups ----------------------------------------------------------------------------------
    @staticmethod
    def _bracket(grid: list[float], x: float) -> tuple[int, int, float]:
        """(lo, hi, fraction) of ``x`` in the increasing ``grid``, held at its ends."""
        if len(grid) == 1 or x <= grid[0]:
            return 0, 0, 0.0
        if x >= grid[-1]:
            return len(grid) - 1, len(grid) - 1, 0.0
        hi = bisect.bisect_right(grid, x)  # numpy.searchsorted(grid, x, side="right")
        lo = hi - 1
        return lo, hi, (x - grid[lo]) / (grid[hi] - grid[lo])

    def _interp(self, rows: list[list[float]], tws_mps: float, twa_rad: float) -> float:
        """Bilinear in (TWS, |TWA|) over the grid ``rows`` (``[i_tws][j_twa]``), skipping non-finite cells."""
        i0, i1, fi = self._bracket(self._tws_list, float(tws_mps))
        j0, j1, fj = self._bracket(self._twa_list, abs(math.remainder(float(twa_rad), 2.0 * math.pi)))
        num = den = 0.0
        for i, wi in ((i0, 1.0 - fi), (i1, fi)):
            for j, wj in ((j0, 1.0 - fj), (j1, fj)):
                v, w = rows[i][j], wi * wj
                if w > 0.0 and math.isfinite(v):
                    num += w * v
                    den += w
        return num / den if den > 1e-12 else math.nan

    def boat_speed_mps(self, tws_mps: float, twa_rad: float) -> float:
        """Boat speed (m/s) at true wind speed ``tws_mps`` and true wind angle ``twa_rad`` (NaN: none)."""
        return self._interp(self._speed_rows, tws_mps, twa_rad)

    @property
    def has_sheet(self) -> bool:
        """True when the file gives a sheet trim in at least one cell (the sail controller asks every tick)."""
        return self._has_sheet

    def sheet_rad(self, tws_mps: float, twa_rad: float) -> float:
        """Best sheet limit (rad) at (TWS, TWA); NaN when the file has no trim there."""
        return math.nan if self._sheet_rows is None else self._interp(self._sheet_rows, tws_mps, twa_rad)

    def reef_fraction(self, tws_mps: float, twa_rad: float) -> float:
        """The polar's reef factor at (TWS, TWA), bilinear (1 = full hoist; NaN when the file has none)."""
        return math.nan if self._reef_rows is None else self._interp(self._reef_rows, tws_mps, twa_rad)

    def _vmg_from_grid(self) -> list[VmgRow]:
        rows = []
        cos = np.cos(self.twa_rad)
        for tws, speed in zip(self.tws_mps, self.speed_mps, strict=True):
            vmg = np.where(np.isfinite(speed), speed * cos, -np.inf)
            up = int(np.argmax(np.where(self.twa_rad < math.pi / 2, vmg, -np.inf)))
            dn = int(np.argmax(np.where(self.twa_rad > math.pi / 2, -vmg, -np.inf)))
            up_ok = self.twa_rad[up] < math.pi / 2 and np.isfinite(vmg[up])
            dn_ok = self.twa_rad[dn] > math.pi / 2 and np.isfinite(vmg[dn])
            rows.append(VmgRow(float(tws), float(self.twa_rad[up]) if up_ok else math.nan,
                               float(vmg[up]) if up_ok else math.nan,
                               float(self.twa_rad[dn]) if dn_ok else math.nan,
                               float(-vmg[dn]) if dn_ok else math.nan))
        return rows

    def _vmg_interp(self, attr: str, tws_mps: float) -> float:
        table = self._vmg_tables.get(attr)
        if table is None:  # built once per column (lookups run on every pilot tick)
            pts = sorted((r.tws_mps, getattr(r, attr)) for r in self.vmg if math.isfinite(getattr(r, attr)))
            table = self._vmg_tables[attr] = ([float(p[0]) for p in pts], [float(p[1]) for p in pts])
        xs, ys = table
        if not xs:
            return math.nan
        return interp1(float(tws_mps), xs, ys)

    def best_upwind_twa_rad(self, tws_mps: float) -> float:
        """True wind angle of the best upwind VMG (rad, > 0) at ``tws_mps``; NaN if unknown."""
        return self._vmg_interp("upwind_twa_rad", tws_mps)

    def best_downwind_twa_rad(self, tws_mps: float) -> float:
        """True wind angle of the best downwind VMG (rad, > pi/2) at ``tws_mps``; NaN if unknown."""
        return self._vmg_interp("downwind_twa_rad", tws_mps)

    def best_upwind_vmg_mps(self, tws_mps: float) -> float:
        return self._vmg_interp("upwind_vmg_mps", tws_mps)

    def best_downwind_vmg_mps(self, tws_mps: float) -> float:
        return self._vmg_interp("downwind_vmg_mps", tws_mps)

    def __repr__(self) -> str:
        return (f"Polar(boat={self.boat!r}, tws {self.tws_mps.min():g}-{self.tws_mps.max():g} m/s x "
                f"{self.twa_rad.size} TWA, source={self.source!r})")
