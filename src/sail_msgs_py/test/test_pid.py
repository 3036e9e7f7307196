"""The heading PID law (sail_msgs_py.pid): floats and arrays agree, and the law's limits hold."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from sail_msgs_py.pid import pid_step

finite = st.floats(-3.0, 3.0)


@given(finite, finite, st.floats(-0.6, 0.6), st.floats(0.0, 1.0))
def test_a_batch_steps_like_its_members(e: float, r: float, integral: float, aw: float) -> None:
    one = pid_step(e, r, integral, 0.1, 1.5, 0.4, 0.8, 0.6, aw)
    batch = pid_step(np.array([e, 0.0]), np.array([r, 0.0]), np.array([integral, 0.0]), 0.1, 1.5, 0.4, 0.8, 0.6, aw)
    assert all(isinstance(x, float) for x in one)
    assert [float(b[0]) for b in batch] == list(one)


@given(finite, finite, st.floats(-0.6, 0.6))
def test_the_output_and_the_integral_stay_within_the_rudder_limit(e: float, r: float, integral: float) -> None:
    u, applied, new_i = pid_step(e, r, integral, 0.5, 2.0, 1.0, 1.0, 0.6)
    assert -0.6 <= applied <= 0.6 and -0.6 <= new_i <= 0.6
    assert applied == u or abs(u) > 0.6  # saturation is the only reason to differ


def test_rate_window_and_back_calculation() -> None:
    # a large error saturates at the rate window; the anti-windup gain pulls the integral back
    u, applied, i_aw = pid_step(1.0, 0.0, 0.0, 1.0, 1.0, 0.1, 0.0, 0.6, 0.5, lo=-0.05, hi=0.05)
    assert (u, applied) == (1.0, 0.05)
    _, _, i_plain = pid_step(1.0, 0.0, 0.0, 1.0, 1.0, 0.1, 0.0, 0.6, 0.0, lo=-0.05, hi=0.05)
    assert i_plain == 0.1 and i_aw == 0.1 + 0.5 * (0.05 - 1.0)


def _bits(x: float) -> str:
    return float(x).hex()  # tells -0.0 from 0.0 and keeps NaN comparable


def _numpy_law(e: float, r: float, integral: float, dt_s: float, kp: float, ki: float, kd: float, u_max: float,
               aw: float, lo: float | None, hi: float | None) -> tuple[float, float, float]:
    """The law on floats through numpy.clip (as pid_step computed it before its float path)."""
    u = kp * e + integral - kd * r
    applied = np.clip(u, -u_max, u_max)
    if lo is not None and hi is not None:
        applied = np.clip(applied, lo, hi)
    new_i = np.clip(integral + (ki * e + aw * (applied - u)) * dt_s, -u_max, u_max)
    return float(u), float(applied), float(new_i)


edge = st.sampled_from([0.0, -0.0, 0.6, -0.6, 0.05, -0.05])


@given(st.floats(allow_nan=True, allow_infinity=True) | edge, st.floats(-1.0, 1.0) | edge,
       st.floats(-0.6, 0.6) | edge, st.floats(-0.7, 0.7) | edge, st.floats(0.0, 0.3) | edge, st.booleans())
def test_the_float_path_gives_numpys_bits(e: float, r: float, integral: float, lo: float, width: float,
                                          windowed: bool) -> None:
    """Floats take a path without numpy.clip: the same bits as numpy.clip on the floats, ties at the
    limits, signed zeros, an empty window and NaN included."""
    lo_hi = (lo, lo + abs(width)) if windowed else (None, None)
    one = pid_step(e, r, integral, 0.1, 1.5, 0.4, 0.8, 0.6, 0.3, *lo_hi)
    assert all(type(x) is float for x in one)
    assert [_bits(x) for x in one] == [_bits(x) for x in _numpy_law(e, r, integral, 0.1, 1.5, 0.4, 0.8, 0.6, 0.3,
                                                                     *lo_hi)]


def test_ties_at_the_limits_follow_numpy() -> None:
    # u = x exactly (e x, kp 1, integral -0.0: signed zeros kept): at a limit, or an empty or reversed window
    for x, lo, hi in ((-0.0, 0.0, 0.1), (0.0, -0.0, 0.1), (0.1, 0.0, 0.1), (0.05, 0.05, 0.05), (0.2, 0.1, 0.0)):
        u, applied, _ = pid_step(x, 0.0, -0.0, 0.1, 1.0, 0.0, 0.0, 0.6, 0.0, lo=lo, hi=hi)
        assert _bits(u) == _bits(x)
        assert _bits(applied) == _bits(float(np.clip(np.clip(x, -0.6, 0.6), lo, hi))), (x, lo, hi)
