"""sail_sim.vecmath against the C library (Python's math): errors in units in the last place, special values.

The bounds are the algorithms' (fdlibm's kernels are within 1 ulp; the reductions and the final
additions add at most one rounding each), not figures read off a run.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from sail_sim import vecmath as vm

ONE_ARG = ("sin", "cos", "log", "log10", "exp", "tanh", "cosh", "sinh")


def _loop(f: object, two: bool) -> object:
    """A compiled loop applying ``f`` (one vecmath function, inlined) to arrays, as the vector kernels do."""
    if two:
        def run2(xs: np.ndarray, ys: np.ndarray, out: np.ndarray) -> None:
            for i in range(xs.shape[0]):
                out[i] = f(xs[i], ys[i])  # type: ignore[operator]
        return njit(error_model="numpy", cache=False)(run2)

    def run1(xs: np.ndarray, ys: np.ndarray, out: np.ndarray) -> None:
        for i in range(xs.shape[0]):
            out[i] = f(xs[i])  # type: ignore[operator]
    return njit(error_model="numpy", cache=False)(run1)


_LOOPS = {name: _loop(getattr(vm, name), name not in ONE_ARG) for name in (*ONE_ARG, "atan2", "pow")}


def vec(name: str, xs: np.ndarray | list[float], ys: np.ndarray | list[float] | None = None) -> np.ndarray:
    """``vm.<name>`` over arrays: ``atan2(xs, ys)`` is atan2(y=xs, x=ys), as the C function's order."""
    a = np.asarray(xs, dtype=float)
    out = np.empty_like(a)
    _LOOPS[name](a, a if ys is None else np.asarray(ys, dtype=float), out)  # type: ignore[operator]
    return out


def ulps(got: np.ndarray, ref: np.ndarray) -> float:
    """Largest error in units in the last place of the reference."""
    return float(np.max(np.abs(got - ref) / np.spacing(np.abs(ref))))


RNG = np.random.default_rng(20261224)
N = 100_000


@pytest.mark.parametrize("name, lo, hi", [("sin", -4.0, 4.0), ("sin", -1.6e6, 1.6e6), ("cos", -4.0, 4.0),
                                          ("cos", -1.6e6, 1.6e6)])
def test_sine_and_cosine_within_2_ulp(name: str, lo: float, hi: float) -> None:
    xs = RNG.uniform(lo, hi, N)
    ref = np.array([getattr(math, name)(x) for x in xs])
    ok = np.abs(ref) > 1e-3  # near a zero the ulp of the result is far below the argument's rounding
    assert ulps(vec(name, xs)[ok], ref[ok]) <= 2.0
    assert np.max(np.abs(vec(name, xs) - ref)) <= 2.0 * np.spacing(max(abs(lo), abs(hi))) + 4e-16


def test_atan2_within_4_ulp_in_every_quadrant() -> None:
    ys, xs = RNG.normal(size=N), RNG.normal(size=N)
    ref = np.array([math.atan2(y, x) for y, x in zip(ys, xs, strict=True)])
    assert ulps(vec("atan2", ys, xs), ref) <= 4.0


def test_atan2_signs_and_axes() -> None:
    xs = [1.0, -1.0, 1.0, -1.0, 0.0, 0.0, 2.0, -2.0, 1e-300]
    ys = [0.0, 0.0, -0.0, -0.0, 3.0, -3.0, 2.0, -2.0, 1.0]
    ref = [math.atan2(y, x) for y, x in zip(ys, xs, strict=True)]
    got = vec("atan2", ys, xs)
    assert np.allclose(got, ref, rtol=4e-16, atol=0.0)
    assert list(np.signbit(got)) == [math.copysign(1.0, r) < 0 for r in ref]


@pytest.mark.parametrize("name, ulp_bound", [("log", 2.0), ("log10", 3.0)])
def test_logarithms_within_their_bound_over_the_normal_range(name: str, ulp_bound: float) -> None:
    xs = np.exp(RNG.uniform(-700.0, 700.0, N))
    ref = np.array([getattr(math, name)(x) for x in xs])
    ok = np.abs(ref) > 1e-3
    assert ulps(vec(name, xs)[ok], ref[ok]) <= ulp_bound
    near_one = 1.0 + RNG.uniform(-1e-3, 1e-3, N)  # log(1 + d): fdlibm's split keeps the relative error
    assert ulps(vec("log", near_one), np.log(near_one)) <= 2.0


def test_exp_within_2_ulp_and_saturates() -> None:
    xs = RNG.uniform(-708.0, 709.0, N)
    assert ulps(vec("exp", xs), np.exp(xs)) <= 2.0
    got = vec("exp", [-800.0, 800.0, 0.0, 709.7, -708.3])
    assert got[0] == 0.0 and got[1] == math.inf and got[2] == 1.0
    assert ulps(got[3:], np.exp([709.7, -708.3])) <= 2.0


def test_domain_edges_give_what_the_c_library_gives() -> None:
    logs = vec("log", [0.0, -1.0, math.nan, 1.0])
    assert logs[0] == -math.inf and math.isnan(logs[1]) and math.isnan(logs[2]) and logs[3] == 0.0
    assert math.isnan(vec("exp", [math.nan])[0])
    pows = vec("pow", [0.0, 0.0, -1.0, 2.0], [2.0, 0.0, 0.5, 10.0])
    assert pows[0] == 0.0 and pows[1] == 1.0 and math.isnan(pows[2]) and pows[3] == pytest.approx(1024.0, rel=1e-15)


def test_pow_error_grows_with_y_ln_x_only() -> None:
    xs, ys = RNG.uniform(1e-3, 3.0, N), RNG.uniform(0.5, 8.0, N)
    ref = xs**ys
    # exp(y log x): the log's rounding (half an ulp of y ln x, absolute) is multiplied by the result
    bound = 4.0 + 2.0 * np.abs(ys * np.log(xs))
    assert np.all(np.abs(vec("pow", xs, ys) - ref) / np.spacing(ref) <= bound)


@pytest.mark.parametrize("name", ["tanh", "cosh", "sinh"])
def test_hyperbolic_functions(name: str) -> None:
    xs = RNG.uniform(-20.0, 20.0, N)
    ref = getattr(np, name)(xs)
    got = vec(name, xs)
    if name == "tanh":  # 1 - 2 / (e^2x + 1): absolute error, relative only away from 0
        assert np.max(np.abs(got - ref)) <= 4e-16
    else:
        assert ulps(got, ref) <= 4.0
    small = RNG.uniform(-0.5, 0.5, N)
    if name == "sinh":  # the Taylor branch keeps the relative error near 0
        assert ulps(vec("sinh", small), np.sinh(small)) <= 2.0
    assert np.array_equal(np.signbit(vec(name, -np.abs(xs))), np.signbit(getattr(np, name)(-np.abs(xs))))
