"""Read any bag sailbot meets: its own, real rosbag2 ones (MCAP or sqlite3) and bare MCAP files.

:func:`open_bag` takes a rosbag2 directory (``metadata.yaml`` plus ``.mcap`` or
``.db3`` files, any metadata version rosbags reads), a directory of MCAP files
without ``metadata.yaml`` (as some tools write them), or a single ``.mcap`` /
``.db3`` file. Messages come back raw (CDR bytes) in time order, so the player
can publish them untouched; :meth:`BagReader.deserialize` decodes them with the
rosbags Jazzy typestore, extended with any type definition stored in the bag.

No rclpy here: the reader serves the player, info, recover and plot alike.
"""

from __future__ import annotations

import heapq
from collections.abc import Collection, Iterator
from dataclasses import dataclass
from pathlib import Path

from rosbags.interfaces import Connection, ConnectionExtRosbag2, MessageDefinitionFormat, Qos
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from sail_bringup.bag.errors import BagNotFoundError, CorruptBagError, UnknownTypeError

STORAGE_SUFFIXES = {".mcap": "mcap", ".db3": "sqlite3"}


@dataclass(frozen=True)
class TopicInfo:
    """One topic of a bag: type (``pkg/msg/Name``), message count, offered QoS, definition."""

    name: str
    msgtype: str
    count: int
    qos: tuple[Qos, ...]
    msgdef: str
    serialization_format: str = "cdr"


@dataclass(frozen=True)
class BagMessage:
    """One raw message: topic, type, receive stamp (ns since the epoch), CDR bytes."""

    topic: str
    msgtype: str
    t_ns: int
    data: bytes


def _storage_files(path: Path) -> list[Path]:
    files = [p for p in path.iterdir() if p.suffix in STORAGE_SUFFIXES and p.is_file()]

    def split_index(p: Path) -> tuple[int, str]:
        tail = p.stem.rsplit("_", 1)[-1]
        return (int(tail) if tail.isdigit() else -1, p.name)

    return sorted(files, key=split_index)


def _wrap(path: Path, exc: Exception) -> CorruptBagError:
    text = str(exc) or type(exc).__name__
    hint = ""
    if (path.is_dir() and not (path / "metadata.yaml").exists()) or "magic" in text.lower() or "footer" in text.lower():
        hint = f"; if the recording crashed, run `sailbot bag recover {path}`"
    return CorruptBagError(f"cannot read bag {path}: {text}{hint}")


class BagReader:
    """A bag opened for reading (see :func:`open_bag`). Use as a context manager."""

    def __init__(self, path: Path | str) -> None:
        self.path = Path(path)
        if not self.path.exists():
            raise BagNotFoundError(f"bag {self.path} does not exist (expected a bag directory or a .mcap/.db3 file)")
        if self.path.is_dir():
            self.has_metadata = (self.path / "metadata.yaml").is_file()
            self.files = _storage_files(self.path)
            if not self.files:
                raise BagNotFoundError(f"bag directory {self.path} holds no .mcap or .db3 file")
            sources = [self.path] if self.has_metadata else self.files
        else:
            if self.path.suffix not in STORAGE_SUFFIXES:
                raise CorruptBagError(
                    f"bag file {self.path} has suffix {self.path.suffix!r}; allowed: .mcap, .db3 or a bag directory"
                )
            self.has_metadata = False
            self.files = [self.path]
            sources = [self.path]
        self.storage_id = STORAGE_SUFFIXES[self.files[0].suffix]
        self._readers: list[Reader] = []
        try:
            for src in sources:
                r = Reader(src)
                r.open()
                self._readers.append(r)
        except Exception as exc:  # rosbags raises ReaderError, KeyError, struct.error... on bad files
            self.close()
            raise _wrap(self.path, exc) from exc
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        self.topics: dict[str, TopicInfo] = self._collect_topics()

    def _collect_topics(self) -> dict[str, TopicInfo]:
        out: dict[str, TopicInfo] = {}
        for r in self._readers:
            for conn in r.connections:
                qos = tuple(conn.ext.offered_qos_profiles) if isinstance(conn.ext, ConnectionExtRosbag2) else ()
                fmt = conn.ext.serialization_format if isinstance(conn.ext, ConnectionExtRosbag2) else "cdr"
                old = out.get(conn.topic)
                if old is not None and old.msgtype != conn.msgtype:
                    raise CorruptBagError(
                        f"bag {self.path}: topic {conn.topic} has two types, {old.msgtype} and {conn.msgtype}"
                    )
                count = conn.msgcount + (old.count if old else 0)
                msgdef = conn.msgdef.data if conn.msgdef.format != MessageDefinitionFormat.NONE else ""
                out[conn.topic] = TopicInfo(conn.topic, conn.msgtype, count, old.qos if old else qos,
                                            msgdef or (old.msgdef if old else ""), fmt)
        return out

    # -- summary --------------------------------------------------------------------------------

    @property
    def message_count(self) -> int:
        return sum(t.count for t in self.topics.values())

    @property
    def start_ns(self) -> int:
        """Stamp of the first message (ns since the epoch); 0 for an empty bag."""
        starts = [r.start_time for r in self._readers if r.message_count]
        return min(starts) if starts else 0

    @property
    def end_ns(self) -> int:
        """Stamp of the last message (ns since the epoch); 0 for an empty bag."""
        ends = [r.end_time - 1 for r in self._readers if r.message_count]
        return max(ends) if ends else 0

    @property
    def duration_ns(self) -> int:
        return max(0, self.end_ns - self.start_ns)

    @property
    def size_bytes(self) -> int:
        extra = [self.path / "metadata.yaml"] if self.has_metadata else []
        return sum(p.stat().st_size for p in [*self.files, *extra] if p.exists())

    @property
    def ros_distro(self) -> str:
        return next((r.ros_distro for r in self._readers if r.ros_distro), "") or ""

    # -- messages -------------------------------------------------------------------------------

    def messages(
        self, topics: Collection[str] | None = None, start_ns: int | None = None, stop_ns: int | None = None,
    ) -> Iterator[BagMessage]:
        """Raw messages of ``topics`` (all if None) with ``start_ns <= t < stop_ns``, in time order."""
        streams = []
        for r in self._readers:
            conns = [c for c in r.connections if topics is None or c.topic in topics]
            if conns:
                streams.append(self._stream(r, conns, start_ns, stop_ns))
        yield from heapq.merge(*streams, key=lambda m: m.t_ns)

    def _stream(self, r: Reader, conns: list[Connection], start_ns: int | None, stop_ns: int | None):
        try:
            for conn, t_ns, data in r.messages(conns, start=start_ns, stop=stop_ns):
                yield BagMessage(conn.topic, conn.msgtype, t_ns, bytes(data))
        except (CorruptBagError, UnknownTypeError):
            raise
        except Exception as exc:
            raise _wrap(self.path, exc) from exc

    def deserialize(self, msg: BagMessage) -> object:
        """Decode a message with the Jazzy typestore (plus the bag's own definitions)."""
        if msg.msgtype not in self.typestore.fielddefs:
            self.register_type(msg.msgtype)
        try:
            return self.typestore.deserialize_cdr(msg.data, msg.msgtype)
        except Exception as exc:
            raise CorruptBagError(
                f"bag {self.path}: cannot decode a {msg.msgtype} message on {msg.topic} at {msg.t_ns} ns: {exc}"
            ) from exc

    def register_type(self, msgtype: str) -> None:
        """Add ``msgtype`` to the typestore from the definition stored in the bag."""
        info = next((t for t in self.topics.values() if t.msgtype == msgtype), None)
        if info is None or not info.msgdef:
            raise UnknownTypeError(
                f"bag {self.path}: type {msgtype!r} is not in the ROS 2 Jazzy typestore and the bag stores no "
                "definition for it"
            )
        try:
            self.typestore.register(get_types_from_msg(info.msgdef, msgtype))
        except Exception as exc:
            raise UnknownTypeError(f"bag {self.path}: cannot parse the definition of {msgtype!r}: {exc}") from exc

    def close(self) -> None:
        for r in self._readers:
            if r.is_open:
                r.close()
        self._readers = []

    def __enter__(self) -> BagReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_bag(path: Path | str) -> BagReader:
    """Open a bag directory or storage file for reading; raises a :class:`BagError` with a clear message."""
    return BagReader(path)
