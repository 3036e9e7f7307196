"""``sailbot open-loop``'s CSV writer thread: the rows in order, the bytes of the row format, errors raised."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from sail_bringup.cli.open_loop import _ROW, BUFFERS, CHUNK_STEPS, EDGE_STEPS, _ChunkWriter, chunk_steps


def test_the_chunk_writer_keeps_the_order_and_raises_a_write_error(tmp_path: Path) -> None:
    """Chunks recorded into the writer's buffers come out in order, as the row format gives them; a write
    error reaches the caller; the thread switch interval is restored."""
    cols = [3, 0, 7, 1, 2, 4, 5, 6, 8, 9, 10, 11]
    rng = np.random.default_rng(1)
    path = tmp_path / "rows.csv"
    interval_s = sys.getswitchinterval()
    expected = []
    with path.open("w", newline="") as f:
        w = _ChunkWriter(f, cols, rows=40, n_outputs=12)
        for j in range(3 * BUFFERS + 1):
            rec_t, rec = buf = w.buffer()
            done = 40 - j  # chunks of different lengths, the buffers reused
            rec_t[:] = j * 40 + np.arange(40) * 0.05
            rec[:] = rng.normal(size=rec.shape) * 10.0 ** rng.integers(-9, 9, size=rec.shape)
            expected += [_ROW % (rec_t[i], *rec[i, 0, cols]) for i in range(done)]
            w.put(buf, done)
        w.close()
    assert path.read_bytes().decode() == "".join(expected)
    assert sys.getswitchinterval() == interval_s
    with path.open("r") as f:  # a file that cannot be written: the error reaches the caller
        w = _ChunkWriter(f, cols, rows=40, n_outputs=12)
        buf = w.buffer()
        buf[1][:] = 1.0
        w.put(buf, 40)
        with pytest.raises(OSError, match="not writable"):
            w.close()
        w.close()  # raised once
    assert sys.getswitchinterval() == interval_s


@pytest.mark.parametrize("n", [1, EDGE_STEPS, EDGE_STEPS + 1, 3 * EDGE_STEPS, CHUNK_STEPS, CHUNK_STEPS + 1,
                               CHUNK_STEPS + EDGE_STEPS + 1, 30000, 30001, 123457])
def test_chunks_cover_the_run_small_at_both_ends(n: int) -> None:
    sizes = []
    while (k := sum(sizes)) < n:
        sizes.append(chunk_steps(k, n))
    assert sum(sizes) == n
    assert all(1 <= m <= CHUNK_STEPS for m in sizes)
    assert sizes[0] <= EDGE_STEPS and sizes[-1] <= EDGE_STEPS  # little unoverlapped physics or formatting
    if n >= 4 * CHUNK_STEPS:
        assert sizes.count(CHUNK_STEPS) >= len(sizes) - 8  # long runs go at the full chunk
