"""sail_sim.jit and sail_sim.aot: the ahead-of-time build serves exactly the calls it was built for, with the
JIT's bits, and anything else goes to numba's JIT."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sail_sim import jit, kernel_cache
from sail_sim.aot import loader
from sail_sim.divergence import BOUNDS, first_out_of_bounds
from sail_sim.model import NX

F8 = ["f8"]
I8 = ["i8"]


def _arr(ndim: int, dtype: str = "float64", layout: str = "C", readonly: bool = False) -> list[Any]:
    return ["arr", ndim, dtype, layout, readonly]


class _Probe(jit.Kernel):
    """A kernel whose JIT path and export only say which of them a call reached."""

    def _jit_call(self, *args: Any) -> Any:
        return "jit"


def _probe(specs: list[list[Any]]) -> Any:
    k = _Probe(lambda *a: None, {})
    return loader._guarded(k, [(lambda *a: "aot", specs)])


def test_guard_serves_only_the_exact_types_of_the_export() -> None:
    call = _probe([I8, F8, _arr(2), _arr(1, layout="A")])
    a2 = np.zeros((3, 4))
    a1 = np.zeros(5)
    assert call(3, 0.5, a2, a1) == "aot"
    assert call(np.int64(3), np.float64(0.5), a2, a1[::2]) == "aot"  # layout A takes strided views
    refused = {
        "int where float64": (3, 1, a2, a1),
        "float where int64": (3.0, 0.5, a2, a1),
        "bool where int64": (True, 0.5, a2, a1),
        "float32 scalar": (3, np.float32(0.5), a2, a1),
        "1-d where 2-d": (3, 0.5, a1, a1),
        "int64 array": (3, 0.5, np.zeros((3, 4), dtype=np.int64), a1),
        "float32 array": (3, 0.5, np.zeros((3, 4), dtype=np.float32), a1),
        "not C-contiguous": (3, 0.5, a2[:, ::2], a1),
        "Fortran order": (3, 0.5, np.asfortranarray(a2), a1),
        "read-only": (3, 0.5, np.frombuffer(bytes(96)).reshape(3, 4), a1),
        "ndarray subclass": (3, 0.5, np.ma.zeros((3, 4)), a1),
        "list": (3, 0.5, [[0.0] * 4] * 3, a1),
        "scalar where array": (3, 0.5, 1.0, a1),
        "too few arguments": (3, 0.5, a2),
        "too many arguments": (3, 0.5, a2, a1, a1),
    }
    for why, args in refused.items():
        assert call(*args) == "jit", why


def test_guard_tries_each_export_in_turn_and_read_only_exports_take_any_array() -> None:
    k = _Probe(lambda *a: None, {})
    call = loader._guarded(k, [(lambda *a: "first", [_arr(1, readonly=True)]), (lambda *a: "second", [F8])])
    assert call(np.frombuffer(bytes(16))) == "first"
    assert call(np.zeros(2)) == "first"
    assert call(1.5) == "second"
    assert call("x") == "jit"


def test_keywords_go_to_numba() -> None:
    s = np.zeros((2, NX))
    assert first_out_of_bounds(s, bounds=BOUNDS) == -1
    assert first_out_of_bounds(s, BOUNDS) == -1


def test_a_kernel_inside_another_jitted_function_types_as_its_dispatcher() -> None:
    import numba

    fob = first_out_of_bounds
    assert isinstance(fob, jit.Kernel | numba.core.registry.CPUDispatcher)

    @numba.njit(cache=False)
    def helper(s: np.ndarray, b: np.ndarray) -> int:
        return fob(s, b) + 1  # type: ignore[no-any-return]

    s = np.zeros((3, NX))
    s[1, 0] = np.nan
    assert helper(s, BOUNDS) == 1 * NX + 0 + 1  # flat index of the NaN, plus one


def _manifest() -> dict[str, Any]:
    assert loader.MANIFEST.exists(), f"{loader.MANIFEST} missing: `make setup` builds it"
    return json.loads(loader.MANIFEST.read_text())  # type: ignore[no-any-return]


def test_the_build_in_place_is_fresh_and_in_use() -> None:
    """`make setup` builds it and `make test` runs `make setup`: a stale build here is a broken setup."""
    assert loader.in_use(), loader.status()
    m = _manifest()
    assert m["digest"] == kernel_cache.sources_digest()
    for key in ("sail_sim.advance:rk4_advance", "sail_sim.integrator:rk4_step",
                "sail_sim.observables:batch_outputs", "sail_sim.divergence:first_out_of_bounds"):
        assert loader.covered(key), key


def test_a_stale_or_missing_build_is_not_used(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    m = _manifest()
    m["digest"] = "0" * 40
    stale = tmp_path / "manifest.json"
    stale.write_text(json.dumps(m))
    try:
        monkeypatch.setattr(loader, "MANIFEST", stale)
        loader.reset_for_tests()
        assert not loader.in_use()
        assert "stale" in loader.status() and "digest" in loader.status() and "make setup" in loader.status()
        assert loader.entry(jit.registry()[0]) is None
        monkeypatch.setattr(loader, "MANIFEST", tmp_path / "absent.json")
        loader.reset_for_tests()
        assert "missing" in loader.status()
        monkeypatch.undo()
        monkeypatch.setenv(jit.AOT_ENV, "0")
        loader.reset_for_tests()
        assert loader.MANIFEST.exists()
        assert not loader.in_use() and f"{jit.AOT_ENV}=0" in loader.status()
    finally:
        monkeypatch.undo()
        loader.reset_for_tests()


RUN = """
import hashlib, sys
import numpy as np
from sail_sim.boat import load_boat
from sail_sim.environment import environment_from_config
from sail_sim.simulator import Simulator
from sail_sim.observables import NO
from sail_sim.aot import loader
cfg = {"wind": {"from_deg": 20.0, "speed_mps": 6.0, "gusts": {"speed_sigma_mps": 0.8, "speed_tau_s": 20.0,
       "dir_sigma_deg": 8.0, "dir_tau_s": 60.0}}, "current": {"to_deg": 90.0, "speed_mps": 0.3},
       "waves": {"height_m": 0.3, "period_s": 3.5, "from_deg": 10.0}}
h = hashlib.sha256()
for n in (1, 3):
    sim = Simulator(load_boat("first_class_8"), environment_from_config(cfg, seed=4), n_boats=n, dt_s=0.05)
    sim.reset(yaw_enu_rad=np.linspace(0.0, 2.0, n), u_mps=2.0)
    r = np.linspace(-0.08, 0.08, n)
    for k in range(200):
        sim.step(r, 0.5 + 0.001 * k)
        h.update(sim.outputs_array().tobytes())
    rec = (np.empty(500), np.empty((500, n, NO)))
    sim.request_sail_set(1)
    sim.advance(500, 0.03, 0.8, record=rec)
    h.update(rec[0].tobytes()); h.update(rec[1].tobytes()); h.update(sim.state.tobytes())
    h.update(sim.forces().tobytes())
print(h.hexdigest(), loader.in_use(), "numba" in sys.modules)
"""


def _run(aot: bool) -> list[str]:
    env = {**os.environ, jit.AOT_ENV: "1" if aot else "0"}
    out = subprocess.run([sys.executable, "-c", RUN], env=env, capture_output=True, text=True, check=True, timeout=600)
    return out.stdout.split()


def test_the_build_gives_the_jits_bits_and_no_numba_import() -> None:
    digest_aot, used_aot, numba_aot = _run(aot=True)
    digest_jit, used_jit, numba_jit = _run(aot=False)
    assert (used_aot, numba_aot) == ("True", "False")
    assert (used_jit, numba_jit) == ("False", "True")
    assert digest_aot == digest_jit


MODULE_SRC = '''
from sail_sim.jit import njit


@njit(cache=False)
def a(x):
    return x + 1.0


A_EARLY = a.dispatcher  # a dispatcher made while the module is still importing
K = 2.0


@njit(cache=False, inline="always")
def b(x):
    return a(x) * K
'''


def test_kernels_compile_against_what_their_module_defined_by_then(tmp_path: Path,
                                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    import importlib

    (tmp_path / "aot_probe_mod.py").write_text(MODULE_SRC)
    monkeypatch.syspath_prepend(str(tmp_path))
    mod = importlib.import_module("aot_probe_mod")
    assert isinstance(mod.b, jit.Kernel) and isinstance(mod.a, jit.Kernel)  # the module keeps its kernels
    assert mod.b.dispatcher(1.0) == 4.0  # K was defined after a's dispatcher was made
    assert mod.b(1.0) == 4.0  # no build serves this module: numba's JIT
