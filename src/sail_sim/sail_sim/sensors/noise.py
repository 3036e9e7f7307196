"""The sensors' white noise: one numpy Generator's unit normal draws, drawn a block at a time.

An emulator draws a few unit normals per sample (the IMU ten, the GPS two or four). One
``Generator.standard_normal(k)`` call costs about a microsecond whatever ``k``, so
:class:`NormalStream` draws :data:`BLOCK` at a time and hands them out as Python floats, in order.
A Generator's standard normals are one sequence whatever the grouping of the calls: each value takes
the bits it needs from the bit generator and nothing is carried from one call to the next (numpy's
ziggurat), so ``take(a)`` then ``take(b)`` gives the values ``standard_normal(a)`` then
``standard_normal(b)`` would (``test_sensors_noise.py`` checks this bit for bit). Only the generator's
own state runs ahead of the values handed out: an emulator's generator must not be shared.
No rclpy import.
"""

from __future__ import annotations

import numpy as np

BLOCK = 256
"""Unit normals drawn per call of the generator."""


class NormalStream:
    """Unit normal draws of ``rng`` as Python floats, in the generator's order (see the module docstring)."""

    __slots__ = ("_block", "_buf", "_i", "_rng")

    def __init__(self, rng: np.random.Generator, block: int = BLOCK) -> None:
        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"NormalStream needs a numpy.random.Generator, got {type(rng).__name__}")
        if not (isinstance(block, int) and block >= 1):
            raise ValueError(f"NormalStream block must be an integer >= 1, got {block!r}")
        self._rng = rng
        self._block = block
        self._buf: list[float] = []
        self._i = 0

    def take(self, k: int) -> list[float]:
        """The next ``k`` unit normals."""
        i = self._i
        j = i + k
        if j > len(self._buf):
            self._buf = self._buf[i:] + self._rng.standard_normal(max(self._block, k)).tolist()
            i, j = 0, k
        self._i = j
        return self._buf[i:j]

    def one(self) -> float:
        """The next unit normal."""
        i = self._i
        if i >= len(self._buf):
            self._buf = self._rng.standard_normal(self._block).tolist()
            i = 0
        self._i = i + 1
        return self._buf[i]
