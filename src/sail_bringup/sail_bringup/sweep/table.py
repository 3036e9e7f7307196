"""``table.md``: the paper's layout (one row per setting, the marks' validation times as columns),
with mean ± sd over the seeds, ``not reached`` where no run reached a mark, and ``(k/n)`` where only
some did. No rclpy import.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from sail_bringup.sweep.experiment import Experiment, Setting, format_value
from sail_bringup.sweep.plan import RunSpec
from sail_bringup.sweep.runner import RunRecord

NOT_REACHED = "not reached"


@dataclass
class SettingStats:
    """The runs of one setting, summarised over the seeds."""

    setting: Setting
    n_runs: int = 0
    n_ok: int = 0
    n_success: int = 0
    mark_times_s: list[list[float]] = field(default_factory=list)
    """For each mark, the validation times of the runs that reached it, s."""
    tacks: list[float] = field(default_factory=list)
    commanded_tacks: list[float] = field(default_factory=list)
    maneuver_frac: list[float] = field(default_factory=list)
    distance_m: list[float] = field(default_factory=list)
    mean_vmg_mps: list[float] = field(default_factory=list)
    failed: list[tuple[str, str]] = field(default_factory=list)
    """(run id, error) of the failed runs."""


def mean_sd(values: Sequence[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (sd is nan for fewer than two values)."""
    if not values:
        return math.nan, math.nan
    m = statistics.fmean(values)
    return m, statistics.stdev(values) if len(values) > 1 else math.nan


def fmt_mean_sd(values: Sequence[float], decimals: int = 1) -> str:
    """``912.7 ± 10.2`` (one value: ``912.7``); ``-`` for none."""
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return "-"
    m, sd = mean_sd(finite)
    return f"{m:.{decimals}f}" if not math.isfinite(sd) else f"{m:.{decimals}f} ± {sd:.{decimals}f}"


def summarise(runs: Sequence[RunSpec], records: Mapping[str, RunRecord], n_marks: int) -> list[SettingStats]:
    """One :class:`SettingStats` per setting, in grid order."""
    by_index: dict[int, SettingStats] = {}
    for spec in sorted(runs, key=lambda r: r.run_id):
        st = by_index.setdefault(spec.setting.index,
                                 SettingStats(spec.setting, mark_times_s=[[] for _ in range(n_marks)]))
        rec = records[spec.run_id]
        st.n_runs += 1
        if rec.get("status") != "ok":
            st.failed.append((spec.run_id, rec.get("error", "")))
            continue
        st.n_ok += 1
        st.n_success += bool(rec.get("success"))
        for i, (_, t) in enumerate(rec.get("marks", [])[:n_marks]):
            if t is not None:
                st.mark_times_s[i].append(t)
        st.tacks.append(float(rec.get("tacks", 0)))
        st.commanded_tacks.append(float(rec.get("commanded_tacks", 0)))
        st.maneuver_frac.append(100.0 * float(rec.get("maneuver_frac", math.nan)))
        st.distance_m.append(float(rec.get("distance_m", math.nan)))
        st.mean_vmg_mps.append(float(rec.get("mean_vmg_mps", math.nan)))
    return [by_index[k] for k in sorted(by_index)]


def mark_cell(times_s: Sequence[float], n_ok: int) -> str:
    """A mark's cell: ``not reached`` (no run reached it), ``mean ± sd``, and `` (k/n)`` when k < n did."""
    if not times_s:
        return NOT_REACHED
    cell = fmt_mean_sd(times_s)
    return cell if len(times_s) == n_ok else f"{cell} ({len(times_s)}/{n_ok})"


def table_markdown(exp: Experiment, stats: Sequence[SettingStats], mark_names: Sequence[str],
                   base_name: str) -> str:
    """The whole table.md text."""
    seeds = ", ".join(str(s) for s in exp.seeds)
    lines = [f"# {exp.name}", ""]
    if exp.description:
        lines += [" ".join(exp.description.split()), ""]
    lines += [
        f"Base mission `{base_name}`; {len(exp.seeds)} seed(s) per setting ({seeds}). Mark columns: validation "
        f"time in s, mean ± sd over the runs that reached the mark; `(k/n)`: only k of the n completed runs "
        f"reached it; `{NOT_REACHED}`: none did by the end of the run.",
        "",
    ]
    setting_cols = [exp.label_of(k) for k in exp.keys]
    any_failed = any(st.failed for st in stats)
    head = [*setting_cols, *(f"{n} (s)" for n in mark_names), "success", "tacks (made / commanded)",
            "time tacking or jibing (%)", "distance (m)", "mean VMG (m/s)", *(["failed runs"] if any_failed else [])]
    lines += ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for st in stats:
        vals = []
        for k in exp.keys:
            if k == "case":
                vals.append(st.setting.label)
            else:
                vals.append(format_value(st.setting.values[k]) if k in st.setting.values else "(base)")
        cells = [
            *vals,
            *(mark_cell(t, st.n_ok) if st.n_ok else "-" for t in st.mark_times_s),
            f"{st.n_success}/{st.n_ok}" if st.n_ok else "-",
            f"{fmt_mean_sd(st.tacks)} / {fmt_mean_sd(st.commanded_tacks)}",
            fmt_mean_sd(st.maneuver_frac, 0),
            fmt_mean_sd(st.distance_m, 0),
            fmt_mean_sd(st.mean_vmg_mps, 3),
            *([f"{len(st.failed)}/{st.n_runs}"] if any_failed else []),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    failures = [(rid, err) for st in stats for rid, err in st.failed]
    if failures:
        lines += ["", f"## Failed runs ({len(failures)})", ""]
        lines += [f"- `{rid}`: {err}" for rid, err in failures]
    return "\n".join(lines) + "\n"


def write_table(path: Path, exp: Experiment, stats: Sequence[SettingStats], mark_names: Sequence[str],
                base_name: str) -> None:
    Path(path).write_text(table_markdown(exp, stats, mark_names, base_name))
