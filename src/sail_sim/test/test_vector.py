"""The vector kernels (sail_sim.vector): the scalar kernels' physics within rounding, the same bits whatever the
batch, vectorised machine code, and what Simulator(vector=True) refuses."""

from __future__ import annotations

import re

import numpy as np
import pytest

from sail_sim import vecmath, vector
from sail_sim.boat import load_boat
from sail_sim.environment import environment_from_config
from sail_sim.errors import SimulatorError
from sail_sim.simulator import Simulator

ALL_FORCES = {
    "wind": {"from_deg": 20.0, "speed_mps": 7.0,
             "gusts": {"speed_sigma_mps": 0.8, "speed_tau_s": 20.0, "dir_sigma_deg": 8.0, "dir_tau_s": 60.0}},
    "current": {"to_deg": 90.0, "speed_mps": 0.3},
    "waves": {"height_m": 0.4, "period_s": 3.5, "from_deg": 10.0},
}
N_BOATS = 37  # 4 vectors of 8 and a remainder of 5 (or 9 of 4 and 1): both code paths run


def _sims(n: int, vec: bool) -> Simulator:
    s = Simulator(load_boat("first_class_8"), environment_from_config(ALL_FORCES, seed=3), n_boats=n, vector=vec)
    s.reset(yaw_enu_rad=np.linspace(-np.pi, np.pi, n, endpoint=False), u_mps=2.0)
    return s


def _commands(n: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(7)
    return rng.uniform(-0.3, 0.3, n), rng.uniform(0.2, 1.3, n)


def test_a_step_is_the_scalar_step_within_rounding() -> None:
    """The math functions differ by a few ulp; one step's state by rounding-level amounts, not more."""
    ref, vec = _sims(N_BOATS, False), _sims(N_BOATS, True)
    rud, sheet = _commands(N_BOATS)
    x0 = ref.state.copy()
    ref.step(rud, sheet)
    vec.step(rud, sheet)
    moved = np.abs(ref.state - x0)
    # a few ulp of the forces, through one 0.05 s step: far below 1e-12 of the state and its change
    assert np.all(np.abs(vec.state - ref.state) <= 1e-12 * (1.0 + np.abs(ref.state)))
    assert np.all(np.abs(vec.state - ref.state) <= 1e-9 * moved + 1e-15)
    assert not np.array_equal(vec.state, ref.state)  # the vector math is not the library's (else no test here)


def test_ten_seconds_of_sailing_stay_together() -> None:
    ref, vec = _sims(N_BOATS, False), _sims(N_BOATS, True)
    rud, sheet = _commands(N_BOATS)
    ref.advance(200, rud, sheet)
    vec.advance(200, rud, sheet)
    assert vec.t_s == ref.t_s == pytest.approx(10.0)
    # rounding grows, but over 10 s a stable boat's state stays within 1e-9 (m, m/s, rad) of the other
    assert np.max(np.abs(vec.state - ref.state)) < 1e-9


def test_a_boat_gets_the_same_bits_alone_and_in_a_batch() -> None:
    """The vector loop and its scalar remainder do the same operations: batch size and position do not matter."""
    batch = _sims(N_BOATS, True)
    rud, sheet = _commands(N_BOATS)
    for i in (0, 31, 36):  # in the first vector, in the last full one, in the remainder
        alone = Simulator(load_boat("first_class_8"), environment_from_config(ALL_FORCES, seed=3), vector=True)
        alone.reset(yaw_enu_rad=batch.state[i, 2], u_mps=2.0)
        b = _sims(N_BOATS, True)
        for _ in range(20):
            alone.step(rud[i], sheet[i])
            b.step(rud, sheet)
        assert np.array_equal(alone.state[0], b.state[i])


def test_advance_equals_its_steps_bit_for_bit_and_its_outputs_the_batch_outputs() -> None:
    stepped, fast = _sims(N_BOATS, True), _sims(N_BOATS, True)
    rud, sheet = _commands(N_BOATS)
    out = np.empty_like(fast.outputs_array())
    for _ in range(30):
        stepped.step(rud, sheet)
    assert fast.advance(30, rud, sheet, out=out) == 30
    assert np.array_equal(fast.state, stepped.state)
    assert np.array_equal(out, stepped.outputs_array())  # the outputs on the same math as the steps


def test_the_stage_loop_compiles_to_packed_vector_instructions() -> None:
    """The point of the module: a math-library call or an aliasing store in the model would leave it scalar."""
    stage = vector._stage.math_variant("vector-asm", vecmath, pipeline_class=vector._noalias_compiler(),  # type: ignore[attr-defined]
                                       cache=False, **vector._STAGE_OPTIONS)
    sim = _sims(8, True)
    n = 8
    xt = np.ascontiguousarray(sim.state.T)
    k = np.empty_like(xt)
    ctl = np.zeros((vector.N_CTL, n))
    ctl[0] = ctl[3] = 1.0
    ctl[5] = 5.0
    stage(xt, k, ctl, 0.0, sim._wave, np.ones(3), sim._P, np.empty(64))
    asm = "\n".join(stage.inspect_asm().values())
    packed = re.findall(r"\bv?(?:add|sub|mul|div|sqrt|fmadd\d*|fnmadd\d*)pd\b", asm)
    calls = set(re.findall(r"movabsq\s+\$(sin|cos|sincos|atan2|exp|log|log10|pow|tanh)\b", asm))
    assert not calls, f"math-library calls left in the stage: {sorted(calls)}"
    assert len(packed) > 200, f"only {len(packed)} packed double instructions: the loop did not vectorise"
    # and the stage a vector Simulator steps with was made with these very options (numba's cache keeps
    # no machine code to inspect): a variant made first without them would stay scalar
    used = vector._stage._variants[vector.VECTOR]  # type: ignore[attr-defined]
    assert used.targetoptions["_nrt"] is False and used.targetoptions["error_model"] == "numpy"
    assert used._compiler.pipeline_class.__name__ == "NoAliasCompiler"


@pytest.mark.parametrize("vec, threads, match", [
    (True, 2, r"vector=True steps the batch on one thread .* threads must be 1 with it, got 2"),
    ("yes", 1, r"vector must be True or False, got 'yes'"),
])
def test_what_vector_mode_refuses(vec: object, threads: int, match: str) -> None:
    with pytest.raises(SimulatorError, match=match):
        Simulator(load_boat("first_class_8"), vector=vec, threads=threads)  # type: ignore[arg-type]
