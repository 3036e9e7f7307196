"""Branch-free scalar math that LLVM can vectorise: the ``math`` of the vector kernels (:mod:`sail_sim.vector`).

numba compiles ``math.sin`` and its kin to calls of the C library, one value at a time; this
llvmlite's LLVM has no vector math library (no SVML), so a loop over boats that makes such calls
stays scalar. The functions here are plain floating-point arithmetic with selects instead of
branches, and LLVM turns a loop over boats calling them into AVX-512/AVX2 code (8 or 4 boats an
instruction). Used as a stand-in for the :mod:`math` module (:meth:`sail_sim.jit.Kernel.math_variant`),
so it has the names the kernels use: the constants and ``floor``/``fabs``/... pass through.

Algorithms: fdlibm's (Sun Microsystems, 1993), whose minimax coefficients they use, without its
table lookups and special-case branches:
- ``sin``/``cos``: Cody-Waite reduction by ``pi/2``, its products exact for ``|x| < 2^20 pi/2`` (about
  1.6e6 rad: every angle the model takes, a wave phase after 10 days included), then the kernel
  polynomials on ``[-pi/4, pi/4]``;
- ``atan2``: reduction to ``[0, tan(pi/8)]`` and the ``atan`` polynomial;
- ``log``: the exponent and mantissa from the bits, fdlibm's ``log`` polynomial on
  ``[sqrt(1/2), sqrt(2)]``; ``log10 = log / ln(10)``;
- ``exp``: reduction by ``ln 2``, the Remez polynomial, scaling by ``2^k`` through the bits
  (``|x| <= 708``: the result saturates to 0 or ``inf`` outside);
- ``tanh`` from ``exp`` (``1 - 2 / (exp(2|x|) + 1)``, signed; absolute error about 2e-16), ``cosh``
  and ``sinh`` from ``exp`` (``sinh`` by its Taylor polynomial below 0.5);
- ``pow(x, y) = exp(y log x)`` for ``x >= 0``.

Errors against the C library (``test_vecmath``): a few units in the last place (sin, cos, atan2,
log, exp), ``pow`` about ``|y ln x|`` of them. Inputs outside a function's real domain (``log`` of
a negative number, ``pow`` of one) give NaN, as the C library does; infinities and NaNs are not
otherwise special-cased (the model never passes them: the divergence bounds stop a run first).
Callable from numba-compiled code only (the bit casts are numba intrinsics).
"""

from __future__ import annotations

import math as _m
from typing import Any

from numba import njit
from numba.core import types
from numba.extending import intrinsic

_inline = njit(inline="always", error_model="numpy")
"""numba's own decorator (not :func:`sail_sim.jit.njit`: no ahead-of-time export), inlined into its callers."""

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
copysign = _m.copysign
radians = _m.radians
degrees = _m.degrees
hypot = _m.hypot

# Cody-Waite split of pi/2 (fdlibm's pio2_1, pio2_1t): k * _PIO2_HI is exact for |k| < 2^20
_PIO2_HI = 1.57079632673412561417e+00
_PIO2_LO = 6.07710050650619224932e-11
_PIO4_HI = 7.85398163397448278999e-01
_PIO4_LO = 3.06161699786838301793e-17
_PIO2_ATAN_HI = 1.57079632679489655800e+00
_PIO2_ATAN_LO = 6.12323399573676603587e-17
_TAN_PI_8 = 0.41421356237309503
_LN2_HI = 6.93147180369123816490e-01
_LN2_LO = 1.90821492927058770002e-10
_INV_LN2 = 1.44269504088896338700e+00
_INV_LN10 = 0.43429448190325182765
_SQRT2 = 1.41421356237309504880
_EXP_MAX = 709.78
_EXP_MIN = -708.39


def _bitcast(src: Any, dst: Any) -> Any:
    """A numba intrinsic that reinterprets the bits of a ``src`` value as a ``dst`` (no conversion)."""
    def typer(typingctx: Any, x: Any) -> Any:
        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            return builder.bitcast(args[0], context.get_value_type(dst))

        return dst(src), codegen

    typer.__name__ = typer.__qualname__ = f"bitcast_{src}_to_{dst}"
    return intrinsic(typer)


_bits: Any = _bitcast(types.float64, types.int64)
"""The IEEE-754 bits of a float64 as an int64."""
_from_bits: Any = _bitcast(types.int64, types.float64)
"""The float64 whose IEEE-754 bits are an int64."""


@_inline
def _sin_kernel(r: float) -> float:
    """sin(r), ``|r| <= pi/4`` (fdlibm ``__kernel_sin`` coefficients)."""
    z = r * r
    return r + r * z * (-1.66666666666666324348e-01 + z * (8.33333333332248946124e-03 + z * (
        -1.98412698298579493134e-04 + z * (2.75573137070700676789e-06 + z * (
            -2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))))


@_inline
def _cos_kernel(r: float) -> float:
    """cos(r), ``|r| <= pi/4`` (fdlibm ``__kernel_cos`` coefficients, its ``1 - z/2`` split)."""
    z = r * r
    p = z * z * (4.16666666666666019037e-02 + z * (-1.38888888888741095749e-03 + z * (
        2.48015872894767294178e-05 + z * (-2.75573143513906633035e-07 + z * (
            2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))))
    hz = 0.5 * z
    w = 1.0 - hz
    return w + (((1.0 - w) - hz) + p)


@_inline
def _quadrant(x: float) -> tuple[float, float]:
    """``(r, k)`` with ``x = k pi/2 + r``, ``|r| <= pi/4`` (k a whole float)."""
    k = _m.floor(x * (2.0 / _m.pi) + 0.5)
    return (x - k * _PIO2_HI) - k * _PIO2_LO, k


@_inline
def _sin_q(r: float, k: float) -> float:
    """sin(k pi/2 + r) from the reduced argument, by selects on k mod 4."""
    half = 0.5 * k
    odd = half != _m.floor(half)
    quarter = 0.25 * k
    negate = quarter - _m.floor(quarter) >= 0.5
    v = _cos_kernel(r) if odd else _sin_kernel(r)
    return -v if negate else v


@_inline
def sin(x: float) -> float:
    """sin(x), rad."""
    r, k = _quadrant(x)
    return _sin_q(r, k)


@_inline
def cos(x: float) -> float:
    """cos(x), rad: sin of the same reduced argument one quadrant on (no rounding of ``x + pi/2``)."""
    r, k = _quadrant(x)
    return _sin_q(r, k + 1.0)


@_inline
def _atan_kernel(t: float) -> float:
    """atan(t), ``|t| <= 7/16`` (fdlibm's polynomial)."""
    z = t * t
    w = z * z
    s1 = z * (3.33333333333329318027e-01 + w * (1.42857142725034663711e-01 + w * (9.09088713343650656196e-02 + w * (
        6.66107313738753120669e-02 + w * (4.97687799461593236017e-02 + w * 1.62858201153657823623e-02)))))
    s2 = w * (-1.99999999998764832476e-01 + w * (-1.11111104054623557880e-01 + w * (-7.69187620504482999495e-02 + w * (
        -5.83357013379057348645e-02 + w * -3.65315727442169155270e-02))))
    return t - t * (s1 + s2)


@_inline
def atan2(y: float, x: float) -> float:
    """atan2(y, x) in [-pi, pi], rad (``atan2(0, 0) = 0``, ``atan2(0, -x) = pi``)."""
    ax = abs(x)
    ay = abs(y)
    hi = max(ax, ay)
    lo = min(ax, ay)
    t = lo / hi if hi > 0.0 else 0.0
    big = t > _TAN_PI_8
    tr = (t - 1.0) / (t + 1.0) if big else t
    a = (_PIO4_HI + (_atan_kernel(tr) + _PIO4_LO)) if big else _atan_kernel(tr)
    a = (_PIO2_ATAN_HI - (a - _PIO2_ATAN_LO)) if ay > ax else a
    a = _m.pi - a if x < 0.0 else a
    return -a if y < 0.0 or (y == 0.0 and _bits(y) < 0) else a


@_inline
def log(x: float) -> float:
    """Natural logarithm (NaN below 0, -inf at 0; normal numbers: subnormals are taken as 0)."""
    b = _bits(x)
    ex = (b >> 52) - 1023
    m = _from_bits((b & 0x000FFFFFFFFFFFFF) | 0x3FF0000000000000)  # the mantissa in [1, 2)
    up = m > _SQRT2
    m = 0.5 * m if up else m
    k = float(ex + 1 if up else ex)
    f = m - 1.0
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    t1 = w * (3.999999999940941908e-01 + w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01))
    t2 = z * (6.666666666666735130e-01 + w * (2.857142874366239149e-01 + w * (
        1.818357216161805012e-01 + w * 1.479819860511658591e-01)))
    hfsq = 0.5 * f * f
    v = k * _LN2_HI - ((hfsq - (s * (hfsq + (t1 + t2)) + k * _LN2_LO)) - f)
    v = -_m.inf if x < 2.2250738585072014e-308 else v
    v = _m.nan if x < 0.0 else v
    return x if x != x else v  # NaN in, NaN out


@_inline
def log10(x: float) -> float:
    """Base-10 logarithm."""
    return log(x) * _INV_LN10


@_inline
def exp(x: float) -> float:
    """e^x (0 below -708.39, inf above 709.78)."""
    xc = min(max(x, _EXP_MIN), _EXP_MAX)
    k = _m.floor(xc * _INV_LN2 + 0.5)
    hi = xc - k * _LN2_HI
    lo = k * _LN2_LO
    r = hi - lo
    z = r * r
    c = r - z * (1.66666666666666019037e-01 + z * (-2.77777777770155933842e-03 + z * (
        6.61375632143793436117e-05 + z * (-1.65339022054652515390e-06 + z * 4.13813679705723846039e-08))))
    y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi)
    ki = int(k)
    # 2^k in two halves, so that k = 1024 (x near the top) and k < -1022 stay representable
    k1 = ki >> 1
    v = y * _from_bits((k1 + 1023) << 52) * _from_bits((ki - k1 + 1023) << 52)
    v = 0.0 if x < _EXP_MIN else v
    v = _m.inf if x > _EXP_MAX else v
    return x if x != x else v  # NaN in, NaN out


@_inline
def tanh(x: float) -> float:
    """Hyperbolic tangent (absolute error about 2e-16, at most 4e-16; relative error grows as x -> 0)."""
    ax = min(abs(x), 40.0)
    v = 1.0 - 2.0 / (exp(2.0 * ax) + 1.0)
    return -v if x < 0.0 else v


@_inline
def cosh(x: float) -> float:
    """Hyperbolic cosine."""
    ex = exp(min(abs(x), 710.0))
    return 0.5 * ex + 0.5 / ex


@_inline
def sinh(x: float) -> float:
    """Hyperbolic sine (a Taylor polynomial below 0.5 in magnitude, where ``(e^x - e^-x) / 2`` cancels)."""
    ax = abs(x)
    ex = exp(min(ax, 710.0))
    big = 0.5 * ex - 0.5 / ex
    z = x * x
    small = ax * (1.0 + z / 6.0 * (1.0 + z / 20.0 * (1.0 + z / 42.0 * (1.0 + z / 72.0 * (1.0 + z / 110.0 * (
        1.0 + z / 156.0 * (1.0 + z / 210.0)))))))  # to x^15: the next term is below 1e-19 of the sum
    v = small if ax < 0.5 else big
    return -v if x < 0.0 else v


@_inline
def pow(x: float, y: float) -> float:
    """``x ** y`` for ``x >= 0`` (``0 ** y`` is 0 for ``y > 0``, 1 for ``y == 0``); NaN for ``x < 0``."""
    v = exp(y * log(x))
    v = (1.0 if y == 0.0 else (0.0 if y > 0.0 else _m.inf)) if x == 0.0 else v
    return _m.nan if x < 0.0 else v


@_inline
def sqrt(x: float) -> float:
    """The processor's square root (an instruction, vectorised as it is)."""
    return _m.sqrt(x)
