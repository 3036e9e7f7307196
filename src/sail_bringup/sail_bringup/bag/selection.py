"""Which topics a recorder or player takes: all, an explicit list or a regex, minus excludes; remaps.

Pure functions over topic names (absolute, with a leading slash), shared by
``bag_recorder`` and ``bag_player``. Bad regexes and remaps raise
:class:`~sail_bringup.bag.errors.BagOptionError` naming the option and value.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from sail_bringup.bag.errors import BagOptionError


def absolute(topic: str) -> str:
    """``gps/fix`` -> ``/gps/fix`` (bags and the graph use absolute names)."""
    topic = topic.strip()
    if not topic or topic == "/":
        raise BagOptionError(f"topic name {topic!r} is empty")
    return topic if topic.startswith("/") else "/" + topic


def _compile(option: str, pattern: str | None) -> re.Pattern[str] | None:
    if pattern is None or pattern == "":
        return None
    try:
        return re.compile(pattern)
    except re.error as exc:
        raise BagOptionError(f"{option} {pattern!r} is not a valid regular expression: {exc}") from None


def is_hidden(topic: str) -> bool:
    """A hidden topic has a name part that starts with an underscore (``/_internal/x``)."""
    return any(part.startswith("_") for part in topic.split("/") if part)


@dataclass(frozen=True)
class TopicFilter:
    """Select topics: ``everything`` (``--all``), or ``topics`` and/or ``regex``; then drop ``exclude``.

    With neither ``topics`` nor ``regex``, everything is selected (the player's default).
    Hidden topics are skipped unless ``include_hidden``.
    """

    topics: tuple[str, ...] = ()
    regex: str | None = None
    exclude: str | None = None
    include_hidden: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "topics", tuple(absolute(t) for t in self.topics))
        object.__setattr__(self, "_rx", _compile("--regex", self.regex))
        object.__setattr__(self, "_ex", _compile("--exclude", self.exclude))

    @property
    def everything(self) -> bool:
        return not self.topics and self._rx is None

    def matches(self, topic: str) -> bool:
        """True if ``topic`` (absolute) is selected."""
        if self._ex is not None and self._ex.search(topic):
            return False
        if topic in self.topics:
            return True
        if is_hidden(topic) and not self.include_hidden:
            return False
        if self._rx is not None:
            return self._rx.search(topic) is not None
        return self.everything

    def select(self, topics: Iterable[str]) -> list[str]:
        return [t for t in topics if self.matches(t)]


def parse_remaps(pairs: Sequence[str]) -> dict[str, str]:
    """``["/a:=/b", "c:=d"]`` -> ``{"/a": "/b", "/c": "/d"}`` (``--remap``)."""
    out: dict[str, str] = {}
    for pair in pairs:
        if ":=" not in pair:
            raise BagOptionError(f"--remap {pair!r} must look like OLD:=NEW (e.g. /gps/fix:=/boat1/gps/fix)")
        old, new = pair.split(":=", 1)
        out[absolute(old)] = absolute(new)
    return out
