"""The player over real DDS: bags played to a separate subscriber process, timing measured."""

from __future__ import annotations

import json
import re
import signal
import sys
import time
import uuid
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from bag_handmade import make_handmade_mcap  # noqa: E402
from bag_procs import expected  # noqa: E402

from sail_bringup.bag.qos import qos_from_spec  # noqa: E402
from sail_bringup.bag.writer import BagWriter  # noqa: E402
from sail_msgs_py import topics  # noqa: E402

pytestmark = pytest.mark.ros
PLAYER = "sail_bringup.bag.player_node"
T0_NS = 1_700_000_000_000_000_000


def navsat_bag(path: Path, duration_s: float, rate_hz: float, topic: str = "/gps/fix", seed: int = 1,
               storage: str = "ours") -> np.ndarray:
    """A bag of NavSatFix following bag_procs.expected, with jittered stamps; returns the stamps (ns)."""
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    T = store.types
    n = int(duration_s * rate_hz)
    rng = np.random.default_rng(seed)
    stamps = T0_NS + (np.arange(n) * 1e9 / rate_hz + rng.uniform(0, 0.3e9 / rate_hz, n)).astype(np.int64)

    def raw(i: int) -> bytes:
        e = expected(i)
        cov = np.zeros(9)
        cov[0] = e["cov0"]
        msg = T["sensor_msgs/msg/NavSatFix"](
            T["std_msgs/msg/Header"](T["builtin_interfaces/msg/Time"](i, 0), "gps"),
            T["sensor_msgs/msg/NavSatStatus"](0, 1), e["latitude"], e["longitude"], e["altitude"], cov, 0)
        return bytes(store.serialize_cdr(msg, "sensor_msgs/msg/NavSatFix"))

    qos = [qos_from_spec(topics.RELIABLE_QOS)]
    if storage == "sqlite3":  # as a real rosbag2 (sqlite3 plugin, metadata v8) bag is laid out
        from rosbags.rosbag2 import StoragePlugin, Writer

        with Writer(path, version=8, storage_plugin=StoragePlugin.SQLITE3) as w:
            conn = w.add_connection(topic, "sensor_msgs/msg/NavSatFix", typestore=store, offered_qos_profiles=qos)
            for i, t in enumerate(stamps):
                w.write(conn, int(t), raw(i))
    else:
        with BagWriter(path) as w:
            w.add_topic(topic, "sensor_msgs/msg/NavSatFix", qos)
            for i, t in enumerate(stamps):
                w.write(topic, int(t), raw(i))
    return stamps


@pytest.fixture
def ns() -> str:
    """A namespace of this test's own for the topics it plays. The tests of one xdist worker share a
    ROS_DOMAIN_ID: a process of an earlier test still subscribed to a plain ``/gps/fix`` (in its DDS
    teardown, say) would count as the player's subscriber, so the player could play and finish before
    this test's subscriber has matched."""
    return f"/t{uuid.uuid4().hex[:12]}"


def start_sub(node_procs, tmp_path: Path, count: int, *args: str, name: str = "sub", topic: str = "/gps/fix"):
    out = tmp_path / f"{name}.json"
    proc = node_procs.start_python(name, "bag_procs", ["sub", "--topic", topic, "--count", str(count),
                                                       "--idle-timeout", "8", "--out", str(out), *args], cwd=HERE)
    proc.wait_for_log("subscribed", 20.0)
    return proc, out


def play(node_procs, bag: Path, *args: str, name: str = "player"):
    return node_procs.start_python(name, PLAYER, [str(bag), "--wait-for-subscribers", "15", *args])


def received(out: Path) -> np.ndarray:
    return np.asarray(json.loads(out.read_text()), dtype=np.int64).reshape(-1, 2)


def played_seconds(player) -> float:
    m = re.search(r"played (\d+) messages on \d+ topics in ([0-9.]+) s", player.log_text())
    assert m, player.tail()
    return float(m.group(2))


def timing_errors_ms(stamps_ns: np.ndarray, got: np.ndarray, rate: float) -> np.ndarray:
    """|arrival - scheduled arrival| per message (ms), the schedule being the bag's spacing / rate.

    The constant part (transport latency, and where the schedule starts) is removed with the median
    offset, so what is left is the player's timing error as the subscriber sees it.
    """
    seq, recv = got[:, 0], got[:, 1]
    want = (stamps_ns[seq] - stamps_ns[seq[0]]) / rate
    offset = (recv - recv[0]) - want
    return np.abs(offset - np.median(offset)) / 1e6


def test_20s_bag_at_rate_5_delivers_everything_in_order(node_procs, tmp_path: Path, ns: str) -> None:
    """Completeness and order only: the play time and the arrival timing are measured by bench/bag.py."""
    stamps = navsat_bag(tmp_path / "b20", 20.0, 100.0, topic=f"{ns}/gps/fix")
    sub, out = start_sub(node_procs, tmp_path, len(stamps), topic=f"{ns}/gps/fix")
    player = play(node_procs, tmp_path / "b20", "--rate", "5")
    assert player.wait(60.0) == 0, player.tail()
    assert sub.wait(30.0) == 0
    got = received(out)
    assert got[:, 0].tolist() == list(range(len(stamps)))
    assert played_seconds(player) > 0.0


def test_handmade_mcap_from_another_tool_plays(node_procs, tmp_path: Path, ns: str) -> None:
    mcap = make_handmade_mcap(tmp_path / "foreign" / "capture.mcap", count=200, rate_hz=100.0, topic=f"{ns}/gps/fix")
    sub, out = start_sub(node_procs, tmp_path, 200, topic=f"{ns}/gps/fix")
    player = play(node_procs, mcap.parent, "--rate", "2", "--exclude", "^/cmd/")
    assert player.wait(60.0) == 0, player.tail()
    assert sub.wait(30.0) == 0
    got = received(out)
    assert got[:, 0].tolist() == list(range(200))
    assert "played 200 messages on 1 topics" in player.log_text()


def test_sqlite3_rosbag2_bag_plays(node_procs, tmp_path: Path, ns: str) -> None:
    navsat_bag(tmp_path / "db3bag", 1.0, 100.0, topic=f"{ns}/gps/fix", storage="sqlite3")
    assert list((tmp_path / "db3bag").glob("*.db3"))
    sub, out = start_sub(node_procs, tmp_path, 100, topic=f"{ns}/gps/fix")
    player = play(node_procs, tmp_path / "db3bag", "--rate", "4")
    assert player.wait(60.0) == 0, player.tail()
    assert sub.wait(30.0) == 0
    assert received(out)[:, 0].tolist() == list(range(100))


def test_clock_remap_and_start_offset(node_procs, tmp_path: Path, ns: str) -> None:
    stamps = navsat_bag(tmp_path / "b2", 3.0, 100.0, topic=f"{ns}/gps/fix", seed=3)
    sub, out = start_sub(node_procs, tmp_path, 300, topic=f"{ns}/replayed/fix")
    clk, clk_out = start_sub(node_procs, tmp_path, 100000, "--kind", "clock", "--qos", "best_effort",
                             "--idle-timeout", "3", name="clock", topic=topics.CLOCK.name)
    player = play(node_procs, tmp_path / "b2", "--remap", f"{ns}/gps/fix:={ns}/replayed/fix", "--start-offset", "1.0",
                  "--clock", "50")
    assert player.wait(60.0) == 0, player.tail()
    assert sub.wait(30.0) == 0 and clk.wait(30.0) == 0
    seqs = received(out)[:, 0]
    first = int(np.searchsorted(stamps, stamps[0] + 1_000_000_000))
    assert seqs.tolist() == list(range(first, len(stamps)))
    clock = received(clk_out)
    assert len(clock) >= 30  # 2 s at 50 Hz: best effort and depth 1, so not necessarily all 100
    assert np.all(np.diff(clock[:, 0]) >= 0)
    assert stamps[0] + 0.95e9 <= clock[0, 0] and clock[-1, 0] <= stamps[-1] + 0.1e9


def test_loop_until_sigint(node_procs, tmp_path: Path, ns: str) -> None:
    navsat_bag(tmp_path / "short", 0.5, 100.0, topic=f"{ns}/gps/fix")
    sub, out = start_sub(node_procs, tmp_path, 120, topic=f"{ns}/gps/fix")
    player = play(node_procs, tmp_path / "short", "--loop", "--rate", "2")
    assert sub.wait(30.0) == 0
    player.signal(signal.SIGINT)
    assert player.wait(15.0) == 0, player.tail()
    seqs = received(out)[:, 0]
    assert seqs[:50].tolist() == list(range(50)) and seqs[50:100].tolist() == list(range(50))


def test_unknown_type_is_a_clear_error(node_procs, tmp_path: Path) -> None:
    with BagWriter(tmp_path / "custom") as w:
        w.add_topic("/custom", "my_sail_pkg/msg/Thing", msgdef="float64 x\n", rihs01="")
        w.write("/custom", T0_NS, b"\x00\x01\x00\x00" + bytes(8))
    player = node_procs.start_python("player_bad", PLAYER, [str(tmp_path / "custom")])
    assert player.wait(30.0) == 2
    log = player.log_text()
    assert "my_sail_pkg/msg/Thing" in log and "/custom" in log and "--exclude" in log


def test_qos_from_metadata_keeps_a_latched_topic_latched(node_procs, tmp_path: Path) -> None:
    """A topic recorded as transient local is replayed transient local: a late subscriber still gets it."""
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_JAZZY)
    T = store.types
    fix = T["sensor_msgs/msg/NavSatFix"](T["std_msgs/msg/Header"](T["builtin_interfaces/msg/Time"](42, 0), "gps"),
                                         T["sensor_msgs/msg/NavSatStatus"](0, 1), 1.0, 2.0, 3.0, np.zeros(9), 0)
    raw = bytes(store.serialize_cdr(fix, "sensor_msgs/msg/NavSatFix"))
    with BagWriter(tmp_path / "latched") as w:
        w.add_topic("/latched/fix", "sensor_msgs/msg/NavSatFix", [qos_from_spec(topics.LATCHED_QOS)])
        w.add_topic("/other/fix", "sensor_msgs/msg/NavSatFix", [qos_from_spec(topics.RELIABLE_QOS)])
        w.write("/latched/fix", T0_NS, raw)
        for i in range(1, 41):
            w.write("/other/fix", T0_NS + i * 100_000_000, raw)  # 4 s more of playback
    player = node_procs.start_python("player", PLAYER, [str(tmp_path / "latched")])
    time.sleep(2.0)  # the latched message was published long before the subscriber exists
    sub, out = start_sub(node_procs, tmp_path, 1, "--latched", topic="/latched/fix")
    assert sub.wait(30.0) == 0
    assert received(out)[:, 0].tolist() == [42]
    assert player.wait(30.0) == 0
