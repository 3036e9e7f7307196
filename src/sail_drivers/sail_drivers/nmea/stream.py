"""A decoding stream (splitter + parse, every outcome counted) and a capture-file reader.

:class:`NmeaStream` is what a serial bridge or a driver keeps per port: bytes in,
decoded sentences out, and counters for the status report. Errors never escape
:meth:`NmeaStream.feed`; the last few are kept (bounded) for rate-limited logging.
"""

from __future__ import annotations

from collections import Counter, deque
from collections.abc import Iterator
from pathlib import Path

from sail_drivers.errors import NmeaError, SailDriversError
from sail_drivers.nmea.framing import MAX_SENTENCE_LEN
from sail_drivers.nmea.parse import parse
from sail_drivers.nmea.sentences import Sentence
from sail_drivers.nmea.splitter import NmeaSplitter

SKIPPED_KINDS = frozenset({"unsupported", "proprietary", "encapsulated"})
"""Error kinds of well-formed sentences we do not decode: counted as skipped, not bad."""


class NmeaStream:
    """Bytes -> decoded :class:`~sail_drivers.nmea.sentences.Sentence` objects, with counters.

    :attr:`counts` has ``good`` (decoded sentences), one key per error kind (see
    :mod:`sail_drivers.errors`), and :attr:`by_type` counts good sentences per type.
    ``recent_errors`` keeps the last ``keep_errors`` errors for logging.
    """

    def __init__(
        self, *, max_len: int = MAX_SENTENCE_LEN, require_checksum: bool = True, keep_errors: int = 16
    ) -> None:
        self.splitter = NmeaSplitter(max_len=max_len, require_checksum=require_checksum)
        self.require_checksum = require_checksum
        self.counts: Counter[str] = Counter()
        self.by_type: Counter[str] = Counter()
        self.recent_errors: deque[NmeaError] = deque(maxlen=keep_errors)

    def feed(self, data: bytes | bytearray | memoryview) -> list[Sentence]:
        """Consume ``data``; return the sentences it completes that decode, in order."""
        return self._decode(self.splitter.feed(data))

    def flush(self) -> list[Sentence]:
        """End of stream: count a pending partial sentence (returns no sentences)."""
        return self._decode(self.splitter.flush())

    def _decode(self, items: list[str | NmeaError]) -> list[Sentence]:
        out: list[Sentence] = []
        for item in items:
            if isinstance(item, NmeaError):
                self._count_error(item)
                continue
            try:
                sentence = parse(item, require_checksum=self.require_checksum)
            except NmeaError as err:
                self._count_error(err)
                continue
            self.counts["good"] += 1
            self.by_type[sentence.TYPE] += 1
            out.append(sentence)
        return out

    def _count_error(self, err: NmeaError) -> None:
        self.counts[err.kind] += 1
        if err.kind not in SKIPPED_KINDS:
            self.recent_errors.append(err)

    @property
    def good(self) -> int:
        """Sentences decoded."""
        return self.counts["good"]

    @property
    def skipped(self) -> int:
        """Well-formed sentences of types we do not decode (GSV, proprietary, AIS, ...)."""
        return sum(self.counts[k] for k in SKIPPED_KINDS)

    @property
    def bad(self) -> int:
        """Garbage runs and bad sentences of every kind (framing, checksum, field, ...)."""
        return sum(v for k, v in self.counts.items() if k != "good" and k not in SKIPPED_KINDS)

    def stats(self) -> dict[str, int]:
        """``good``, ``bad``, ``skipped``, ``bytes`` and every error kind seen, for a status report."""
        return {
            "good": self.good,
            "bad": self.bad,
            "skipped": self.skipped,
            "bytes": self.splitter.bytes_in,
            **{k: v for k, v in sorted(self.counts.items()) if k != "good"},
        }


def read_capture_lines(path: str | Path) -> Iterator[tuple[int, str]]:
    """The sentences of a capture file as ``(line_number, text)``, without comments (``#``) or blanks.

    Bytes >= 0x80 are kept (decoded as Latin-1) so that the parser, not the reader,
    rejects them. Raises :class:`SailDriversError` naming the file if it cannot be read.
    """
    p = Path(path)
    try:
        text = p.read_bytes().decode("latin-1")
    except OSError as err:
        raise SailDriversError(f"NMEA capture {p}: cannot read it ({err.strerror or err})") from err
    for n, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if s and not s.startswith("#"):
            yield n, s
