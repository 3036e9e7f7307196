"""The heading PID law, once: the pilot's heading controller and the simulation VPP both step it.

Elementwise on floats or numpy arrays (a batch of boats). Angles rad, rates rad/s, times s;
``u`` is the rudder angle, rad (positive turns the boat to port)::

    u       = kp e + I - kd r                     (derivative on the measurement)
    applied = clip(u, -u_max, u_max), then clip to [lo, hi] (a rate limit) when given
    I'      = clip(I + (ki e + antiwindup_gain (applied - u)) dt, -u_max, u_max)

``I`` is the integral term itself (rad of rudder), so its clamp is the rudder limit; the
back-calculation term bleeds it off while the output saturates. :class:`sail_pilot.heading_controller.
HeadingController` adds the error wrapping, gain scheduling and going astern around it;
:func:`sail_sim.vpp.steady.sail_to_steady` holds a batch of boats on course with it.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np

F = TypeVar("F", float, np.ndarray)


def _clip(x: float, lo: float, hi: float) -> float:
    """``float(numpy.clip(x, lo, hi))`` for floats, bit for bit. Where the answer cannot depend on how
    a max or a min breaks a tie (x strictly inside, above or below ``lo < hi``) it is taken without
    numpy; ties (signed zeros among them), ``lo >= hi`` and NaN go to ``numpy.clip`` itself."""
    if lo < hi:
        if lo < x < hi:
            return float(x)
        if x > hi:
            return float(hi)
        if x < lo:
            return float(lo)
    return float(np.clip(x, lo, hi))


def pid_step(e: F, r: F, integral: F, dt_s: float, kp: F | float, ki: F | float, kd: F | float, u_max: float,
             antiwindup_gain: float = 0.0, lo: F | None = None, hi: F | None = None) -> tuple[F, F, F]:
    """One step of the law (module docstring): ``(u, applied, integral')``, floats for floats."""
    u = kp * e + integral - kd * r
    if isinstance(u, float):  # scalars (the pilot's rudder step): numpy's clip without its per-call cost
        applied_f = _clip(u, -u_max, u_max)
        if lo is not None and hi is not None:
            applied_f = _clip(applied_f, float(lo), float(hi))
        new_f = _clip(float(integral + (ki * e + antiwindup_gain * (applied_f - u)) * dt_s), -u_max, u_max)
        return float(u), applied_f, new_f  # type: ignore[return-value]
    applied = np.clip(u, -u_max, u_max)
    if lo is not None and hi is not None:
        applied = np.clip(applied, lo, hi)
    new_i = np.clip(integral + (ki * e + antiwindup_gain * (applied - u)) * dt_s, -u_max, u_max)
    if isinstance(e, float):
        return float(u), float(applied), float(new_i)
    return u, applied, new_i
