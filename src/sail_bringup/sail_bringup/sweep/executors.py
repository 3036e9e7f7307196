"""Where a sweep's runs execute: in local processes, or on a Dask distributed cluster.

An executor is a callable ``(fn, payloads, jobs, scheduler) -> iterator of (index, result, error)``
that yields every payload's outcome in completion order: ``result`` is ``fn(payload)``, or ``error``
is the text of what killed it (a dead worker, a lost connection). Executors are registered by name in
:data:`EXECUTORS` (``--executor local|dask``). No rclpy import.

- ``local``: ``--jobs 1`` runs in this process; ``--jobs N`` uses a
  :class:`concurrent.futures.ProcessPoolExecutor` with N ``spawn``-ed processes (no fork of a process
  that may hold threads). When a worker dies without a Python error (a crash, a signal, out of
  memory) the pool breaks and every run in flight is lost: those runs are then retried one per
  process, so that only the run that kills its process is reported failed.
- ``dask``: ``dask.distributed.Client(ADDR)`` on an existing scheduler. The workers must have sailbot
  installed and see the output folder at the same path (a shared file system).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from sail_bringup.sweep.errors import SweepError

Outcome = tuple[int, Any, str | None]
Executor = Callable[[Callable[[Any], Any], Sequence[Any], int, "str | None"], Iterator[Outcome]]

DASK_CONNECT_TIMEOUT_S = 10.0


def run_local(fn: Callable[[Any], Any], payloads: Sequence[Any], jobs: int = 1,
              scheduler: str | None = None) -> Iterator[Outcome]:
    """Run ``fn`` over ``payloads`` here (``jobs == 1``) or in ``jobs`` spawned processes."""
    if scheduler:
        raise SweepError(f"--scheduler {scheduler!r} is only for --executor dask")
    if jobs < 1:
        raise SweepError(f"--jobs {jobs!r} must be an integer >= 1")
    if jobs == 1:
        for i, p in enumerate(payloads):
            yield i, fn(p), None
        return
    pending = dict(enumerate(payloads))
    broken = yield from _pool_round(fn, pending, jobs)
    for i in broken:  # a worker died (os._exit, a signal, out of memory): find the culprit, one run per process
        again = yield from _pool_round(fn, {i: pending[i]}, 1)
        if again:
            yield i, None, ("worker process died while running it (crash, signal or out of memory; "
                            "no Python error to report)")


def _spawn_pool(workers: int) -> cf.ProcessPoolExecutor:
    return cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))


def _pool_round(fn: Callable[[Any], Any], pending: dict[int, Any], jobs: int) -> Iterator[Outcome]:
    """Run ``pending`` in one pool, yielding outcomes; returns the indices lost to a broken pool."""
    pool = _spawn_pool(min(jobs, max(1, len(pending))))
    broken: list[int] = []
    try:
        futures = {pool.submit(fn, p): i for i, p in pending.items()}
        for fut in cf.as_completed(futures):
            exc = fut.exception()
            if isinstance(exc, BrokenProcessPool):
                broken.append(futures[fut])
            elif exc is not None:
                yield futures[fut], None, f"worker failed: {type(exc).__name__}: {exc}"
            else:
                yield futures[fut], fut.result(), None
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    return sorted(broken)


def run_dask(fn: Callable[[Any], Any], payloads: Sequence[Any], jobs: int = 1,
             scheduler: str | None = None) -> Iterator[Outcome]:
    """Run ``fn`` over ``payloads`` on the Dask scheduler at ``scheduler`` (``tcp://host:port``)."""
    if not scheduler:
        raise SweepError("--executor dask needs --scheduler ADDR (e.g. tcp://127.0.0.1:8786)")
    try:
        from dask.distributed import Client, as_completed
    except ImportError as exc:
        raise SweepError(f"--executor dask needs dask[distributed]: {exc}") from None
    try:
        client = Client(scheduler, timeout=DASK_CONNECT_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise SweepError(f"--scheduler {scheduler!r}: cannot connect to a Dask scheduler within "
                         f"{DASK_CONNECT_TIMEOUT_S:g} s: {exc}") from None
    try:
        keys = [f"sailbot-sweep-{i}-{id(payloads)}" for i in range(len(payloads))]
        futures = client.map(fn, payloads, key=keys, pure=False, retries=0)
        index = {f.key: i for f, i in zip(futures, range(len(futures)), strict=True)}
        try:
            with client.as_current():
                for fut in as_completed(futures):
                    i = index[fut.key]
                    if fut.status == "finished":
                        yield i, fut.result(), None
                    elif fut.status == "cancelled":
                        yield i, None, "dask task cancelled (scheduler or worker lost?)"
                    else:
                        exc = fut.exception()
                        yield i, None, f"dask task {fut.status}: {type(exc).__name__}: {exc}"
        finally:
            client.cancel(futures)
    finally:
        client.close()


EXECUTORS: dict[str, Executor] = {"local": run_local, "dask": run_dask}
"""Executor name -> function (``sailbot sweep --executor NAME``)."""


def get_executor(name: str) -> Executor:
    try:
        return EXECUTORS[name]
    except KeyError:
        raise SweepError(f"--executor {name!r} is unknown; allowed: {', '.join(EXECUTORS)}") from None
