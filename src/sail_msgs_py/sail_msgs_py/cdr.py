"""Peek at a serialized ROS 2 message (CDR bytes, as a ``raw=True`` subscription delivers them).

A node that needs one message in ten (a 1 Hz sensor fed 10 Hz odometry) reads
the stamp here and decodes only the messages it uses: deserializing a
``nav_msgs/Odometry`` in rclpy costs 50-300 us, this costs under 1 us. The
messages' fields are written and read in :mod:`sail_msgs_py.wire`.

Layout: a 4-byte encapsulation header (XCDR1 as rmw_fastrtps writes it:
``00 01`` little-endian, ``00 00`` big-endian; plain XCDR2: ``00 07``, ``00 06``;
then two option bytes), then the message. A message whose first field is a
``std_msgs/Header`` starts with its ``builtin_interfaces/Time`` stamp:
``int32 sec`` and ``uint32 nanosec``, at the same place in all four. No rclpy
import.
"""

from __future__ import annotations

import struct

from sail_msgs_py.errors import CdrError

_ENCAPSULATION = {b"\x00\x01": "<", b"\x00\x00": ">", b"\x00\x07": "<", b"\x00\x06": ">"}
_STAMP_LE = struct.Struct("<iI")
_STAMP_BE = struct.Struct(">iI")


def byte_order(data: bytes | bytearray | memoryview) -> str:
    """The :mod:`struct` byte order of serialized CDR bytes (``<`` or ``>``), from their encapsulation."""
    if len(data) < 12:
        raise CdrError(f"serialized message of {len(data)} bytes is too short for a header stamp (needs 12)")
    order = _ENCAPSULATION.get(bytes(data[:2]))
    if order is None:
        raise CdrError(f"unknown CDR encapsulation {bytes(data[:2]).hex()}; allowed: 0001 (CDR_LE), 0000 (CDR_BE), "
                       "0007 (CDR2_LE), 0006 (CDR2_BE)")
    return order


def header_stamp_ns(data: bytes | bytearray | memoryview) -> int:
    """The ``header.stamp`` of a serialized stamped message (first field a std_msgs/Header, or a
    ``rosgraph_msgs/Clock``), integer nanoseconds."""
    sec, nanosec = (_STAMP_LE if byte_order(data) == "<" else _STAMP_BE).unpack_from(data, 4)
    return int(sec) * 1_000_000_000 + int(nanosec)


def header_stamp_s(data: bytes | bytearray | memoryview) -> float:
    """:func:`header_stamp_ns` in s: integer nanoseconds over 1e9, as :func:`sail_msgs_py.msgconv.stamp_to_s`."""
    return header_stamp_ns(data) / 1_000_000_000
