"""``sailbot bag info|recover|plot|record|play`` as a user runs them: exit codes and messages."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from bag_synth import make_sim_bag  # noqa: E402

from sail_bringup.bag.writer import BagWriter, WriterSettings  # noqa: E402
from sail_msgs_py.procs import ros_env  # noqa: E402


def sailbot(*args: str, timeout: float = 60.0) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "sail_bringup.cli.main", "bag", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=ros_env())


@pytest.fixture(scope="module")
def sim(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("cli") / "sim"
    make_sim_bag(path, duration_s=10.0)
    return path


def test_info_text_and_json(sim: Path) -> None:
    res = sailbot("info", sim)
    assert res.returncode == 0, res.stderr
    assert "Storage id:        mcap" in res.stdout and "Messages:          1001" in res.stdout
    assert "Duration:          9.901s" in res.stdout
    assert "Topic: /mission/waypoints" in res.stdout and "reliable/transient_local depth 1" in res.stdout
    info = json.loads(sailbot("info", sim, "--json").stdout)
    assert info["message_count"] == 1001
    assert {t["name"]: t["count"] for t in info["topics"]}["/gps/fix"] == 100


def test_plot_cli(sim: Path, tmp_path: Path) -> None:
    res = sailbot("plot", sim, "--out", tmp_path / "png")
    assert res.returncode == 0, res.stderr
    assert len(list((tmp_path / "png").glob("*.png"))) == 5
    bad = sailbot("plot", sim, "--out", tmp_path / "png2", "--origin", "north")
    assert bad.returncode == 2 and "--origin 'north' must be LAT,LON" in bad.stderr


def test_recover_cli_and_never_overwrites(tmp_path: Path) -> None:
    w = BagWriter(tmp_path / "crash", WriterSettings(chunk_size_bytes=1024))
    w.add_topic("/x", "std_msgs/msg/Float64")
    for i in range(500):
        w.write("/x", 1_000_000_000 + i, b"\x00\x01\x00\x00" + bytes(8))
    w.flush()
    w.abort()
    res = sailbot("recover", tmp_path / "crash")
    assert res.returncode == 0, res.stderr
    assert "recovered 500 messages" in res.stdout and "crash_recovered" in res.stdout
    again = sailbot("recover", tmp_path / "crash")
    assert again.returncode == 2 and "exists already" in again.stderr and "never" in again.stderr
    info = sailbot("info", tmp_path / "crash_recovered")
    assert "Messages:          500" in info.stdout


@pytest.mark.parametrize("action", ["info", "play", "recover", "plot"])
def test_missing_bag_is_a_clear_error(tmp_path: Path, action: str) -> None:
    extra = ["--out", str(tmp_path / "o")] if action == "plot" else []
    res = sailbot(action, tmp_path / "nope", *extra)
    assert res.returncode == 2
    assert f"sailbot bag: error: bag {tmp_path / 'nope'} does not exist" in res.stderr


def test_corrupt_mcap_is_a_clear_error(tmp_path: Path) -> None:
    (tmp_path / "bad").mkdir()
    (tmp_path / "bad" / "metadata.yaml").write_text(
        "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n  relative_file_paths: [bad_0.mcap]\n")
    (tmp_path / "bad" / "bad_0.mcap").write_bytes(b"not an mcap")
    for action in ("info", "play"):
        res = sailbot(action, tmp_path / "bad")
        assert res.returncode == 2 and f"cannot read bag {tmp_path / 'bad'}" in res.stderr, res.stderr


@pytest.mark.ros  # the empty-selection case starts rclpy before it finds nothing to play
def test_bad_options_fail_before_anything_starts(tmp_path: Path, sim: Path) -> None:
    res = sailbot("play", sim, "--rate", "0")
    assert res.returncode == 2 and "--rate 0.0 is outside (0, 1000]" in res.stderr
    res = sailbot("play", sim, "--start-offset", "99")
    assert res.returncode == 2 and "past the end of the bag" in res.stderr
    res = sailbot("play", sim, "--topics", "/nope")
    assert res.returncode == 2 and "select no topic" in res.stderr and "/gps/fix" in res.stderr
    res = sailbot("record", "-o", sim, "--all")
    assert res.returncode == 2 and "exists already" in res.stderr
    res = sailbot("record", "-o", tmp_path / "r", "--regex", "(")
    assert res.returncode == 2 and "--regex '(' is not a valid regular expression" in res.stderr
    assert not (tmp_path / "r").exists()
