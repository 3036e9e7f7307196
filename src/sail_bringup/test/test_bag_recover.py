"""recover: crashed MCAP files (no footer, truncated anywhere) give back every complete message; no ROS."""

from __future__ import annotations

import pytest
from rosbags.typesys import Stores, get_typestore

from sail_bringup.bag.errors import BagExistsError, BagNotFoundError, CorruptBagError
from sail_bringup.bag.reader import open_bag
from sail_bringup.bag.recover import default_output, recover_bag
from sail_bringup.bag.writer import BagWriter, WriterSettings
from sail_msgs_py import topics

STORE = get_typestore(Stores.ROS2_JAZZY)
T0 = 1_700_000_000_000_000_000


def crashed_bag(path, n: int, chunk: int = 4096, split: int = 0, flush_every: int = 0,
                compression: str = "none") -> int:
    """Write n Float64 messages, then stop like a SIGKILL (no footer, no metadata). Returns n."""
    w = BagWriter(path, WriterSettings(chunk_size_bytes=chunk, max_bag_size_bytes=split, flush_period_s=3600,
                                       compression=compression))
    w.add_topic(topics.CMD_SAIL.name, topics.CMD_SAIL.type_name)
    for i in range(n):
        w.write(topics.CMD_SAIL.name, T0 + i * 1_000_000,
                bytes(STORE.serialize_cdr(STORE.types["std_msgs/msg/Float64"](float(i)), "std_msgs/msg/Float64")))
        if flush_every and (i + 1) % flush_every == 0:
            w.flush()
    w._file.bio.flush()  # what the kernel has at the kill: every chunk written so far
    w.abort()
    return n


def values(path) -> list[float]:
    with open_bag(path) as bag:
        return [bag.deserialize(m).data for m in bag.messages()]


@pytest.mark.parametrize("cut", [0, 1, 17, 500, 3000])
def test_truncated_anywhere_recovers_a_prefix(tmp_path, cut: int) -> None:
    src = tmp_path / "crash"
    crashed_bag(src, 5000, flush_every=100)
    f = src / "crash_0.mcap"
    data = f.read_bytes()
    f.write_bytes(data[: len(data) - cut])
    report = recover_bag(src)
    got = values(report.output)
    assert got == [float(i) for i in range(len(got))]  # a clean prefix, nothing invented
    # everything flushed survives except the chunk the cut went into (at most 100 messages)
    assert len(got) >= 5000 - 100 - (100 if cut else 0)
    assert report.message_count == len(got)
    assert report.files[0].complete is False and report.files[0].stopped_at
    assert not (src / "metadata.yaml").exists() and f.stat().st_size == len(data) - cut


def test_split_crash_recovers_complete_files_and_the_tail(tmp_path) -> None:
    src = tmp_path / "split"
    crashed_bag(src, 20000, split=65536, flush_every=500)
    report = recover_bag(src, tmp_path / "out")
    assert len(report.files) >= 4
    assert all(f.complete for f in report.files[:-1]) and not report.files[-1].complete
    assert report.message_count == 20000  # the last flush was at 20000
    assert values(tmp_path / "out") == [float(i) for i in range(20000)]
    assert report.output == tmp_path / "out"
    assert "recovered 20000 messages" in report.lines()[0]


def test_recover_refuses_to_overwrite_and_bad_input(tmp_path) -> None:
    src = tmp_path / "b"
    crashed_bag(src, 100, flush_every=10)
    with pytest.raises(BagExistsError, match="inside the source"):
        recover_bag(src, src)
    with pytest.raises(BagExistsError, match="inside the source"):
        recover_bag(src, src / "sub")
    default_output(src).mkdir()
    with pytest.raises(BagExistsError, match="exists already"):
        recover_bag(src)
    with pytest.raises(BagNotFoundError, match="does not exist"):
        recover_bag(tmp_path / "nope")
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "junk_0.mcap").write_bytes(b"this is not an mcap file at all" * 10)
    with pytest.raises(CorruptBagError, match="no complete message"):
        recover_bag(tmp_path / "junk")
    assert not default_output(tmp_path / "junk").exists()


def test_zstd_chunks_recover_too(tmp_path) -> None:
    crashed_bag(tmp_path / "z", 3000, flush_every=250, compression="zstd")
    report = recover_bag(tmp_path / "z")
    assert report.message_count == 3000
    assert values(report.output) == [float(i) for i in range(3000)]
