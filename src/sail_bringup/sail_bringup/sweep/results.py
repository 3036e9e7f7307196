"""``results.csv``: one row per run, sorted by run id, byte-identical for the same experiment and seeds.

Columns: ``run_id``, ``setting`` (label), one column per grid key (its value), ``seed``, ``status``
(``ok``/``failed``), ``success`` (the mission's rule: ``true``/``false``, empty for a failed run),
``wp1_s`` .. ``wpN_s`` (validation time of each mark in s, empty when not reached), ``sim_time_s``,
``distance_m``, ``tacks`` (made), ``commanded_tacks``, ``jibes``, ``maneuver_frac`` (share of the run
spent tacking or jibing), ``mean_stw_mps`` (speed through water), ``mean_vmg_mps`` and ``error``.
Floats have a fixed number of decimals; there is no wall time, timestamp or absolute path. No rclpy import.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from sail_bringup.sweep.experiment import Experiment, format_value
from sail_bringup.sweep.plan import RunSpec
from sail_bringup.sweep.runner import RunRecord

METRIC_FORMATS: tuple[tuple[str, str], ...] = (
    ("sim_time_s", "{:.2f}"),
    ("distance_m", "{:.1f}"),
    ("tacks", "{:d}"),
    ("commanded_tacks", "{:d}"),
    ("jibes", "{:d}"),
    ("maneuver_frac", "{:.3f}"),
    ("mean_stw_mps", "{:.3f}"),
    ("mean_vmg_mps", "{:.3f}"),
)


def _f(fmt: str, v: Any) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    return fmt.format(v)


def header(exp: Experiment, n_marks: int) -> list[str]:
    return ["run_id", "setting", *exp.keys, "seed", "status", "success",
            *(f"wp{i + 1}_s" for i in range(n_marks)), *(m for m, _ in METRIC_FORMATS), "error"]


def rows(exp: Experiment, runs: Sequence[RunSpec], records: Mapping[str, RunRecord], n_marks: int,
         scrub: Sequence[str] = ()) -> list[list[str]]:
    """The CSV rows (without header), sorted by run id. ``scrub``: path prefixes removed from error text."""
    out = []
    for spec in sorted(runs, key=lambda r: r.run_id):
        rec = records[spec.run_id]
        times = [t for _, t in rec.get("marks", [])][:n_marks]
        times += [None] * (n_marks - len(times))
        key_vals = [spec.setting.label if k == "case" else
                    (format_value(spec.setting.values[k]) if k in spec.setting.values else "") for k in exp.keys]
        ok = rec.get("status") == "ok"
        success = rec.get("success")
        error = rec.get("error", "")
        for prefix in scrub:
            if prefix:
                error = error.replace(prefix.rstrip("/") + "/", "").replace(prefix, ".")
        out.append([
            spec.run_id, spec.setting.label, *key_vals, str(spec.seed), "ok" if ok else "failed",
            "" if success is None or not ok else ("true" if success else "false"),
            *(_f("{:.2f}", t) for t in times),
            *(_f(fmt, rec.get(m)) if ok else "" for m, fmt in METRIC_FORMATS),
            error,
        ])
    return out


def results_csv_text(exp: Experiment, runs: Sequence[RunSpec], records: Mapping[str, RunRecord], n_marks: int,
                     scrub: Sequence[str] = ()) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header(exp, n_marks))
    w.writerows(rows(exp, runs, records, n_marks, scrub))
    return buf.getvalue()


def write_results_csv(path: Path, exp: Experiment, runs: Sequence[RunSpec], records: Mapping[str, RunRecord],
                      n_marks: int, scrub: Sequence[str] = ()) -> None:
    """Write results.csv (see the module docstring)."""
    Path(path).write_text(results_csv_text(exp, runs, records, n_marks, scrub))
