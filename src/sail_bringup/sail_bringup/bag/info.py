"""``sailbot bag info``: what ``ros2 bag info`` shows, for any bag :func:`~.reader.open_bag` reads.

:func:`bag_info` gives a plain dict (for ``--json`` and for programs);
:func:`format_info` the human text: files, size, storage, distro, duration,
start and end (local time and ns since the epoch), message count, and per topic
the type, count, serialization format and offered QoS.
"""

from __future__ import annotations

import time
from pathlib import Path

from sail_bringup.bag.qos import describe, qos_to_dicts
from sail_bringup.bag.reader import BagReader, open_bag


def human_size(n_bytes: int) -> str:
    """``1536`` -> ``1.5 KiB``."""
    size = float(n_bytes)
    for unit in ("B", "KiB", "MiB", "GiB"):
        if size < 1024.0 or unit == "GiB":
            return f"{size:.0f} {unit}" if unit == "B" else f"{size:.1f} {unit}"
        size /= 1024.0
    return f"{size:.1f} TiB"  # pragma: no cover


def format_stamp(t_ns: int) -> str:
    """``Dec 13 2026 05:12:15.611 (1797138735.611512617)``: local time and seconds since the epoch."""
    sec, nsec = divmod(int(t_ns), 1_000_000_000)
    return f"{time.strftime('%b %d %Y %H:%M:%S', time.localtime(sec))}.{nsec // 1_000_000:03d} ({sec}.{nsec:09d})"


def bag_info(bag: BagReader) -> dict:
    """A JSON-ready summary of an open bag."""
    return {
        "path": str(bag.path),
        "files": [p.name for p in bag.files],
        "metadata": bag.has_metadata,
        "size_bytes": bag.size_bytes,
        "storage_id": bag.storage_id,
        "ros_distro": bag.ros_distro,
        "duration_s": bag.duration_ns * 1e-9,
        "start_ns": bag.start_ns,
        "end_ns": bag.end_ns,
        "message_count": bag.message_count,
        "topics": [
            {"name": t.name, "type": t.msgtype, "count": t.count, "serialization_format": t.serialization_format,
             "offered_qos_profiles": qos_to_dicts(t.qos)}
            for t in sorted(bag.topics.values(), key=lambda t: t.name)
        ],
    }


def format_info(bag: BagReader) -> str:
    """The ``ros2 bag info`` style text of an open bag."""
    lines = [
        f"Files:             {', '.join(p.name for p in bag.files)}",
        f"Bag size:          {human_size(bag.size_bytes)}",
        f"Storage id:        {bag.storage_id}" + ("" if bag.has_metadata else " (no metadata.yaml)"),
        f"ROS Distro:        {bag.ros_distro or 'unknown'}",
        f"Duration:          {bag.duration_ns * 1e-9:.3f}s",
        f"Start:             {format_stamp(bag.start_ns) if bag.message_count else '-'}",
        f"End:               {format_stamp(bag.end_ns) if bag.message_count else '-'}",
        f"Messages:          {bag.message_count}",
    ]
    tops = sorted(bag.topics.values(), key=lambda t: t.name)
    if not tops:
        lines.append("Topic information: (none)")
    width = max((len(t.name) for t in tops), default=0)
    for i, t in enumerate(tops):
        head = "Topic information: " if i == 0 else " " * 19
        lines.append(
            f"{head}Topic: {t.name:<{width}} | Type: {t.msgtype} | Count: {t.count} | "
            f"Serialization Format: {t.serialization_format} | QoS: {describe(t.qos)}"
        )
    return "\n".join(lines)


def info_text(path: Path | str) -> str:
    """Open ``path`` and return :func:`format_info` of it."""
    with open_bag(path) as bag:
        return format_info(bag)
