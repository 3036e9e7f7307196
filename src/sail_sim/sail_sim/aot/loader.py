"""Find the ahead-of-time build of the kernels and route a kernel's calls to it (imports no numba).

The build (:mod:`sail_sim.aot.build`) leaves two files in this folder: the extension module
``_kernels*.so`` and ``manifest.json``. The manifest names the sources' digest
(:func:`sail_sim.kernel_cache.sources_digest`), the recipe's (:func:`recipe_digest`), the Python, NumPy
and CPU it was built for (:func:`build_identity`), and for each kernel (``module:function``) the
exported functions with their argument types. The build is used only when all of that matches this
process; otherwise every kernel runs through numba's JIT and :func:`status` says why.

An exported function trusts its arguments (numba's AOT wrappers do not check types: a wrong
one reads garbage or crashes). So :func:`entry` puts a guard in front: the exact argument types of
the export (``float``/``numpy.float64`` for a float64, ``int``/``numpy.int64`` for an int64, ``bool``;
for an array the ``numpy.ndarray`` type itself, its ndim, dtype, and the contiguity, alignment and
writeability it was built for). A call that fails the guard goes to numba's dispatcher, which types it
and compiles as ever.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import platform
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from sail_sim import jit, kernel_cache

HERE = Path(__file__).resolve().parent
MANIFEST = HERE / "manifest.json"
MODULE = "sail_sim.aot._kernels"
FORMAT = "sailbot-aot/1"

# numpy's array flag bits (ndarray.flags.num)
_C, _F, _ALIGNED, _WRITEABLE = 0x1, 0x2, 0x100, 0x400

_state: dict[str, Any] = {}


def recipe_digest() -> str:
    """SHA-1 of what makes a build from the kernels: :mod:`sail_sim.jit` and the build and its workload."""
    h = hashlib.sha1()
    for path in (HERE.parent / "jit.py", HERE / "build.py", HERE / "workload.py"):
        h.update(path.read_bytes())
    return h.hexdigest()


def cpu_identity() -> str:
    """The CPU the build is compiled for (``host``, as numba's JIT): model name and ISA flags, hashed."""
    try:
        lines = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        return platform.processor() or platform.machine()
    model = next((ln for ln in lines if ln.startswith("model name")), "")
    flags = next((ln for ln in lines if ln.startswith("flags")), "")
    return f"{model.partition(':')[2].strip()} / flags sha1 {hashlib.sha1(flags.encode()).hexdigest()[:12]}"


def build_identity() -> dict[str, str]:
    """What a build must match: the kernels' and the recipe's digests, Python and NumPy versions, the CPU."""
    return {
        "digest": kernel_cache.sources_digest(),
        "recipe": recipe_digest(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "machine": platform.machine(),
        "cpu": cpu_identity(),
    }


def _load() -> tuple[Any, dict[str, Any]] | None:
    if "result" in _state:
        return _state["result"]  # type: ignore[no-any-return]
    _state["result"] = None
    if not jit.aot_wanted():
        _state["reason"] = f"{jit.AOT_ENV}=0: every kernel through numba's JIT"
        return None
    found, _state["reason"] = _find()
    _state["result"] = found
    return found


def is_fresh() -> tuple[bool, str]:
    """(whether the build in place matches this checkout and imports, why), whatever :data:`jit.AOT_ENV` says."""
    found, reason = _find()
    return found is not None, reason


def _find() -> tuple[tuple[Any, dict[str, Any]] | None, str]:
    try:
        manifest = json.loads(MANIFEST.read_text())
    except FileNotFoundError:
        return None, f"no ahead-of-time build ({MANIFEST} missing; `make setup` builds it)"
    except (OSError, ValueError) as exc:
        return None, f"{MANIFEST}: unreadable ({exc})"
    if manifest.get("format") != FORMAT:
        return None, f"{MANIFEST}: format {manifest.get('format')!r}, this code reads {FORMAT!r}"
    want = build_identity()
    for key, value in want.items():
        if manifest.get(key) != value:
            return None, (f"ahead-of-time build is stale: its {key} is {manifest.get(key)!r}, "
                          f"this checkout's is {value!r} (`make setup` rebuilds it)")
    try:
        mod = importlib.import_module(MODULE)
    except ImportError as exc:
        return None, f"{MODULE} does not import: {exc}"
    return (mod, manifest), f"ahead-of-time build in use ({len(manifest['exports'])} kernels, {mod.__file__})"


def status() -> str:
    """One line: whether the ahead-of-time build is in use, and if not, why."""
    _load()
    return str(_state["reason"])


def in_use() -> bool:
    """True when this process routes kernel calls to the ahead-of-time build."""
    return _load() is not None


def covered(key: str) -> bool:
    """True when the build exports the kernel ``module:function``."""
    loaded = _load()
    return loaded is not None and key in loaded[1]["exports"]


def entry(kernel: jit.Kernel) -> Callable[..., Any] | None:
    """The guarded call of ``kernel``'s exports, or None when the build does not serve it."""
    loaded = _load()
    if loaded is None:
        return None
    mod, manifest = loaded
    exports = manifest["exports"].get(kernel.key)
    if not exports:
        return None
    return _guarded(kernel, [(getattr(mod, e["name"]), e["args"]) for e in exports])


def _arg_test(i: int, spec: list[Any]) -> str:
    a = f"a{i}"
    kind = spec[0]
    if kind == "f8":
        return f"(type({a}) is _float or type({a}) is _f64)"
    if kind == "i8":
        return f"(type({a}) is _int or type({a}) is _i64)"
    if kind == "b1":
        return f"(type({a}) is _bool or type({a}) is _npbool)"
    _, ndim, dtype, layout, readonly = spec
    need = _ALIGNED | {"C": _C, "F": _F, "A": 0}[layout] | (0 if readonly else _WRITEABLE)
    return (f"(type({a}) is _ndarray and {a}.ndim == {ndim} and {a}.dtype is _dt_{dtype} "
            f"and ({a}.flags.num & {need}) == {need})")


def _guarded(kernel: jit.Kernel, exports: list[tuple[Callable[..., Any], list[list[Any]]]]) -> Callable[..., Any]:
    ns: dict[str, Any] = {"_float": float, "_f64": np.float64, "_int": int, "_i64": np.int64, "_bool": bool,
                          "_npbool": np.bool_, "_ndarray": np.ndarray, "_jit": kernel._jit_call}
    lines = ["def call(*args):", "    n = len(args)"]
    for k, (fn, specs) in enumerate(exports):
        ns[f"_x{k}"] = fn
        for spec in specs:
            if spec[0] == "arr":
                ns[f"_dt_{spec[2]}"] = np.dtype(spec[2])
        names = ", ".join(f"a{i}" for i in range(len(specs)))
        tests = " and ".join(_arg_test(i, s) for i, s in enumerate(specs)) or "True"
        lines += [f"    if n == {len(specs)}:"]
        if specs:
            lines += [f"        {names}{',' if len(specs) == 1 else ''} = args"]
        lines += [f"        if {tests}:", f"            return _x{k}(*args)"]
    lines.append("    return _jit(*args)")
    exec(compile("\n".join(lines), f"<aot guard {kernel.key}>", "exec"), ns)
    call: Callable[..., Any] = ns["call"]
    call.__doc__ = f"{kernel.key}: the ahead-of-time export when the argument types match, else numba's JIT"
    return call


def reset_for_tests() -> None:
    """Forget what :func:`_load` found (tests that point the loader elsewhere)."""
    _state.clear()


