"""Where a sweep's runs execute: in local processes, or on a Dask distributed cluster.

An executor is a callable ``(fn, payloads, jobs, scheduler) -> iterator of (index, result, error)``
that yields every payload's outcome in completion order: ``result`` is ``fn(payload)``, or ``error``
is the text of what killed it (a dead worker, a lost connection). Executors are registered by name in
:data:`EXECUTORS` (``--executor local|dask``). No rclpy import.

- ``local``: ``--jobs 1`` runs in this process; ``--jobs N`` uses a
  :class:`concurrent.futures.ProcessPoolExecutor` with N ``spawn``-ed processes (no fork of a process
  that may hold threads). The pool stays alive for the rest of this process (:func:`worker_pool`): a
  second sweep (a second batch of an optimiser or a calibration) reuses its workers, whose imports
  and loaded numba kernels are already paid; :func:`shutdown_pools` ends them (also at exit). When a
  worker dies without a Python error (a crash, a signal, out of memory) the pool breaks and every run
  in flight is lost: those runs are then retried one per process, so that only the run that kills its
  process is reported failed.
- ``dask``: ``dask.distributed.Client(ADDR)`` on an existing scheduler. The workers must have sailbot
  installed and see the output folder at the same path (a shared file system).
"""

from __future__ import annotations

import atexit
import concurrent.futures as cf
import multiprocessing
import sys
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
        again = yield from _pool_round(fn, {i: pending[i]}, 1, keep=False)
        if again:
            yield i, None, ("worker process died while running it (crash, signal or out of memory; "
                            "no Python error to report)")


def _spawn_pool(workers: int) -> cf.ProcessPoolExecutor:
    return cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))


_POOLS: dict[tuple[int, tuple[str, ...]], cf.ProcessPoolExecutor] = {}


def worker_pool(workers: int) -> cf.ProcessPoolExecutor:
    """The live pool of ``workers`` spawned processes, created on first use and kept for later batches.

    Spawned workers import with the ``sys.path`` of their start, so a changed ``sys.path`` (or another
    size) gets a new pool; only one is kept.
    """
    key = (workers, tuple(sys.path))
    pool = _POOLS.get(key)
    if pool is None:
        shutdown_pools()
        pool = _POOLS[key] = _spawn_pool(workers)
    return pool


def shutdown_pools() -> None:
    """End every kept worker pool (their processes exit); the next batch spawns new ones."""
    while _POOLS:
        _, pool = _POOLS.popitem()
        pool.shutdown(wait=True, cancel_futures=True)


atexit.register(shutdown_pools)


def _pool_round(fn: Callable[[Any], Any], pending: dict[int, Any], jobs: int, keep: bool = True
                ) -> Iterator[Outcome]:
    """Run ``pending`` in a pool, yielding outcomes; returns the indices lost to a broken pool.

    With ``keep`` the pool is :func:`worker_pool` (left alive unless it broke), else a private one.
    """
    pool = worker_pool(jobs) if keep else _spawn_pool(min(jobs, max(1, len(pending))))
    broken: list[int] = []
    finished = False
    try:
        futures: dict[cf.Future[Any], int] = {}
        for i, p in pending.items():
            try:
                futures[pool.submit(fn, p)] = i
            except BrokenProcessPool:  # a worker died before the round was all submitted: these are lost too
                broken.append(i)
        for fut in cf.as_completed(futures):
            exc = fut.exception()
            if isinstance(exc, BrokenProcessPool):
                broken.append(futures[fut])
            elif exc is not None:
                yield futures[fut], None, f"worker failed: {type(exc).__name__}: {exc}"
            else:
                yield futures[fut], fut.result(), None
        finished = True
    finally:
        if broken or not keep or not finished:  # broken, private, or abandoned with runs in flight
            _drop(pool)
    return sorted(broken)


def _drop(pool: cf.ProcessPoolExecutor) -> None:
    for k, p in list(_POOLS.items()):
        if p is pool:
            del _POOLS[k]
    pool.shutdown(wait=True, cancel_futures=True)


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
