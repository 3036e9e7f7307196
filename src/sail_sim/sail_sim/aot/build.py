"""``python -m sail_sim.aot.build``: compile the physics kernels ahead of time (numba.pycc) for fast start-up.

1. import every kernel module;
2. run :func:`sail_sim.aot.workload.run` with the kernels as plain Python (:func:`sail_sim.jit.start_recording`)
   and record the argument types of each kernel's calls from Python;
3. export each (kernel, argument types) pair from one extension module, ``sail_sim/aot/_kernels*.so``,
   compiled from the same Python source by the same numba front end as the JIT;
4. write ``manifest.json``: the identity the build must match (:func:`sail_sim.aot.loader.build_identity`)
   and the exports with their argument types, which the loader's guards check on every call.

The module and the manifest are replaced only once both are complete (a failed build leaves the
previous one, or none). ``--check`` only reports whether the build in place is fresh. ``make setup``
runs it; after editing a kernel module, the build is stale and every kernel runs through numba's JIT
until it is rebuilt (``make setup`` does that too).

``numba.pycc`` is marked "pending deprecation" in numba 0.68 (constraints.txt pins 0.68.1). When a numba
without it comes, the loader finds no build and everything runs through the JIT as before: slower to
start, same results.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from sail_sim.aot import loader

SO_GLOB = "_kernels*.so"


def arg_spec(t: Any) -> list[Any] | None:
    """The loader's guard for one numba argument type, or None when the guard cannot check that type."""
    from numba import types

    if t == types.float64:
        return ["f8"]
    if t == types.int64:
        return ["i8"]
    if t == types.boolean:
        return ["b1"]
    if isinstance(t, types.Array) and t.aligned and str(t.dtype) in ("float64", "int64", "bool"):
        return ["arr", t.ndim, str(t.dtype), t.layout, not t.mutable]
    return None


def record() -> dict[str, dict[tuple[Any, ...], int]]:
    """Import the kernel modules and run the workload, recording the kernels' argument types."""
    from sail_sim import jit, kernel_cache
    from sail_sim.aot import workload

    for name in kernel_cache.KERNEL_MODULES:
        importlib.import_module("sail_sim." + name.replace("/", "."))
    jit.start_recording()
    try:
        workload.run()
    finally:
        seen = jit.stop_recording()
    return seen


def merge_mutability(sigs: dict[tuple[Any, ...], int]) -> dict[tuple[Any, ...], int]:
    """Signatures that differ only in which arrays are read-only, as one: read-only wherever one had it.

    The JIT compiled each recorded signature, so an array read-only in one of them is never written, and
    an export that takes it read-only accepts a writeable one too (the guard lets it through).
    """
    from numba import types

    def strip(sig: tuple[Any, ...]) -> tuple[Any, ...]:
        return tuple(t.copy(readonly=False) if isinstance(t, types.Array) else t for t in sig)

    merged: dict[tuple[Any, ...], tuple[list[Any], int]] = {}
    for sig, count in sigs.items():
        key = strip(sig)
        if key in merged:
            old, n = merged[key]
            merged[key] = ([o if o == t else t.copy(readonly=True) for o, t in zip(old, sig, strict=True)], n + count)
        else:
            merged[key] = (list(sig), count)
    return {tuple(ts): n for ts, n in merged.values()}


def compile_module(seen: dict[str, dict[tuple[Any, ...], int]], out_dir: Path,
                   log: Any = print) -> dict[str, list[dict[str, Any]]]:
    """Export every recorded (kernel, argument types) from ``out_dir/_kernels*.so``; returns the manifest's exports."""
    from numba.pycc import CC  # type: ignore[attr-defined]

    from sail_sim import jit

    cc = CC("_kernels")  # type: ignore[no-untyped-call]
    cc.output_dir = str(out_dir)
    cc.verbose = False
    cc.target_cpu = "host"  # as numba's JIT: this CPU's instructions (the manifest names it; another CPU rebuilds)
    exports: dict[str, list[dict[str, Any]]] = {}
    kernels = {k.key: k for k in jit.registry()}
    for key in sorted(seen):
        k = kernels[key]
        # most frequent first: the guard tries them in this order
        for j, (argtypes, _count) in enumerate(sorted(merge_mutability(seen[key]).items(), key=lambda kv: -kv[1])):
            specs = [arg_spec(t) for t in argtypes]
            if any(s is None for s in specs):
                log(f"  {key}{argtypes}: not exported (an argument type the guard cannot check)")
                continue
            name = f"{key.replace('.', '_').replace(':', '__')}__{j}"
            # the twin numba compiles (its globals hold dispatchers, so inline="always" inlines); the return
            # type is inferred, as the JIT does
            cc.export(name, tuple(argtypes))(k.dispatcher.py_func)  # type: ignore[no-untyped-call]
            exports.setdefault(key, []).append({"name": name, "args": specs})
    with _gil_released_for({k.dispatcher.py_func for k in kernels.values() if k.options.get("nogil")}):
        cc.compile()
    return exports


@contextlib.contextmanager
def _gil_released_for(functions: set[Any]) -> Iterator[None]:
    """While ``numba.pycc`` compiles, the exports of ``functions`` (kernels with ``nogil=True``) release the GIL.

    pycc compiles every export with one set of flags and has no ``nogil`` option; its Python wrapper
    releases the GIL when the flags' ``release_gil`` is set, as numba's JIT does for ``nogil=True``. So
    its ``compile_extra`` sees a copy of the flags with ``release_gil`` set for these functions only.
    """
    pycc_compiler: Any = importlib.import_module("numba.pycc.compiler")
    original = pycc_compiler.compile_extra

    def compile_extra(typingctx: Any, targetctx: Any, func: Any, args: Any, return_type: Any, flags: Any,
                      locals: Any, **kws: Any) -> Any:
        if func in functions:
            flags = flags.copy()
            flags.release_gil = True
        return original(typingctx, targetctx, func, args, return_type, flags, locals, **kws)

    pycc_compiler.compile_extra = compile_extra
    try:
        yield
    finally:
        pycc_compiler.compile_extra = original


def build(dest: Path = loader.HERE, log: Any = print) -> Path:
    """Record, compile and install the build in ``dest``; returns the manifest's path."""
    t0 = time.perf_counter()
    seen = record()
    n_sigs = sum(len(v) for v in seen.values())
    log(f"sail_sim.aot: {len(seen)} kernels called from Python, {n_sigs} argument-type signatures "
        f"(recorded in {time.perf_counter() - t0:.1f} s); compiling")
    with tempfile.TemporaryDirectory(prefix="sailbot-aot-") as tmp:
        exports = compile_module(seen, Path(tmp), log)
        built = sorted(Path(tmp).glob(SO_GLOB))
        if len(built) != 1:
            raise RuntimeError(f"numba.pycc left {len(built)} modules in {tmp}, expected one {SO_GLOB}")
        manifest = {"format": loader.FORMAT, **loader.build_identity(), "exports": exports}
        for old in dest.glob(SO_GLOB):
            old.unlink()
        (dest / loader.MANIFEST.name).unlink(missing_ok=True)  # no manifest before its module is in place
        so = dest / built[0].name
        shutil.copyfile(built[0], so.with_suffix(".tmp"))
        os.replace(so.with_suffix(".tmp"), so)
        tmp_manifest = dest / (loader.MANIFEST.name + ".tmp")
        tmp_manifest.write_text(json.dumps(manifest, indent=1) + "\n")
        os.replace(tmp_manifest, dest / loader.MANIFEST.name)
    log(f"sail_sim.aot: {sum(len(v) for v in exports.values())} exports of {len(exports)} kernels in {so.name} "
        f"({so.stat().st_size / 1e6:.1f} MB), {time.perf_counter() - t0:.0f} s in all")
    return dest / loader.MANIFEST.name


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sail_sim.aot.build", description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only say whether the build in place is fresh (exit 1 if not)")
    ap.add_argument("--force", action="store_true", help="rebuild even when the build in place is fresh")
    args = ap.parse_args(argv)
    fresh, why = loader.is_fresh()  # whatever SAILBOT_AOT says: it only decides whether a run uses the build
    if fresh and not args.force:
        print(f"sail_sim.aot: up to date ({why})")
        if not args.check:
            os.utime(loader.MANIFEST)  # make's target: newer than the sources it was checked against
        return 0
    if args.check:
        print(f"sail_sim.aot: {why}")
        return 1
    build()
    return 0


if __name__ == "__main__":
    sys.exit(main())
