"""Keep numba's on-disk kernel cache consistent across the sail_sim kernel modules.

numba's ``cache=True`` revalidates a cached function against its own source file
only. The RK4 kernel inlines the model, wing, hull, heel, sail and wave functions
from other files, so editing, say, ``model.py`` would leave a stale compiled
``rk4_step`` in the cache. :func:`ensure_fresh` hashes the sources of all kernel
modules and, when the hash changed, deletes their cached entries (in
``__pycache__`` or under ``NUMBA_CACHE_DIR``) before anything is loaded.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
from pathlib import Path

KERNEL_MODULES = ("tables", "wing", "hull", "heel", "sail", "waves", "delft", "sailplan", "model", "integrator",
                  "wind", "divergence", "advance", "observables", "vpp/fast", "fields/grid", "vecmath", "vector")
"""Every module with numba kernels (paths below sail_sim, no suffix): numba's own cache checks only a function's
file, not the kernels it inlines from other modules, so a change in any of these drops every cached kernel."""
_HERE = Path(__file__).resolve().parent
_done = False


def sources_digest(src_dir: Path = _HERE) -> str:
    """SHA-1 of the kernel modules' sources in ``src_dir``."""
    h = hashlib.sha1()
    for name in KERNEL_MODULES:
        h.update((src_dir / f"{name}.py").read_bytes())
    return h.hexdigest()


def _cache_dirs(src_dir: Path) -> list[Path]:
    dirs = [src_dir / "__pycache__", src_dir / "vpp" / "__pycache__", src_dir / "fields" / "__pycache__"]
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        root = Path(env)
        dirs += [p for p in root.rglob("*") if p.is_dir() and p.name in ("sail_sim", "__pycache__")]
    return dirs


def refresh(src_dir: Path = _HERE) -> int:
    """Delete the cached kernels of ``src_dir`` if its kernel sources changed; returns how many files went."""
    digest = sources_digest(src_dir)
    stamp = src_dir / "__pycache__" / "sail_sim_kernels.stamp"
    with contextlib.suppress(OSError):
        if stamp.read_text().strip() == digest:
            return 0
    removed = 0
    for d in _cache_dirs(src_dir):
        for name in KERNEL_MODULES:
            for f in d.glob(f"{Path(name).name}.*.nb[ic]"):
                with contextlib.suppress(OSError):
                    f.unlink()
                    removed += 1
    with contextlib.suppress(OSError):
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest)
    return removed


def ensure_fresh() -> None:
    """:func:`refresh` this package once per process, before any kernel is loaded."""
    global _done
    if not _done:
        _done = True
        refresh()
