"""Simulator.advance (one compiled call for many steps) against Simulator.step one dt at a time: same bits."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

from sail_sim import jit
from sail_sim import observables as ob
from sail_sim.advance import THREADED_MIN_BOATS
from sail_sim.boat import load_boat
from sail_sim.divergence import DivergenceError, DivergenceGuard
from sail_sim.environment import environment_from_config
from sail_sim.errors import SimulatorError
from sail_sim.sailplan import SET_SPINNAKER
from sail_sim.simulator import Simulator

ALL_FORCES = {
    "wind": {"from_deg": 20.0, "speed_mps": 6.0,
             "gusts": {"speed_sigma_mps": 0.8, "speed_tau_s": 20.0, "dir_sigma_deg": 8.0, "dir_tau_s": 60.0}},
    "current": {"to_deg": 90.0, "speed_mps": 0.3},
    "waves": {"height_m": 0.3, "period_s": 3.5, "from_deg": 10.0},
}


def _pair(cfg: dict, n_boats: int = 3, threads: int = 1) -> tuple[Simulator, Simulator]:
    """(reference, other): the same boats; the other one steps its batch on ``threads`` threads."""
    boat = load_boat("first_class_8")
    sims = []
    for th in (1, threads):
        s = Simulator(boat, environment_from_config(cfg, seed=5), n_boats=n_boats, threads=th)
        s.reset(yaw_enu_rad=np.linspace(-2.5, 2.5, n_boats), u_mps=2.0)
        sims.append(s)
    return sims[0], sims[1]


@pytest.mark.parametrize("threads", [1, 2], ids=["serial", "2-threads"])
@pytest.mark.parametrize("cfg", [ALL_FORCES, {"wind": {"from_deg": 200.0, "speed_mps": 4.0}}],
                         ids=["gusts-current-waves", "constant-wind-calm"])
def test_advance_equals_step_by_step_bit_for_bit(cfg: dict, threads: int) -> None:
    """advance() (serial, or a batch large enough for 2 threads) against the serial step() one dt at a time."""
    n_boats = 3 if threads == 1 else THREADED_MIN_BOATS
    ref, fast = _pair(cfg, n_boats=n_boats, threads=threads)
    assert fast.step_threads == threads
    segments = [(np.resize([0.05, -0.1, 0.2], n_boats), 0.6), (-0.15, np.resize([0.3, 0.8, 1.2], n_boats)),
                (0.0, 1.2)] * 6
    for i, (rud, sheet) in enumerate(segments):
        n = 1 + 7 * i
        if i == 4:  # a spinnaker hoist ends inside a later segment
            assert ref.request_sail_set(SET_SPINNAKER) == fast.request_sail_set(SET_SPINNAKER)
        if i in (2, 9):  # a reef taken in, then shaken out: each ramp runs across several segments
            r = 0.6 if i == 2 else 1.0
            assert ref.request_reef(r) == fast.request_reef(r)
        for _ in range(n):
            ref.step(rud, sheet)
        assert fast.advance(n, rud, sheet) == n
        assert fast.t_s == ref.t_s
        assert fast.state.tobytes() == ref.state.tobytes(), i
        assert fast.rudder_rad.tobytes() == ref.rudder_rad.tobytes()
        assert fast.sail_set == ref.sail_set
        assert fast.reef == ref.reef
        assert fast.outputs_array().tobytes() == ref.outputs_array().tobytes()
    assert ref.sail_set == SET_SPINNAKER and ref.t_s > 50.0
    assert ref.reef == 1.0 and ref.reef_target == 1.0


def test_advance_records_the_outputs_after_each_step() -> None:
    ref, fast = _pair(ALL_FORCES, 2)
    n = 57
    rec_t, rec = np.empty(n), np.empty((n, 2, ob.NO))
    assert fast.advance(n, 0.1, 0.7, (rec_t, rec)) == n
    for j in range(n):
        ref.step(0.1, 0.7)
        assert rec_t[j] == ref.t_s
        assert rec[j].tobytes() == ref.outputs_array().tobytes(), j
    o = ref.outputs()
    assert o.sog_mps[1] == rec[-1, 1, ob.C_SOG] and o.cog_enu_rad[0] == rec[-1, 0, ob.C_COG]
    assert math.isclose(o.sog_mps[0], math.hypot(*o.vel_ground_enu_mps[0]))


def test_advance_stops_at_the_first_diverged_step_like_the_guard() -> None:
    boat = load_boat("first_class_8")
    env = {"wind": {"from_deg": 0.0, "speed_mps": 30.0}}
    ref = Simulator(boat, environment_from_config(env, seed=1), dt_s=1.0)
    fast = Simulator(boat, environment_from_config(env, seed=1), dt_s=1.0)
    for s in (ref, fast):
        s.reset(u_mps=40.0, r_radps=3.0)
    k_ref = 0
    with pytest.raises(DivergenceError) as e_ref:
        for k_ref in range(1, 10_000):  # noqa: B007
            ref.step(0.5, 1.5)
            DivergenceGuard(ref).check()
    done = fast.advance(10_000, 0.5, 1.5)
    assert done == k_ref < 10_000
    with pytest.raises(DivergenceError) as e_fast:
        DivergenceGuard(fast).check()
    assert str(e_fast.value) == str(e_ref.value)


def test_warm_up_loads_the_kernels_without_moving_the_simulation() -> None:
    ref, warm = _pair(ALL_FORCES, 2)
    warm.warm_up()
    assert warm.t_s == ref.t_s == 0.0 and warm.state.tobytes() == ref.state.tobytes()
    for _ in range(40):
        ref.step(0.1, 0.7)
        warm.step(0.1, 0.7)
    assert warm.state.tobytes() == ref.state.tobytes()
    assert warm.outputs_array().tobytes() == ref.outputs_array().tobytes()


def test_threaded_steps_equal_serial_steps_bit_for_bit() -> None:
    """step() with a batch on 2 threads: the serial step's bits, boat by boat."""
    n = THREADED_MIN_BOATS + 1  # odd: the threads' shares differ
    ref, par = _pair(ALL_FORCES, n_boats=n, threads=2)
    assert (ref.step_threads, par.step_threads) == (1, 2)
    rud = np.linspace(-0.2, 0.2, n)
    for _ in range(120):
        ref.step(rud, 0.7)
        par.step(rud, 0.7)
    assert par.t_s == ref.t_s == pytest.approx(6.0)
    assert par.state.tobytes() == ref.state.tobytes()
    assert par.rudder_rad.tobytes() == ref.rudder_rad.tobytes()
    assert np.ptp(ref.state[:, 2]) > 1.0  # the boats differ, so a mix-up between them would show


def test_a_small_batch_steps_on_one_thread_whatever_it_asked() -> None:
    sim = Simulator(load_boat("first_class_8"), n_boats=THREADED_MIN_BOATS - 1, threads=2)
    assert (sim.threads, sim.step_threads) == (2, 1)


@pytest.mark.parametrize("threads", [0, 1000, 2.0, True])
def test_a_thread_count_outside_numbas_range_is_refused(threads: object) -> None:
    with pytest.raises(SimulatorError, match=r"threads must be an integer in \[1, \d+\].*got " + str(threads)):
        Simulator(load_boat("first_class_8"), threads=threads)  # type: ignore[arg-type]


def test_the_thread_limit_follows_numba_s_rule(monkeypatch: pytest.MonkeyPatch) -> None:
    """NUMBA_NUM_THREADS when set, else the affinity mask (what numba's set_num_threads accepts)."""
    import os

    from sail_sim.advance import max_threads

    monkeypatch.delenv("NUMBA_NUM_THREADS", raising=False)
    assert max_threads() == len(os.sched_getaffinity(0))
    monkeypatch.setenv("NUMBA_NUM_THREADS", "1")
    assert max_threads() == 1
    with pytest.raises(SimulatorError, match=r"threads must be an integer in \[1, 1\].*got 2"):
        Simulator(load_boat("first_class_8"), n_boats=THREADED_MIN_BOATS, threads=2)


GIL_RUN = """
import threading
import numpy as np
from sail_sim.aot import loader
from sail_sim.boat import load_boat
from sail_sim.environment import environment_from_config
from sail_sim.simulator import Simulator
sim = Simulator(load_boat("first_class_8"), environment_from_config({"wind": {"from_deg": 0.0, "speed_mps": 5.0}}))
sim.reset(yaw_enu_rad=0.5, u_mps=1.0)
sim.advance(1, 0.0, 0.5)  # the kernel loaded
before = sim.state.copy()
n = 2_000_000
done = []
t = threading.Thread(target=lambda: done.append(sim.advance(n, 0.0, 0.5)))
t.start()
while np.array_equal(sim.state, before):  # until the kernel has moved the boat: it runs (or it is over)
    pass
while t.is_alive():  # a NaN in the state stops the kernel at its next step, if it still runs
    sim.state[0, 0] = np.nan
t.join()
print(loader.in_use(), done[0] < n)
"""


@pytest.mark.parametrize("aot", [True, False], ids=["ahead-of-time", "jit"])
def test_advance_lets_other_python_threads_run(aot: bool) -> None:
    """rk4_advance releases the GIL: another thread runs Python (and changes the state) while it steps.

    Held, the main thread could only see the boat moved once the 2,000,000 steps were over."""
    env = {**os.environ, jit.AOT_ENV: "1" if aot else "0"}
    res = subprocess.run([sys.executable, "-c", GIL_RUN], env=env, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == [str(aot), "True"]


@pytest.mark.parametrize("threads", [1, 2], ids=["serial", "2-threads"])
@pytest.mark.parametrize("compiled", [True, False], ids=["compiled", "python-steps"])
def test_advance_out_is_the_outputs_after_its_last_step(compiled: bool, threads: int) -> None:
    """advance(out=...) writes what outputs_array() returns after the call, bit for bit, in the compiled call
    (gusts: the wind of the end instant) and in the Python steps, and leaves the stepping unchanged."""
    n_boats = 3 if threads == 1 else THREADED_MIN_BOATS
    ref, fast = _pair(ALL_FORCES, n_boats=n_boats, threads=threads)
    fast.compiled_advance = compiled
    out = np.full((n_boats, ob.NO), np.nan)
    for i, (rud, sheet) in enumerate([(0.05, 0.6), (-0.15, 1.2), (0.0, 0.9)] * 3):
        n = 3 + 5 * i
        if i == 2:
            assert ref.request_reef(0.6) == fast.request_reef(0.6)
        assert ref.advance(n, rud, sheet) == fast.advance(n, rud, sheet, out=out) == n
        assert fast.state.tobytes() == ref.state.tobytes(), i
        assert out.tobytes() == ref.outputs_array().tobytes() == fast.outputs_array().tobytes(), i
        out[:] = np.nan


def test_advance_out_at_an_early_stop_is_the_instant_of_the_stop() -> None:
    boat = load_boat("first_class_8")
    env = {"wind": {"from_deg": 0.0, "speed_mps": 30.0}}
    sim = Simulator(boat, environment_from_config(env, seed=1), dt_s=1.0)
    sim.reset(u_mps=40.0, r_radps=3.0)
    out = np.zeros((1, ob.NO))
    done = sim.advance(10_000, 0.5, 1.5, out=out)
    assert done < 10_000
    np.testing.assert_array_equal(out, sim.outputs_array())  # NaN where the diverged state is NaN


def _read_only(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@pytest.mark.parametrize(("bad", "got"), [
    (np.zeros((2, ob.NO)), rf"ndarray of shape \(2, {ob.NO}\), float64, C-contiguous$"),
    (np.zeros((1, ob.NO), dtype=np.float32), rf"ndarray of shape \(1, {ob.NO}\), float32, C-contiguous$"),
    (np.zeros((1, 2 * ob.NO))[:, ::2], rf"ndarray of shape \(1, {ob.NO}\), float64, not C-contiguous$"),
    (_read_only(np.zeros((1, ob.NO))), rf"ndarray of shape \(1, {ob.NO}\), float64, C-contiguous, read-only$"),
    ([[0.0] * ob.NO], r"list$")], ids=["shape", "dtype", "layout", "read-only", "list"])
def test_advance_out_of_the_wrong_kind_is_refused_before_any_step(bad: object, got: str) -> None:
    sim = Simulator(load_boat("first_class_8"), environment_from_config(ALL_FORCES, seed=1))
    before = sim.state.tobytes()
    with pytest.raises(SimulatorError, match=rf"advance\(out=\.\.\.\) must be a writeable C-contiguous float64 "
                                             rf"array of shape \(1, {ob.NO}\), got {got}"):
        sim.advance(5, 0.0, 0.5, out=bad)  # type: ignore[arg-type]
    assert sim.t_s == 0.0 and sim.state.tobytes() == before
