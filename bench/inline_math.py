"""Inline polynomial math for ``bench/math_floor.py``'s counterfactual kernels (a bench helper, not the model).

A stand-in for the :mod:`math` module that the physics modules compile against, so that the same model
source builds with no math-library calls for its trigonometry: ``sin``, ``cos`` (Cody-Waite reduction to
``[-pi/4, pi/4]``, Taylor polynomials to ``r^13`` and ``r^14``) and ``atan2`` (reduction to
``[0, tan(pi/8)]``, odd Taylor polynomial to ``t^17``). ``bench/math_floor.py`` prints their largest
errors against the library (about 1e-14 and 3e-9 rad).
They are pure arithmetic the compiler inlines: what the trigonometry would cost if the model took
a documented tolerance for it. ``sqrt`` stays the processor's instruction.

With the environment variable ``SAILBOT_INLINE_MATH_FREE=1`` the other math calls of an evaluation
(``log10``, ``log``, ``exp``, ``tanh``, ``cosh``, ``sinh``) become one or two operations that give
wrong values: that variant is a timing bound only (what the kernel costs if every math call but
``pow`` were free), not a model. ``x ** y`` is an operator, not a ``math`` attribute: it stays the
library's ``pow``.

Running this file prints nothing (``make bench`` runs every script in ``bench/``).
"""

from __future__ import annotations

import math as _m
import os

from numba import njit

pi = _m.pi
e = _m.e
tau = _m.tau
inf = _m.inf
nan = _m.nan
isfinite = _m.isfinite
isnan = _m.isnan
isinf = _m.isinf
floor = _m.floor
ceil = _m.ceil
fabs = _m.fabs
radians = _m.radians
degrees = _m.degrees
hypot = _m.hypot
copysign = _m.copysign
FREE = os.environ.get("SAILBOT_INLINE_MATH_FREE") == "1"
_HALF_PI_HI = 1.5707963267341256  # pi/2 split for the Cody-Waite reduction (hi + lo)
_HALF_PI_LO = 6.077100506506192e-11
_TAN_PI_8 = 0.41421356237309503


@njit(inline="always")
def _sin_poly(r: float) -> float:
    r2 = r * r
    return r + r * r2 * (-1.6666666666666666e-01 + r2 * (8.3333333333333333e-03 + r2 * (
        -1.9841269841269841e-04 + r2 * (2.7557319223985891e-06 + r2 * (
            -2.5052108385441720e-08 + r2 * 1.6059043836821613e-10)))))


@njit(inline="always")
def _cos_poly(r: float) -> float:
    r2 = r * r
    return 1.0 + r2 * (-0.5 + r2 * (4.1666666666666664e-02 + r2 * (-1.3888888888888889e-03 + r2 * (
        2.4801587301587302e-05 + r2 * (-2.7557319223985888e-07 + r2 * (2.0876756987868100e-09
                                                                        + r2 * -1.1470745597729725e-11))))))


@njit(inline="always")
def _reduce(x: float) -> tuple[float, int]:
    """``(r, q)``: ``x = r + q pi/2`` (mod 2 pi), ``|r| <= pi/4``."""
    k = _m.floor(x * (2.0 / _m.pi) + 0.5)
    r = (x - k * _HALF_PI_HI) - k * _HALF_PI_LO
    return r, int(k) & 3


@njit(inline="always")
def sin(x: float) -> float:
    r, q = _reduce(x)
    s = _sin_poly(r)
    c = _cos_poly(r)
    if q == 0:
        return s
    if q == 1:
        return c
    return -s if q == 2 else -c


@njit(inline="always")
def cos(x: float) -> float:
    r, q = _reduce(x)
    s = _sin_poly(r)
    c = _cos_poly(r)
    if q == 0:
        return c
    if q == 1:
        return -s
    return -c if q == 2 else s


@njit(inline="always")
def _atan_unit(t: float) -> float:
    """``atan(t)`` for ``0 <= t <= 1``."""
    off = 0.0
    if t > _TAN_PI_8:
        t = (t - 1.0) / (t + 1.0)
        off = 0.25 * _m.pi
    t2 = t * t
    return off + t * (1.0 + t2 * (-1.0 / 3.0 + t2 * (0.2 + t2 * (-1.0 / 7.0 + t2 * (1.0 / 9.0 + t2 * (
        -1.0 / 11.0 + t2 * (1.0 / 13.0 + t2 * (-1.0 / 15.0 + t2 * (1.0 / 17.0)))))))))


@njit(inline="always")
def atan2(y: float, x: float) -> float:
    ax = abs(x)
    ay = abs(y)
    if ax == 0.0 and ay == 0.0:
        return 0.0 if x >= 0.0 else _m.copysign(_m.pi, y)
    a = _atan_unit(ay / ax) if ay <= ax else 0.5 * _m.pi - _atan_unit(ax / ay)
    if x < 0.0:
        a = _m.pi - a
    return a if y >= 0.0 else -a


@njit(inline="always")
def sqrt(x: float) -> float:
    return _m.sqrt(x)


if FREE:
    @njit(inline="always")
    def log10(x: float) -> float:
        return 6.0 + 1e-7 * x

    @njit(inline="always")
    def log(x: float) -> float:
        return x - 1.0

    @njit(inline="always")
    def exp(x: float) -> float:
        return 1.0 + x

    @njit(inline="always")
    def tanh(x: float) -> float:
        return x / (1.0 + abs(x))

    @njit(inline="always")
    def cosh(x: float) -> float:
        return 1.0 + 0.5 * x * x

    @njit(inline="always")
    def sinh(x: float) -> float:
        return x
else:
    log10 = _m.log10
    log = _m.log
    exp = _m.exp
    tanh = _m.tanh
    cosh = _m.cosh
    sinh = _m.sinh
