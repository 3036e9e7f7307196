"""The recorder over real DDS: separate publisher processes, real files, independent readers."""

from __future__ import annotations

import re
import signal
import sys
import time
from pathlib import Path

import pytest
import yaml

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from bag_procs import expected  # noqa: E402

from sail_bringup.bag.reader import open_bag  # noqa: E402
from sail_bringup.bag.recover import recover_bag  # noqa: E402
from sail_msgs_py import topics  # noqa: E402

pytestmark = pytest.mark.ros
RECORDER = "sail_bringup.bag.recorder_node"


def start_recorder(node_procs, out: Path, *args: str, name: str = "recorder"):
    proc = node_procs.start_python(name, RECORDER, ["-o", str(out), *args])
    proc.wait_for_log(r"recording to", 20.0)
    return proc


def start_pub(node_procs, *args: str, name: str = "pub"):
    return node_procs.start_python(name, "bag_procs", ["pub", *args], cwd=HERE)


def stop(proc, sig: int = signal.SIGINT, timeout_s: float = 15.0) -> int:
    proc.signal(sig)
    return proc.wait(timeout_s)


def check_fields(decoded: list, n: int) -> None:
    """Every decoded NavSatFix equals what bag_procs published, in order 0..n-1."""
    assert len(decoded) == n
    for i, m in enumerate(decoded):
        e = expected(i)
        assert m.header.stamp.sec == e["sec"]
        assert m.latitude == e["latitude"] and m.longitude == e["longitude"] and m.altitude == e["altitude"]
        assert m.position_covariance[0] == e["cov0"]
        assert m.header.frame_id == "gps"


@pytest.mark.slow
def test_10000_messages_at_1khz_all_recorded_and_readable(node_procs, tmp_path: Path) -> None:
    from sail_bringup.bag.recorder_node import NODE_NAME as RECORDER_NODE_NAME

    out = tmp_path / "bag10k"
    rec = start_recorder(node_procs, out, "--topics", topics.GPS_FIX.name)
    # the contract's topic name (the recorder stores it): wait for the recorder itself, not any subscriber
    # of /gps/fix that another test of this worker (same ROS_DOMAIN_ID) may still have
    pub = start_pub(node_procs, "--topic", topics.GPS_FIX.name, "--count", "10000", "--rate", "1000",
                    "--qos", "reliable", "--depth", "100", "--wait-node", RECORDER_NODE_NAME)
    assert pub.wait(60.0) == 0, pub.tail()
    assert re.search(r"published 10000 in", pub.log_text())
    assert stop(rec) == 0, rec.tail()
    log = rec.log_text()
    assert f"{topics.GPS_FIX.name}: received 10000, written 10000" in log, log[-2000:]
    assert "WARNING" not in log

    meta = yaml.safe_load((out / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["storage_identifier"] == "mcap"
    assert meta["message_count"] == 10000
    (entry,) = meta["topics_with_message_count"]
    assert entry["message_count"] == 10000
    assert entry["topic_metadata"]["name"] == topics.GPS_FIX.name
    assert entry["topic_metadata"]["type"] == "sensor_msgs/msg/NavSatFix"
    assert entry["topic_metadata"]["offered_qos_profiles"][0]["reliability"] == "reliable"
    assert sum(f["message_count"] for f in meta["files"]) == 10000

    # rosbags, with the Jazzy typestore
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    with Reader(out) as r:
        assert r.message_count == 10000
        check_fields([store.deserialize_cdr(raw, c.msgtype) for c, _, raw in r.messages()], 10000)

    # mcap with the mcap_ros2 decoder (an independent CDR decoder and MCAP reader)
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    decoded = []
    for f in meta["relative_file_paths"]:
        with open(out / f, "rb") as fh:
            reader = make_reader(fh, decoder_factories=[DecoderFactory()])
            summary = reader.get_summary()
            assert summary is not None and summary.schemas
            decoded += [m for _, _, _, m in reader.iter_decoded_messages()]
    check_fields(decoded, 10000)


def test_sigterm_finalises_and_all_picks_up_late_topics(node_procs, tmp_path: Path) -> None:
    out = tmp_path / "all"
    rec = start_recorder(node_procs, out, "--all", "--exclude", "^/(rosout|parameter_events)$")
    pub1 = start_pub(node_procs, "--topic", "/early/fix", "--count", "200", "--rate", "200", name="pub1")
    assert pub1.wait(30.0) == 0, pub1.tail()
    # a topic that appears after recording started, best effort this time
    pub2 = start_pub(node_procs, "--topic", "/late/fix", "--count", "100", "--rate", "100", "--qos", "best_effort",
                     "--settle", "1.0", name="pub2")
    assert pub2.wait(30.0) == 0, pub2.tail()
    time.sleep(0.5)
    assert stop(rec, signal.SIGTERM) == 0, rec.tail()
    with open_bag(out) as bag:
        assert set(bag.topics) == {"/early/fix", "/late/fix"}
        assert bag.topics["/early/fix"].count == 200
        # best effort: the recorder matched it (a reliable subscription would get none); loopback loses
        # few, but best effort promises nothing, so only "most" is asserted
        assert bag.topics["/late/fix"].count >= 50
        assert bag.topics["/late/fix"].qos[0].reliability.name == "BEST_EFFORT"
        seqs = [bag.deserialize(m).header.stamp.sec for m in bag.messages(["/early/fix"])]
    assert seqs == list(range(200))


def test_sigkill_then_recover_salvages_the_messages(node_procs, tmp_path: Path) -> None:
    out = tmp_path / "crash"
    rec = start_recorder(node_procs, out, "--topics", "/crash/fix", "--flush-period", "0.2")
    pub = start_pub(node_procs, "--topic", "/crash/fix", "--count", "8000", "--rate", "1000")
    m = pub.wait_for_log(r"t0_monotonic=([0-9.]+)", 30.0)
    t0 = float(m.group(1))
    while time.monotonic() < t0 + 3.0:
        time.sleep(0.01)
    t_kill = time.monotonic()
    rec.signal(signal.SIGKILL)
    rec.wait(10.0)
    assert not (out / "metadata.yaml").exists()
    with pytest.raises(Exception, match="recover"):
        open_bag(out)
    before = sorted(p.name for p in out.iterdir())

    report = recover_bag(out)
    assert sorted(p.name for p in out.iterdir()) == before  # the original is untouched
    published_by = int((t_kill - 1.0 - t0) * 1000)
    assert report.message_count >= 0.95 * published_by, (report.lines(), published_by)
    with open_bag(report.output) as bag:
        seqs = [bag.deserialize(x).header.stamp.sec for x in bag.messages()]
        assert bag.has_metadata
    assert seqs == list(range(len(seqs)))  # complete messages only, in order, none invented
    assert len(seqs) == report.message_count
    stop(pub)


def test_existing_output_is_refused_and_overwrite_replaces_it(node_procs, tmp_path: Path) -> None:
    out = tmp_path / "exists"
    out.mkdir()
    (out / "metadata.yaml").write_text("old")
    proc = node_procs.start_python("rec_refused", RECORDER, ["-o", str(out), "--all"])
    assert proc.wait(30.0) == 2
    assert "exists already" in proc.log_text() and "--overwrite" in proc.log_text()
    assert (out / "metadata.yaml").read_text() == "old"
    rec = start_recorder(node_procs, out, "--all", "--overwrite", "--duration", "0.5", name="rec_over")
    assert rec.wait(30.0) == 0
    meta = yaml.safe_load((out / "metadata.yaml").read_text())
    assert meta["rosbag2_bagfile_information"]["version"] == 9


def test_split_by_duration_live(node_procs, tmp_path: Path) -> None:
    out = tmp_path / "split"
    rec = start_recorder(node_procs, out, "--topics", "/split/fix", "--max-bag-duration", "0.5")
    pub = start_pub(node_procs, "--topic", "/split/fix", "--count", "600", "--rate", "400")
    assert pub.wait(30.0) == 0
    assert stop(rec) == 0
    meta = yaml.safe_load((out / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert len(meta["relative_file_paths"]) >= 3
    assert all((out / f).exists() for f in meta["relative_file_paths"])
    assert sum(f["message_count"] for f in meta["files"]) == meta["message_count"] == 600
    for f in meta["files"]:
        assert f["duration"]["nanoseconds"] <= 0.5e9 + 5e6
    with open_bag(out) as bag:
        assert [bag.deserialize(m).header.stamp.sec for m in bag.messages()] == list(range(600))
