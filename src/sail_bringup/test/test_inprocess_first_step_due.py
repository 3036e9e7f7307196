"""The in-process engine's event search (_first_step_due) against a step-by-step scan."""

from __future__ import annotations

import math
import sys

from hypothesis import given
from hypothesis import strategies as st

from sail_bringup.engine.inprocess import _first_step_due
from sail_msgs_py.msgconv import quantize_s


def _scan(t_due_s: float, k: int, dt_s: float, slack_s: float) -> int:
    """The loop's own test, made at every step after ``k``."""
    j = k + 1
    while t_due_s > quantize_s(j * dt_s) + slack_s:
        j += 1
    return j


steps = st.sampled_from([0.05, 0.01, 0.02, 0.1, 0.2, 0.025, 1.0 / 3.0, 0.001])


@given(steps, st.integers(0, 200_000), st.integers(-3, 400), st.sampled_from([0.0, 1e-9]),
       st.sampled_from([0.0, 1e-10, -1e-10, 4e-10, 0.3, 0.5, 0.7]))
def test_it_finds_the_step_the_loop_would(dt_s: float, k: int, ahead: int, slack_s: float, frac: float) -> None:
    # due times on the step grid (as the loop's clock reads them), just off it, and between steps
    t_due_s = quantize_s((k + ahead + frac) * dt_s)
    assert _first_step_due(t_due_s, k, dt_s, slack_s) == _scan(t_due_s, k, dt_s, slack_s)


@given(steps, st.integers(0, 10_000), st.floats(0.0, 1e6))
def test_any_due_time(dt_s: float, k: int, t_due_s: float) -> None:
    if t_due_s / dt_s - k < 1e5:  # the scan walks every step: keep it short
        assert _first_step_due(t_due_s, k, dt_s, 1e-9) == _scan(t_due_s, k, dt_s, 1e-9)


def test_never_due() -> None:
    assert _first_step_due(math.inf, 10, 0.05, 0.0) == sys.maxsize
