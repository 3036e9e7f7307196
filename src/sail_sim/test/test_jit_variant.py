"""sail_sim.jit's variants (the same kernel source under other numba options) and prange: what they refuse."""

from __future__ import annotations

import pytest

from sail_sim import jit
from sail_sim.advance import rk4_advance
from sail_sim.integrator import rk4_step


def test_prange_is_range_in_python() -> None:
    assert list(jit.prange(2, 7, 2)) == [2, 4, 6]


def test_a_variant_of_a_plain_function_is_refused() -> None:
    def plain(x: float) -> float:
        return x

    with pytest.raises(TypeError, match="not sail_sim kernels"):
        jit.variant(plain, "threads", parallel=True)


def test_replacing_a_name_that_is_not_a_kernel_of_the_module_is_refused() -> None:
    with pytest.raises(KeyError, match="no kernel 'math' among its module's globals"):
        jit.variant(rk4_advance, "test-none", replace={"math": rk4_step})


def test_a_replacement_needs_its_variant_made_first() -> None:
    with pytest.raises(KeyError, match=r"sail_sim.integrator:rk4_step has no variant 'test-unmade' yet"):
        jit.variant(rk4_advance, "test-unmade", replace={"rk4_step": rk4_step})


def test_a_math_variant_compiles_the_kernel_and_its_callees_on_the_given_module() -> None:
    """``controls`` calls math.cos and math.sin itself; ``rk4_step_vec``'s stage reaches the wing, hull and sail
    plan modules (test_vector checks that no library call is left there)."""
    import types as pytypes

    import numba
    import numpy as np

    from sail_sim.boat import load_boat
    from sail_sim.model import controls
    from sail_sim.params import model_params

    fake = pytypes.ModuleType("fake_math")
    fake.cos = numba.njit(lambda x: 0.75)  # type: ignore[attr-defined]
    fake.sin = numba.njit(lambda x: 0.25)  # type: ignore[attr-defined]
    P = model_params(load_boat("first_class_8")).P
    cr, sr, sl, cs, ss = controls.math_variant("test-fake", fake)(0.1, 0.5, P)  # type: ignore[attr-defined]
    assert (cr, sr, cs, ss) == (0.75, 0.25, 0.75, 0.25)
    assert sl == controls(0.1, 0.5, P)[2]
    assert controls(0.1, 0.5, P)[0] == np.cos(0.1)  # the kernel itself keeps the library's math
