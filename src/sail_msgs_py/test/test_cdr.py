"""The header-stamp peek agrees with rclpy's serialization and msgconv.stamp_to_s, and refuses what it cannot read."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sail_msgs_py.cdr import header_stamp_s
from sail_msgs_py.errors import CdrError
from sail_msgs_py.msgconv import stamp_to_s


@given(sec=st.integers(0, 2**31 - 1), nanosec=st.integers(0, 999_999_999))
def test_the_stamp_of_serialized_odometry_and_vectors(sec: int, nanosec: int) -> None:
    from geometry_msgs.msg import Vector3Stamped
    from nav_msgs.msg import Odometry
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    for msg in (Odometry(), Vector3Stamped()):
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
        msg.header.frame_id = "map"
        assert header_stamp_s(serialize_message(msg)) == stamp_to_s(msg.header.stamp)  # the one conversion
    clock = Clock()
    clock.clock.sec, clock.clock.nanosec = sec, nanosec
    assert header_stamp_s(serialize_message(clock)) == stamp_to_s(clock.clock) == (sec * 10**9 + nanosec) / 10**9


@pytest.mark.parametrize("encapsulation, order", [(b"\x00\x00", "big"), (b"\x00\x06", "big"),
                                                 (b"\x00\x07", "little")])
def test_big_endian_and_plain_xcdr2_bytes_are_read_too(encapsulation: bytes, order: str) -> None:
    data = encapsulation + b"\x00\x00" + (12).to_bytes(4, order) + (500_000_000).to_bytes(4, order)  # type: ignore[arg-type]
    assert header_stamp_s(data) == pytest.approx(12.5)


def test_short_or_foreign_bytes_are_refused() -> None:
    with pytest.raises(CdrError, match="5 bytes is too short"):
        header_stamp_s(b"\x00\x01\x00\x00\x01")
    with pytest.raises(CdrError, match="unknown CDR encapsulation 0003"):
        header_stamp_s(b"\x00\x03\x00\x00" + bytes(8))
    with pytest.raises(CdrError, match="unknown CDR encapsulation 0009"):  # delimited XCDR2: a DHEADER first
        header_stamp_s(b"\x00\x09\x00\x00" + bytes(12))
