"""open_bag on our bags, rosbag2-style sqlite3 bags, foreign MCAP files and bad input; no ROS."""

from __future__ import annotations

import struct
import sys
from pathlib import Path

import pytest
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from bag_handmade import make_handmade_mcap  # noqa: E402
from bag_procs import expected  # noqa: E402

from sail_bringup.bag.errors import BagNotFoundError, CorruptBagError  # noqa: E402
from sail_bringup.bag.info import bag_info, format_info  # noqa: E402
from sail_bringup.bag.reader import open_bag  # noqa: E402
from sail_bringup.bag.writer import BagWriter  # noqa: E402

STORE = get_typestore(Stores.ROS2_JAZZY)
T0 = 1_700_000_000_000_000_000


def f64(x: float) -> bytes:
    return bytes(STORE.serialize_cdr(STORE.types["std_msgs/msg/Float64"](x), "std_msgs/msg/Float64"))


def test_sqlite3_rosbag2_bag(tmp_path) -> None:
    with Writer(tmp_path / "db", version=8, storage_plugin=StoragePlugin.SQLITE3) as w:
        c = w.add_connection("/cmd/rudder", "std_msgs/msg/Float64", typestore=STORE)
        for i in range(30):
            w.write(c, T0 + i * 1000, f64(i))
    with open_bag(tmp_path / "db") as bag:
        assert bag.storage_id == "sqlite3" and bag.has_metadata
        assert bag.message_count == 30 and bag.topics["/cmd/rudder"].msgtype == "std_msgs/msg/Float64"
        assert [bag.deserialize(m).data for m in bag.messages()] == [float(i) for i in range(30)]
        assert bag.start_ns == T0 and bag.end_ns == T0 + 29_000


def test_foreign_mcap_file_and_directory(tmp_path) -> None:
    path = make_handmade_mcap(tmp_path / "cap" / "x.mcap", count=50, rate_hz=10.0)
    for target in (path, path.parent):
        with open_bag(target) as bag:
            assert not bag.has_metadata
            assert bag.topics["/gps/fix"].count == 50 and bag.topics["/cmd/rudder"].count == 5
            assert bag.topics["/gps/fix"].qos == ()
            fixes = [bag.deserialize(m) for m in bag.messages(["/gps/fix"])]
            assert [m.latitude for m in fixes] == [expected(i)["latitude"] for i in range(50)]
            assert bag.duration_ns == 4_900_000_000
            text = format_info(bag)
    assert "no metadata.yaml" in text and "Messages:          55" in text


def test_time_window_and_topic_filter(tmp_path) -> None:
    with BagWriter(tmp_path / "b") as w:
        w.add_topic("/a", "std_msgs/msg/Float64")
        w.add_topic("/b", "std_msgs/msg/Float64")
        for i in range(100):
            w.write("/a" if i % 2 else "/b", T0 + i * 1_000_000, f64(i))
    with open_bag(tmp_path / "b") as bag:
        got = [bag.deserialize(m).data for m in bag.messages(["/a"], start_ns=T0 + 10_000_000,
                                                            stop_ns=T0 + 20_000_000)]
        assert got == [11.0, 13.0, 15.0, 17.0, 19.0]
        info = bag_info(bag)
    assert info["message_count"] == 100 and [t["count"] for t in info["topics"]] == [50, 50]


def test_custom_type_decoded_from_the_definition_in_the_bag(tmp_path) -> None:
    with BagWriter(tmp_path / "c") as w:
        w.add_topic("/thing", "my_pkg/msg/Thing", msgdef="float64 x\nint32 n\n", rihs01="")
        w.write("/thing", T0, b"\x00\x01\x00\x00" + struct.pack("<di", 2.5, 7))  # CDR little endian
    with open_bag(tmp_path / "c") as bag:
        m = bag.deserialize(next(bag.messages()))
    assert m.x == 2.5 and m.n == 7


def test_bad_input_gets_clear_errors(tmp_path) -> None:
    with pytest.raises(BagNotFoundError, match="does not exist"):
        open_bag(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(BagNotFoundError, match=r"holds no \.mcap or \.db3"):
        open_bag(tmp_path / "empty")
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(CorruptBagError, match=r"suffix '\.txt'"):
        open_bag(tmp_path / "notes.txt")
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "bad_0.mcap").write_bytes(b"\x89MCAP0\r\n" + b"garbage" * 50)
    with pytest.raises(CorruptBagError, match="sailbot bag recover"):
        open_bag(tmp_path / "bad")
    (tmp_path / "meta").mkdir()
    (tmp_path / "meta" / "metadata.yaml").write_text("rosbag2_bagfile_information: [not, a, mapping\n")
    (tmp_path / "meta" / "meta_0.mcap").write_bytes(b"")
    with pytest.raises(CorruptBagError, match="cannot read bag"):
        open_bag(tmp_path / "meta")


ROSBAG2_JAZZY_METADATA = """\
rosbag2_bagfile_information:
  version: 9
  storage_identifier: mcap
  duration:
    nanoseconds: {duration}
  starting_time:
    nanoseconds_since_epoch: {start}
  message_count: 55
  topics_with_message_count:
    - topic_metadata:
        name: /gps/fix
        type: sensor_msgs/msg/NavSatFix
        serialization_format: cdr
        offered_qos_profiles:
          - history: keep_last
            depth: 5
            reliability: best_effort
            durability: volatile
            deadline:
              sec: 9223372036
              nsec: 854775807
            lifespan:
              sec: 9223372036
              nsec: 854775807
            liveliness: automatic
            liveliness_lease_duration:
              sec: 9223372036
              nsec: 854775807
            avoid_ros_namespace_conventions: false
        type_description_hash: RIHS01_a6f5e6cd2b45b1d8b1cfd8ac0cb3ad6a0ba8ba1ccf1ccbe52bff47c7bf1b4b05
      message_count: 50
    - topic_metadata:
        name: /cmd/rudder
        type: std_msgs/msg/Float64
        serialization_format: cdr
        offered_qos_profiles: []
        type_description_hash: RIHS01_705ba9c3d1a09df43737eb67095534de36fd426c0587779bda2bc51fe790182a
      message_count: 5
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - x.mcap
  files:
    - path: x.mcap
      starting_time:
        nanoseconds_since_epoch: {start}
      duration:
        nanoseconds: {duration}
      message_count: 55
  custom_data: ~
  ros_distro: jazzy
"""


def test_rosbag2_jazzy_style_metadata_over_a_foreign_mcap(tmp_path) -> None:
    """metadata.yaml as rosbag2 (Jazzy) lays it out, beside an MCAP another tool wrote: QoS comes from it."""
    qos_yaml = (
        "- history: keep_last\n  depth: 5\n  reliability: best_effort\n  durability: volatile\n"
        "  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n"
        "    nsec: 854775807\n  liveliness: automatic\n  liveliness_lease_duration:\n    sec: 9223372036\n"
        "    nsec: 854775807\n  avoid_ros_namespace_conventions: false"
    )
    path = make_handmade_mcap(tmp_path / "r2" / "x.mcap", count=50, rate_hz=10.0,
                              channel_metadata={"/gps/fix": {"offered_qos_profiles": qos_yaml},
                                                "/cmd/rudder": {"offered_qos_profiles": ""}})
    (path.parent / "metadata.yaml").write_text(ROSBAG2_JAZZY_METADATA.format(start=T0, duration=4_900_000_000))
    with open_bag(path.parent) as bag:
        assert bag.has_metadata and bag.ros_distro == "jazzy"
        assert bag.message_count == 55 and bag.duration_ns == 4_900_000_000
        (qos,) = bag.topics["/gps/fix"].qos
        assert qos.reliability.name == "BEST_EFFORT" and qos.depth == 5
        assert [bag.deserialize(m).header.stamp.sec for m in bag.messages(["/gps/fix"])] == list(range(50))
