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

KERNEL_MODULES = ("wing", "hull", "heel", "sail", "waves", "model", "integrator")
_HERE = Path(__file__).resolve().parent
_done = False


def sources_digest() -> str:
    """SHA-1 of the kernel modules' sources."""
    h = hashlib.sha1()
    for name in KERNEL_MODULES:
        h.update((_HERE / f"{name}.py").read_bytes())
    return h.hexdigest()


def _cache_dirs() -> list[Path]:
    dirs = [_HERE / "__pycache__"]
    env = os.environ.get("NUMBA_CACHE_DIR")
    if env:
        root = Path(env)
        dirs += [p for p in root.rglob("*") if p.is_dir() and p.name in ("sail_sim", "__pycache__")]
    return dirs


def ensure_fresh() -> None:
    """Drop every cached sail_sim kernel if any kernel module's source changed since it was cached."""
    global _done
    if _done:
        return
    _done = True
    digest = sources_digest()
    stamp = _HERE / "__pycache__" / "sail_sim_kernels.stamp"
    with contextlib.suppress(OSError):
        if stamp.read_text().strip() == digest:
            return
    for d in _cache_dirs():
        for name in KERNEL_MODULES:
            for f in d.glob(f"{name}.*.nb[ic]"):
                with contextlib.suppress(OSError):
                    f.unlink()
    with contextlib.suppress(OSError):
        stamp.parent.mkdir(parents=True, exist_ok=True)
        stamp.write_text(digest)
