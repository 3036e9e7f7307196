"""BagWriter (split rosbag2 MCAP, metadata v9), QoS conversion and option validation; no ROS."""

from __future__ import annotations

import pytest
import yaml
from rosbags.interfaces import QosDurability, QosReliability
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore

from sail_bringup.bag.errors import BagExistsError, BagOptionError, UnknownTypeError
from sail_bringup.bag.options import split_ros_args
from sail_bringup.bag.qos import make_qos, parse_qos, playback_choice, qos_from_spec, qos_to_yaml, recording_choice
from sail_bringup.bag.selection import TopicFilter, parse_remaps
from sail_bringup.bag.writer import BagWriter, WriterSettings
from sail_msgs_py import topics

STORE = get_typestore(Stores.ROS2_JAZZY)
F64 = STORE.types["std_msgs/msg/Float64"]
T0 = 1_700_000_000_000_000_000


def f64(x: float) -> bytes:
    return bytes(STORE.serialize_cdr(F64(x), "std_msgs/msg/Float64"))


def meta(path) -> dict:
    return yaml.safe_load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]


def test_metadata_v9_counts_qos_and_rosbags_reads_it(tmp_path) -> None:
    with BagWriter(tmp_path / "b") as w:
        w.add_topic(topics.CMD_RUDDER.name, topics.CMD_RUDDER.type_name, [qos_from_spec(topics.CMD_RUDDER.qos)])
        w.add_topic(topics.MISSION_WAYPOINTS.name, topics.MISSION_WAYPOINTS.type_name,
                    [qos_from_spec(topics.MISSION_WAYPOINTS.qos)])
        for i in range(250):
            w.write(topics.CMD_RUDDER.name, T0 + i * 10_000_000, f64(i * 0.01))
    m = meta(tmp_path / "b")
    assert m["version"] == 9 and m["storage_identifier"] == "mcap" and m["ros_distro"] == "jazzy"
    assert m["message_count"] == 250 and m["relative_file_paths"] == ["b_0.mcap"]
    assert m["starting_time"]["nanoseconds_since_epoch"] == T0
    assert m["duration"]["nanoseconds"] == 249 * 10_000_000
    by_name = {t["topic_metadata"]["name"]: t for t in m["topics_with_message_count"]}
    assert by_name[topics.CMD_RUDDER.name]["message_count"] == 250
    assert by_name[topics.MISSION_WAYPOINTS.name]["message_count"] == 0
    latched = by_name[topics.MISSION_WAYPOINTS.name]["topic_metadata"]["offered_qos_profiles"][0]
    assert latched["durability"] == "transient_local" and latched["depth"] == 1
    assert by_name[topics.CMD_RUDDER.name]["topic_metadata"]["type_description_hash"].startswith("RIHS01_")
    with Reader(tmp_path / "b") as r:
        vals = [STORE.deserialize_cdr(raw, c.msgtype).data for c, _, raw in r.messages()]
        qos = {c.topic: c.ext.offered_qos_profiles for c in r.connections}
    assert vals == pytest.approx([i * 0.01 for i in range(250)])
    assert qos[topics.MISSION_WAYPOINTS.name][0].durability == QosDurability.TRANSIENT_LOCAL


def test_split_by_size_and_by_duration(tmp_path) -> None:
    with BagWriter(tmp_path / "size", WriterSettings(chunk_size_bytes=4096, max_bag_size_bytes=65536)) as w:
        w.add_topic("/x", "std_msgs/msg/Float64")
        for i in range(20000):
            w.write("/x", T0 + i * 1_000_000, f64(i))
    m = meta(tmp_path / "size")
    assert len(m["files"]) >= 5
    for f in m["files"]:
        assert (tmp_path / "size" / f["path"]).stat().st_size < 65536 + 8192  # limit plus one chunk and footer
    assert sum(f["message_count"] for f in m["files"]) == 20000
    with Reader(tmp_path / "size") as r:
        assert [STORE.deserialize_cdr(raw, "std_msgs/msg/Float64").data for _, _, raw in r.messages()] == [
            float(i) for i in range(20000)]

    with BagWriter(tmp_path / "dur", WriterSettings(max_bag_duration_s=2.0)) as w:
        w.add_topic("/x", "std_msgs/msg/Float64")
        for i in range(100):
            w.write("/x", T0 + i * 100_000_000, f64(i))  # 10 s at 10 Hz
    m = meta(tmp_path / "dur")
    assert [f["message_count"] for f in m["files"]] == [20, 20, 20, 20, 20]
    assert all(f["duration"]["nanoseconds"] == 1_900_000_000 for f in m["files"])


def test_flush_period_puts_messages_on_disk(tmp_path) -> None:
    w = BagWriter(tmp_path / "f", WriterSettings(flush_period_s=0.0))
    w.add_topic("/x", "std_msgs/msg/Float64")
    path = tmp_path / "f" / "f_0.mcap"
    size0 = path.stat().st_size
    w.write("/x", T0, f64(1.0))
    assert path.stat().st_size > size0  # flushed at once: a SIGKILL now would lose nothing
    w.close()


def test_existing_output_refused_and_overwrite_only_replaces_bags(tmp_path) -> None:
    (tmp_path / "b").mkdir()
    with pytest.raises(BagExistsError, match=r"exists already.*--overwrite"):
        BagWriter(tmp_path / "b")
    (tmp_path / "b" / "notes.txt").write_text("precious")
    with pytest.raises(BagExistsError, match="not a bag directory"):
        BagWriter(tmp_path / "b", overwrite=True)
    (tmp_path / "b" / "notes.txt").unlink()
    (tmp_path / "b" / "b_0.mcap").write_bytes(b"old")
    BagWriter(tmp_path / "b", overwrite=True).close()
    assert meta(tmp_path / "b")["message_count"] == 0


def test_unknown_type_and_bad_settings(tmp_path) -> None:
    w = BagWriter(tmp_path / "u")
    with pytest.raises(UnknownTypeError, match="my_pkg/msg/Nope"):
        w.add_topic("/n", "my_pkg/msg/Nope")
    w.add_topic("/n", "my_pkg/msg/Nope", msgdef="float64 x\n", rihs01="RIHS01_00")  # explicit definition works
    with pytest.raises(BagOptionError, match="already registered"):
        w.add_topic("/n", "my_pkg/msg/Nope", msgdef="float64 x\n", rihs01="RIHS01_00")
    with pytest.raises(BagOptionError, match="not registered"):
        w.write("/other", T0, b"")
    w.close()
    for kw, text in (({"chunk_size_bytes": 10}, "chunk_size_bytes"), ({"max_bag_size_bytes": 100}, "max_bag_size"),
                     ({"compression": "lz5"}, "compression"), ({"flush_period_s": -1.0}, "flush_period_s")):
        with pytest.raises(BagOptionError, match=text):
            WriterSettings(**kw)


def test_zstd_chunks_read_back(tmp_path) -> None:
    with BagWriter(tmp_path / "z", WriterSettings(compression="zstd")) as w:
        w.add_topic("/x", "std_msgs/msg/Float64")
        for i in range(1000):
            w.write("/x", T0 + i, f64(0.0))
    from mcap.reader import make_reader

    with open(tmp_path / "z" / "z_0.mcap", "rb") as fh:
        reader = make_reader(fh)
        assert sum(1 for _ in reader.iter_messages()) == 1000
        assert {c.compression for c in reader.get_summary().chunk_indexes} == {"zstd"}


def test_qos_choices_match_ros2_bag() -> None:
    rel = make_qos("reliable", "volatile", 10)
    be = make_qos("best_effort", "volatile", 5)
    latched = make_qos("reliable", "transient_local", 1)
    assert recording_choice([rel, be], 100).reliability == "best_effort"
    assert recording_choice([rel, rel], 100).reliability == "reliable"
    assert recording_choice([latched, rel], 100).durability == "volatile"
    assert recording_choice([latched], 100).durability == "transient_local"
    assert playback_choice([be]).reliability == "best_effort"
    assert playback_choice([be, rel]).reliability == "reliable"
    assert playback_choice([latched]).durability == "transient_local"
    assert playback_choice([]).reliability == "reliable"
    back = parse_qos(qos_to_yaml([latched, be]))
    assert back == [latched, be]
    assert back[1].reliability == QosReliability.BEST_EFFORT


def test_selection_and_remaps() -> None:
    f = TopicFilter(regex=r"^/gps/", exclude=r"vel$")
    assert f.select(["/gps/fix", "/gps/vel", "/imu/data"]) == ["/gps/fix"]
    assert TopicFilter().select(["/a", "/_hidden/b"]) == ["/a"]
    assert TopicFilter(topics=("gps/fix",)).select(["/gps/fix", "/x"]) == ["/gps/fix"]
    with pytest.raises(BagOptionError, match=r"--regex '\(' is not a valid regular expression"):
        TopicFilter(regex="(")
    assert parse_remaps(["/a:=/b", "c:=d"]) == {"/a": "/b", "/c": "/d"}
    with pytest.raises(BagOptionError, match="OLD:=NEW"):
        parse_remaps(["/a=/b"])
    assert split_ros_args(["p", "--remap", "/a:=/b", "--ros-args", "-r", "__ns:=/x", "--", "--loop"]) == (
        ["--remap", "/a:=/b", "--loop"], ["p", "--ros-args", "-r", "__ns:=/x"])
