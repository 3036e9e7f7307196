"""One MCAP storage file written by ``rosbags``' MCAP storage writer, with crash-safety knobs.

``rosbags.rosbag2.storage_mcap.McapWriter`` keeps the open chunk in memory and
writes it when it exceeds a fixed 1 MiB, and names its one file after the bag.
A recorder needs more: split files (``<bag>_0.mcap``, ``<bag>_1.mcap``, ...),
a chunk size of its choosing, and a :meth:`McapFile.flush` that closes the open
chunk and hands it to the kernel (optionally ``fsync``), so that a SIGKILL or a
power loss loses at most what arrived since the last flush. Everything else
(record layout, schemas, channels with ``offered_qos_profiles``, summary and
footer) is rosbags' own code.

Schemas and channels are written inside the chunks (as rosbags does), so a
crashed file read front to back still carries every type definition that its
complete chunks need.
"""

from __future__ import annotations

import os
from collections import defaultdict
from importlib.metadata import version
from io import BytesIO
from pathlib import Path

from rosbags.interfaces import Connection
from rosbags.rosbag2.enums import CompressionMode
from rosbags.rosbag2.storage_mcap import (
    McapWriter,
    PendingChunk,
    write_record,
    write_string,
    write_uint16,
    write_uint32,
    write_uint64,
)

MCAP_MAGIC = b"\x89MCAP\x30\r\n"
OP_HEADER = 0x01
OP_MESSAGE = 0x05
RECORD_OVERHEAD_BYTES = 1 + 8 + 2 + 4 + 8 + 8
"""Bytes a message record adds to its payload (opcode, length, channel, sequence, two times)."""


class McapFile(McapWriter):
    """rosbags' MCAP writer on an explicit file path, with a chosen chunk size and explicit flushes.

    ``chunk_size_bytes`` is the uncompressed size at which the open chunk is written out;
    ``compression`` is ``CompressionMode.STORAGE`` for zstd chunks, else none.
    """

    def __init__(self, file_path: Path, compression: CompressionMode, chunk_size_bytes: int) -> None:
        # Same start as McapWriter.__init__, but on our own file name.
        self.path = Path(file_path)
        self.bio = self.path.open("xb")
        self.bio.write(MCAP_MAGIC)
        rec = BytesIO()
        write_string(rec, "ros2")
        write_string(rec, f"rosbags-{version('rosbags')}")
        write_record(self.bio, OP_HEADER, rec)
        self.schemas = []
        self.channels = []
        self.chunks = []
        self.chunk = PendingChunk(2**63 - 1, 0, BytesIO(), defaultdict(list))
        if compression == CompressionMode.STORAGE:
            from rosbags.rosbag2.storage_mcap import zstd

            self.compression = "zstd"
            self.compressor = zstd.compress
        else:
            self.compression = ""
            self.compressor = lambda x: x
        self.message_start_time = 2**63 - 1
        self.message_end_time = 0
        self.channel_stats = {}
        self.chunk_size_bytes = int(chunk_size_bytes)
        self.message_count = 0

    def write(self, connection: Connection, timestamp: int, data: bytes | memoryview) -> None:
        """Append one message (``timestamp`` in ns) to the open chunk; write the chunk when full."""
        self.message_start_time = min(timestamp, self.message_start_time)
        self.message_end_time = max(timestamp, self.message_end_time)
        self.channel_stats[connection.id] += 1
        self.message_count += 1
        chunk = self.chunk
        chunk.message_start_time = min(timestamp, chunk.message_start_time)
        chunk.message_end_time = max(timestamp, chunk.message_end_time)
        chunk.msgs[connection.id].append((timestamp, chunk.bio.tell()))
        rec = BytesIO()
        write_uint16(rec, connection.id)
        write_uint32(rec, 0)
        write_uint64(rec, timestamp)
        write_uint64(rec, timestamp)
        rec.write(data)
        write_record(chunk.bio, OP_MESSAGE, rec)
        if chunk.bio.tell() >= self.chunk_size_bytes:
            self.close_chunk()
            self.bio.flush()

    @property
    def pending_bytes(self) -> int:
        """Uncompressed bytes in the open chunk (not yet in the file)."""
        return self.chunk.bio.tell()

    @property
    def size_bytes(self) -> int:
        """Bytes written to the file so far plus the open chunk (an estimate of the final size)."""
        return self.bio.tell() + self.chunk.bio.tell()

    def flush(self, fsync: bool = False) -> None:
        """Write the open chunk (if any) and its index, and push the file to the kernel.

        After this, a SIGKILL loses nothing written so far; with ``fsync`` a power loss neither.
        """
        if self.chunk.msgs:
            self.close_chunk()
        self.bio.flush()
        if fsync:
            os.fsync(self.bio.fileno())
