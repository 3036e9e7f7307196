"""Run a whole sweep: expand and validate every run first, execute, then write the outputs.

Output folder layout::

    DIR/experiment.yaml   the experiment as run (resolved seeds and settings, no absolute paths)
    DIR/results.csv       one row per run (byte-identical for the same experiment and seeds)
    DIR/table.md          the paper's layout, mean ± sd over the seeds
    DIR/trajectories.png  tracks overlaid per setting;  DIR/vmg.png  VMG over time per setting
    DIR/runs/<run_id>/    the engine's outputs of each run, and its mission.yaml

No rclpy import.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from sail_bringup.sweep.errors import SweepError
from sail_bringup.sweep.executors import get_executor
from sail_bringup.sweep.experiment import Experiment
from sail_bringup.sweep.plan import RunSpec, expand, validate
from sail_bringup.sweep.results import write_results_csv
from sail_bringup.sweep.runner import RunRecord, failed_record, make_payload, run_one
from sail_bringup.sweep.table import SettingStats, summarise, write_table


@dataclass
class SweepOptions:
    """How to run a sweep (what to run is the :class:`Experiment`)."""

    jobs: int = 1
    """Parallel processes of the local executor."""
    executor: str = "local"
    """``local`` or ``dask`` (see :mod:`sail_bringup.sweep.executors`)."""
    scheduler: str | None = None
    """Dask scheduler address, e.g. ``tcp://127.0.0.1:8786``."""
    overrides: Sequence[str] = ()
    """Extra ``key=value`` overrides for every run (``--set``), applied before the grid."""
    engine: str = "inprocess"
    """Engine name or ``module:function`` (tests give a stand-in)."""
    run_plots: bool = False
    """Let the engine write track.png and vmg.png in every run folder (slower)."""
    plots: bool = True
    """Write the sweep's trajectories.png and vmg.png."""
    progress: bool = True
    """tqdm progress bar over the runs, on stderr."""
    check_external: bool = True
    """Validate the boat, environment and pilot sections of every run before starting."""
    run_fn: Callable[[Any], RunRecord] = field(default=run_one)
    """The per-run function (a picklable top-level function)."""


@dataclass
class SweepResult:
    """What a sweep produced."""

    out_dir: Path
    runs: list[RunSpec]
    records: dict[str, RunRecord]
    stats: list[SettingStats]
    wall_time_s: float
    files: dict[str, Path]

    @property
    def n_failed(self) -> int:
        return sum(r.get("status") != "ok" for r in self.records.values())


def prepare(exp: Experiment, options: SweepOptions) -> tuple[list[RunSpec], list[Any]]:
    """Expand and validate every run (raises :class:`SweepError` before anything runs)."""
    get_executor(options.executor)
    if options.executor == "local" and options.jobs < 1:
        raise SweepError(f"--jobs {options.jobs!r} must be an integer >= 1")
    if options.executor == "local" and options.scheduler:
        raise SweepError(f"--scheduler {options.scheduler!r} is only for --executor dask")
    if options.executor == "dask" and not options.scheduler:
        raise SweepError("--executor dask needs --scheduler ADDR (e.g. tcp://127.0.0.1:8786)")
    runs = expand(exp, options.overrides)
    missions = validate(runs, check_external=options.check_external)
    return runs, missions


def run_sweep(exp: Experiment, out_dir: Path, options: SweepOptions | None = None) -> SweepResult:
    """Validate, run every run of ``exp`` into ``out_dir`` and write results.csv, table.md and the plots."""
    options = options or SweepOptions()
    runs, missions = prepare(exp, options)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    _write_experiment(out_dir / "experiment.yaml", exp, runs, options)
    payloads = [make_payload(r.run_id, r.mission, r.source, out_dir / "runs" / r.run_id, engine=options.engine,
                             plots=options.run_plots) for r in runs]
    executor = get_executor(options.executor)
    records: dict[str, RunRecord] = {}
    t0 = time.perf_counter()
    from tqdm import tqdm

    with tqdm(total=len(runs), desc=exp.name, unit="run", file=sys.stderr, disable=not options.progress,
              dynamic_ncols=True) as bar:
        for i, rec, err in executor(options.run_fn, payloads, options.jobs, options.scheduler):
            rid = runs[i].run_id
            records[rid] = rec if err is None else failed_record(rid, err)
            bar.update(1)
            failed = sum(r.get("status") != "ok" for r in records.values())
            if failed:
                bar.set_postfix(failed=failed)
    wall = time.perf_counter() - t0
    for r in runs:  # a run an executor never reported (should not happen) is a failure, not a gap
        records.setdefault(r.run_id, failed_record(r.run_id, "no result from the executor"))
    m0 = missions[0]
    n_marks = len(m0.waypoints)
    names = [w.name for w in m0.waypoints]
    files = {"experiment": out_dir / "experiment.yaml", "results": out_dir / "results.csv",
             "table": out_dir / "table.md"}
    scrub = [str(out_dir.resolve()), str(out_dir), os.getcwd()]
    write_results_csv(files["results"], exp, runs, records, n_marks, scrub)
    stats = summarise(runs, records, n_marks)
    base_name = Path(runs[0].source).stem
    write_table(files["table"], exp, stats, names, base_name)
    if options.plots:
        from sail_bringup.sweep.plots import plot_trajectories, plot_vmg

        files["trajectories"] = out_dir / "trajectories.png"
        files["vmg"] = out_dir / "vmg.png"
        marks = [(w.name, w.east_m, w.north_m, w.radius_m) for w in m0.waypoints]
        title = f"{exp.name}: {len(exp.settings)} settings x {len(exp.seeds)} seeds ({base_name})"
        plot_trajectories(files["trajectories"], runs, records, marks, (m0.start.east_m, m0.start.north_m), title)
        mean_marks = {st.setting.label: [sum(t) / len(t) for t in st.mark_times_s if t] for st in stats}
        plot_vmg(files["vmg"], runs, records, title, mean_marks)
    return SweepResult(out_dir, runs, records, stats, wall, files)


def code_version() -> str:
    """``git describe --always --dirty`` of the sailbot checkout these modules run from, else ``unknown``
    (written to experiment.yaml, so that a result can be traced to the code that made it)."""
    import subprocess

    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty"], cwd=Path(__file__).resolve().parent,
                             capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() or "unknown"


def _write_experiment(path: Path, exp: Experiment, runs: Sequence[RunSpec], options: SweepOptions) -> None:
    doc = {
        "code_version": code_version(),
        "name": exp.name,
        "description": exp.description,
        "base_mission": Path(exp.base_mission).name,
        "set": dict(exp.common),
        "extra_overrides": list(options.overrides),
        "seeds": list(exp.seeds),
        "settings": [{"index": s.index, "label": s.label, "set": dict(s.values)} for s in exp.settings],
        "runs": {r.run_id: {"setting": r.setting.index, "seed": r.seed} for r in runs},
    }
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
