"""Sweep figures: the trajectories overlaid per setting (paper 2 figs. 6 and 8) and the VMG over time
(fig. 7), from the decimated tracks the runs return. Matplotlib (Agg) is imported only when plotting.
Map frame ENU, metres; VMG towards the active mark, m/s. No rclpy import.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from sail_bringup.sweep.plan import RunSpec
from sail_bringup.sweep.runner import RunRecord

VMG_GRID_STEP_S = 5.0
VMG_SMOOTH_S = 60.0


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> None:
    """Save as a 256-colour optimised PNG (a third of the size of matplotlib's RGBA file, same look)."""
    import io

    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    buf.seek(0)
    with Image.open(buf) as im:
        im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(path, optimize=True)


def _groups(runs: Sequence[RunSpec], records: Mapping[str, RunRecord]) -> list[tuple[str, list[RunRecord]]]:
    """(setting label, its completed records with a track), in grid order."""
    out: dict[int, tuple[str, list[RunRecord]]] = {}
    for spec in sorted(runs, key=lambda r: r.run_id):
        _, recs = out.setdefault(spec.setting.index, (spec.setting.label, []))
        rec = records[spec.run_id]
        if rec.get("status") == "ok" and rec.get("track", {}).get("t_s"):
            recs.append(rec)
    return [out[k] for k in sorted(out)]


def plot_trajectories(path: Path, runs: Sequence[RunSpec], records: Mapping[str, RunRecord],
                      marks: Sequence[tuple[str, float, float, float]], start_enu_m: tuple[float, float],
                      title: str, dpi: int = 72) -> None:
    """One panel per setting with the tracks of all its seeds overlaid, the marks and their radii
    (shared axes, so the panels compare); a dot where a run ended."""
    plt = _plt()
    groups = _groups(runs, records)
    ncols = min(3, max(1, len(groups)))
    nrows = math.ceil(len(groups) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols, 3.9 * nrows + 0.4), dpi=dpi, sharex=True,
                             sharey=True, squeeze=False)
    cmap = plt.get_cmap("tab10")
    for k, ax in enumerate(axes.flat):
        if k >= len(groups):
            ax.set_visible(False)
            continue
        label, recs = groups[k]
        color = cmap(k % 10)
        for rec in recs:
            tr = rec["track"]
            ax.plot(tr["east_m"], tr["north_m"], "-", color=color, lw=0.8, alpha=0.6)
            ax.plot(tr["east_m"][-1:], tr["north_m"][-1:], ".", color=color, ms=4)
        ax.plot([start_enu_m[0]], [start_enu_m[1]], "o", color="black", ms=4)
        for name, e, n, r in marks:
            ax.add_patch(plt.Circle((e, n), r, fill=False, color="tab:red", lw=1.0))
            ax.annotate(name, (e, n), textcoords="offset points", xytext=(5, 5), color="tab:red", fontsize=8)
        ax.set_title(f"{label} ({len(recs)} runs)", fontsize=9)
        ax.set_aspect("equal", adjustable="box")
        ax.grid(True, alpha=0.3)
        ax.tick_params(labelsize=7)
    for k, ax in enumerate(axes.flat):
        if k < len(groups) and k + ncols >= len(groups):  # the lowest visible panel of its column
            ax.xaxis.set_tick_params(labelbottom=True)
            ax.set_xlabel("east (m)", fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("north (m)", fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)


def vmg_on_grid(recs: Sequence[RunRecord], step_s: float = VMG_GRID_STEP_S,
                smooth_s: float = VMG_SMOOTH_S) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t_s, mean, sd, n): each run's VMG resampled every ``step_s``, smoothed by a ``smooth_s`` moving
    average, then the mean and sd over the runs still sailing at each time (``n`` of them)."""
    t_end = max((rec["track"]["t_s"][-1] for rec in recs), default=0.0)
    t = np.arange(0.0, t_end + step_s / 2, step_s)
    grid = np.full((len(recs), len(t)), np.nan)
    w = max(1, round(smooth_s / step_s))
    kernel = np.ones(w) / w
    for i, rec in enumerate(recs):
        ts, v = np.asarray(rec["track"]["t_s"]), np.asarray(rec["track"]["vmg_mps"])
        ok = np.isfinite(v)
        if ok.sum() < 2:
            continue
        inside = (t >= ts[ok][0]) & (t <= ts[ok][-1])
        y = np.interp(t[inside], ts[ok], v[ok])
        if len(y) >= w:
            pad = np.pad(y, (w // 2, w - 1 - w // 2), mode="edge")
            y = np.convolve(pad, kernel, mode="valid")
        grid[i, inside] = y
    n = np.sum(np.isfinite(grid), axis=0)
    with warnings.catch_warnings():  # all-nan columns (no run at that time) give nan, silently
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(grid, axis=0)
        sd = np.where(n > 1, np.nanstd(grid, axis=0, ddof=1), 0.0)
    return t, mean, sd, n


def plot_vmg(path: Path, runs: Sequence[RunSpec], records: Mapping[str, RunRecord], title: str,
             mean_marks_s: Mapping[str, Sequence[float]] | None = None, dpi: int = 80) -> None:
    """Mean VMG towards the active mark over time per setting (± sd band over the seeds)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9.0, 4.5), dpi=dpi)
    cmap = plt.get_cmap("tab10")
    for k, (label, recs) in enumerate(_groups(runs, records)):
        if not recs:
            continue
        color = cmap(k % 10)
        t, mean, sd, _ = vmg_on_grid(recs)
        ax.plot(t, mean, "-", color=color, lw=1.3, label=f"{label} (mean of {len(recs)})")
        if len(recs) > 1:
            ax.fill_between(t, mean - sd, mean + sd, color=color, alpha=0.15, lw=0)
        for tm in (mean_marks_s or {}).get(label, []):
            if math.isfinite(tm):
                ax.axvline(tm, color=color, ls="--", lw=0.8)
    ax.axhline(0.0, color="black", lw=0.5)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(f"VMG to the active mark (m/s, {VMG_SMOOTH_S:.0f} s mean)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)
