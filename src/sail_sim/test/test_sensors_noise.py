"""NormalStream: a Generator's unit normals drawn a block at a time are the values of drawing them call by call."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sail_sim.sensors.noise import NormalStream


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), block=st.integers(1, 40),
       sizes=st.lists(st.integers(0, 25), min_size=1, max_size=60))
def test_the_stream_gives_the_draws_of_one_call_per_request_bit_for_bit(seed: int, block: int,
                                                                        sizes: list[int]) -> None:
    """Requests of any sizes (0 means one(): a scalar draw), across block refills and requests larger than a block."""
    stream = NormalStream(np.random.default_rng(seed), block=block)
    ref = np.random.default_rng(seed)
    for k in sizes:
        if k == 0:
            got, want = [stream.one()], [float(ref.standard_normal())]
        else:
            got, want = stream.take(k), ref.standard_normal(k).tolist()
        assert all(type(x) is float for x in got)
        assert [x.hex() for x in got] == [x.hex() for x in want]


def test_the_default_block_spans_many_samples_and_the_values_are_unit_normal() -> None:
    stream = NormalStream(np.random.default_rng(3))
    draws = np.array([stream.take(10) for _ in range(5000)]).ravel()
    assert draws.size == 50_000 and len(set(draws.tolist())) == draws.size
    # mean and variance of 50,000 unit normals: 6-sigma bounds of their sampling distributions
    assert abs(draws.mean()) < 6.0 / np.sqrt(draws.size)
    assert abs(draws.var() - 1.0) < 6.0 * np.sqrt(2.0 / draws.size)


def test_bad_arguments_are_refused_naming_them() -> None:
    with pytest.raises(TypeError, match=r"NormalStream needs a numpy\.random\.Generator, got RandomState"):
        NormalStream(np.random.RandomState(1))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="NormalStream block must be an integer >= 1, got 0"):
        NormalStream(np.random.default_rng(1), block=0)
