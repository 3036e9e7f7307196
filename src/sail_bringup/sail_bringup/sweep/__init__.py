"""Experiment sweeps: a base mission, a grid of overrides and seeds, run in parallel (locally or on Dask).

``sailbot sweep EXPERIMENT.yaml --out DIR [--jobs N] [--executor local|dask] [--scheduler ADDR]``;
from Python::

    from sail_bringup.sweep import SweepOptions, load_experiment, run_sweep
    result = run_sweep(load_experiment("compass_period"), Path("out"), SweepOptions(jobs=2))

Every run goes through the in-process engine into ``DIR/runs/<run_id>/``; the sweep writes
``results.csv``, ``table.md``, ``trajectories.png`` and ``vmg.png``. No rclpy import.
"""

from sail_bringup.sweep.driver import SweepOptions, SweepResult, prepare, run_sweep
from sail_bringup.sweep.errors import SweepError
from sail_bringup.sweep.executors import EXECUTORS, get_executor, run_dask, run_local
from sail_bringup.sweep.experiment import (
    Experiment,
    Setting,
    experiment_from_dict,
    load_experiment,
    parse_seeds,
    with_seeds,
)
from sail_bringup.sweep.plan import RunSpec, expand, validate
from sail_bringup.sweep.runner import RunRecord, run_one

__all__ = [
    "EXECUTORS",
    "Experiment",
    "RunRecord",
    "RunSpec",
    "Setting",
    "SweepError",
    "SweepOptions",
    "SweepResult",
    "expand",
    "experiment_from_dict",
    "get_executor",
    "load_experiment",
    "parse_seeds",
    "prepare",
    "run_dask",
    "run_local",
    "run_one",
    "run_sweep",
    "validate",
    "with_seeds",
]
