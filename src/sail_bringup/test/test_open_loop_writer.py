"""``sailbot open-loop``'s CSV writer thread: the rows in order, the bytes of the row format, errors raised."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from sail_bringup.cli.open_loop import _ROW, BUFFERS, _ChunkWriter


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
