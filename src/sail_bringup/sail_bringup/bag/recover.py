"""Salvage a crashed recording: every complete message, into a NEW bag directory.

After a SIGKILL or a power loss the last MCAP file of a recording has no
summary and no footer, and there is no ``metadata.yaml``, so indexed readers
refuse it. :func:`recover_bag` walks every ``.mcap`` file of the source front
to back with ``mcap``'s non-seeking :class:`~mcap.stream_reader.StreamReader`,
which yields the schemas, channels (with their ``offered_qos_profiles``) and
messages of each complete chunk, and stops at the first truncated record. The
messages are written with :class:`~sail_bringup.bag.writer.BagWriter` to a new
directory (by default ``<source>_recovered``); the source is only read.
"""

from __future__ import annotations

import shutil
import struct
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from mcap.exceptions import McapError
from mcap.records import Channel, Footer, Message, Schema
from mcap.stream_reader import StreamReader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from sail_bringup.bag.errors import BagExistsError, BagNotFoundError, CorruptBagError
from sail_bringup.bag.qos import parse_qos
from sail_bringup.bag.reader import _storage_files
from sail_bringup.bag.writer import BagWriter, WriterSettings

RECOVERED_SUFFIX = "_recovered"


@dataclass
class FileReport:
    """What was found in one storage file."""

    name: str
    size_bytes: int
    messages: int = 0
    complete: bool = False
    """True if the file ended with a footer (it was closed cleanly)."""
    stopped_at: str = ""
    """Why reading stopped early (the truncated or corrupt record), empty if complete."""


@dataclass
class RecoverReport:
    """The outcome of :func:`recover_bag`."""

    source: Path
    output: Path
    files: list[FileReport] = field(default_factory=list)
    counts: dict[str, int] = field(default_factory=dict)

    @property
    def message_count(self) -> int:
        return sum(self.counts.values())

    def lines(self) -> list[str]:
        out = [f"recovered {self.message_count} messages from {self.source} into {self.output}"]
        for f in self.files:
            state = "complete" if f.complete else f"truncated ({f.stopped_at})"
            out.append(f"  {f.name}: {f.messages} messages, {f.size_bytes} bytes, {state}")
        for topic, n in sorted(self.counts.items()):
            out.append(f"  {topic}: {n}")
        return out


def default_output(source: Path) -> Path:
    """``<source>_recovered`` beside the source (``<file stem>_recovered`` for a single file)."""
    source = Path(source)
    base = source.parent / (source.stem if source.is_file() else source.name)
    return base.with_name(base.name + RECOVERED_SUFFIX)


def _check_paths(source: Path, output: Path) -> list[Path]:
    if not source.exists():
        raise BagNotFoundError(f"bag {source} does not exist (expected a bag directory or a .mcap file)")
    files = _storage_files(source) if source.is_dir() else [source]
    files = [f for f in files if f.suffix == ".mcap"]
    if not files:
        raise BagNotFoundError(f"{source} holds no .mcap file to recover (recover reads MCAP storage only)")
    src, out = source.resolve(), output.resolve()
    if out == src or src in out.parents or (source.is_file() and out == src.parent):
        raise BagExistsError(f"recover output {output} is or is inside the source {source}; choose another -o/--output")
    if output.exists():
        raise BagExistsError(f"recover output {output} exists already; choose another -o/--output (it is never "
                             "overwritten)")
    return files


class _Rebuilder:
    """Feeds records of one source file into the writer, mapping per-file schema/channel ids."""

    def __init__(self, writer: BagWriter) -> None:
        self.writer = writer
        self.typestore = get_typestore(Stores.ROS2_JAZZY)
        self.schemas: dict[int, Schema] = {}
        self.channels: dict[int, str] = {}

    def new_file(self) -> None:
        self.schemas, self.channels = {}, {}

    def _hash(self, msgtype: str, msgdef: str) -> str:
        if msgtype not in self.typestore.fielddefs:
            try:
                self.typestore.register(get_types_from_msg(msgdef, msgtype))
            except Exception:
                return ""
        try:
            return self.typestore.hash_rihs01(msgtype)
        except Exception:
            return ""

    def channel(self, ch: Channel) -> None:
        schema = self.schemas.get(ch.schema_id)
        if schema is None:
            raise CorruptBagError(f"channel {ch.topic} (id {ch.id}) refers to unknown schema id {ch.schema_id}")
        self.channels[ch.id] = ch.topic
        if self.writer.has_topic(ch.topic):
            return
        msgdef = schema.data.decode("utf8", errors="replace")
        qos = parse_qos(ch.metadata.get("offered_qos_profiles", ""), where=f"channel {ch.topic}")
        self.writer.add_topic(ch.topic, schema.name, qos, msgdef=msgdef, rihs01=self._hash(schema.name, msgdef))

    def message(self, msg: Message) -> bool:
        topic = self.channels.get(msg.channel_id)
        if topic is None:
            return False
        self.writer.write(topic, msg.log_time, msg.data)
        return True


def _walk(path: Path, rebuild: _Rebuilder, report: FileReport, progress: Callable[[int], None] | None) -> None:
    rebuild.new_file()
    with path.open("rb") as fh:
        reader = StreamReader(fh, record_size_limit=1 << 30)
        try:
            for rec in reader.records:
                if isinstance(rec, Message):
                    if rebuild.message(rec):
                        report.messages += 1
                        if progress and report.messages % 1000 == 0:
                            progress(1000)
                elif isinstance(rec, Schema):
                    rebuild.schemas[rec.id] = rec
                elif isinstance(rec, Channel):
                    rebuild.channel(rec)
                elif isinstance(rec, Footer):
                    report.complete = True
        except (McapError, EOFError, struct.error, ValueError, OSError) as exc:
            what = str(exc) or "record cut short"
            report.stopped_at = f"{type(exc).__name__} at byte {fh.tell()} of {report.size_bytes}: {what}"[:200]


def recover_bag(
    source: Path | str,
    output: Path | str | None = None,
    settings: WriterSettings | None = None,
    progress: Callable[[int], None] | None = None,
) -> RecoverReport:
    """Rebuild a valid bag at ``output`` from every complete message of the MCAP files in ``source``.

    ``source`` is a bag directory (crashed or not) or one ``.mcap`` file; it is never modified.
    ``progress`` (optional) is called with message increments. Returns a :class:`RecoverReport`.
    """
    source = Path(source)
    output = Path(output) if output is not None else default_output(source)
    files = _check_paths(source, output)
    report = RecoverReport(source, output)
    writer = BagWriter(output, settings, custom_data={"recovered_from": str(source.resolve())})
    try:
        rebuild = _Rebuilder(writer)
        for path in files:
            fr = FileReport(path.name, path.stat().st_size)
            report.files.append(fr)
            _walk(path, rebuild, fr, progress)
    finally:
        summary = writer.close()
    report.counts = dict(summary.counts)
    if not any(f.messages for f in report.files) and not writer.topics:
        shutil.rmtree(output, ignore_errors=True)  # we created it; an empty bag helps nobody
        why = ", ".join(f"{f.name}: {f.stopped_at or 'no records'}" for f in report.files)
        raise CorruptBagError(f"no complete message or channel found in {source} ({why})")
    return report
