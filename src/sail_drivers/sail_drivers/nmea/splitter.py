"""Streaming NMEA 0183 splitter: bytes in, complete checked sentences or typed errors out.

Serial ports deliver sentences in arbitrary pieces, with line noise, dropped
bytes and sometimes bursts of garbage. :class:`NmeaSplitter` keeps a bounded
amount of state between :meth:`NmeaSplitter.feed` calls and resynchronises on the
next start delimiter (``$`` or ``!``) after anything it cannot use:

======================= ================== ==============================================
situation               error ``kind``     what happens next
======================= ================== ==============================================
bytes outside sentences ``garbage``        one error per run of bytes; whitespace is not garbage
``$`` before the end    ``truncated``      the partial sentence is dropped, the new one starts
                                           (one that already ends in ``*hh`` is checked and used)
longer than ``max_len`` ``overlong``       dropped at once; bytes up to the next CR/LF or ``$`` skipped
byte >= 0x80, control   ``bad_char``       (from :func:`~sail_drivers.nmea.framing.split_frame`)
wrong / no ``*hh``      ``checksum``, ``missing_checksum``
bad address             ``framing``
======================= ================== ==============================================

A sentence ends at CR or LF (CRLF, LF alone and CR alone all work), or, when its
terminator was lost, at the next ``$`` or :meth:`NmeaSplitter.flush` if it ends in ``*hh``. Memory use is
bounded by ``max_len`` whatever the input. The splitter never raises on input:
errors are returned as :class:`~sail_drivers.errors.NmeaError` instances among
the sentences, in stream order, and counted in :attr:`NmeaSplitter.counts`.
"""

from __future__ import annotations

import re
from collections import Counter

from sail_drivers.errors import FramingError, NmeaError, excerpt
from sail_drivers.nmea.framing import MAX_SENTENCE_LEN, split_frame

_DELIM_RE = re.compile(rb"[$!\r\n]")
_BLANK = b" \t"
_MIN_LEN = 11
"""Shortest useful limit: ``$ttsss*hh`` + CRLF."""

SplitItem = str | NmeaError
"""What :meth:`NmeaSplitter.feed` yields: a checked sentence (no CRLF) or the error for a bad one."""


class NmeaSplitter:
    """Turn a byte stream into checked NMEA sentences, counting and skipping everything bad.

    ``max_len`` is the limit on one sentence, ``$`` and CRLF included (82 per NMEA
    0183; :data:`~sail_drivers.nmea.framing.RECEIVER_MAX_LEN` for receivers that
    exceed it). ``require_checksum`` rejects sentences without ``*hh``.

    :attr:`counts` holds ``good`` (sentences yielded) and one key per error kind;
    :attr:`bytes_in` and :attr:`garbage_bytes` count bytes.
    """

    def __init__(self, *, max_len: int = MAX_SENTENCE_LEN, require_checksum: bool = True) -> None:
        if not isinstance(max_len, int) or max_len < _MIN_LEN:
            raise ValueError(f"NmeaSplitter max_len={max_len!r}: must be an integer >= {_MIN_LEN} characters")
        self.max_len = max_len
        self.require_checksum = require_checksum
        self.counts: Counter[str] = Counter()
        self.bytes_in = 0
        self.garbage_bytes = 0
        self._buf = bytearray()
        self._in_sentence = False
        self._discarding = False
        self._garbage_run = 0

    # -- public -----------------------------------------------------------------------------

    def feed(self, data: bytes | bytearray | memoryview) -> list[SplitItem]:
        """Consume ``data`` and return the sentences and errors it completes, in stream order."""
        data = bytes(data)
        self.bytes_in += len(data)
        out: list[SplitItem] = []
        pos, n = 0, len(data)
        while pos < n:
            m = _DELIM_RE.search(data, pos)
            end = m.start() if m else n
            self._take(data[pos:end], out)
            if m is None:
                break
            self._delimiter(data[end : end + 1], out)
            pos = end + 1
        return out

    def flush(self) -> list[SplitItem]:
        """End of stream (port closed, file ended): report a pending partial sentence or garbage run."""
        out: list[SplitItem] = []
        if self._in_sentence and self._buf:
            self._end_unterminated(out, "stream ended")

        self._end_garbage(out)
        self._reset_sentence()
        return out

    def reset(self) -> None:
        """Forget any partial sentence (e.g. after reopening a port); the counters are kept."""
        self._reset_sentence()
        self._garbage_run = 0

    @property
    def bad(self) -> int:
        """Number of errors of every kind so far."""
        return sum(v for k, v in self.counts.items() if k != "good")

    # -- internals ----------------------------------------------------------------------------

    def _take(self, chunk: bytes, out: list[SplitItem]) -> None:
        """Bytes between delimiters: sentence content, or garbage outside a sentence."""
        if not chunk:
            return
        if self._discarding:
            return
        if self._in_sentence:
            self._buf += chunk
            if len(self._buf) + 2 > self.max_len:
                err = FramingError(
                    f"sentence longer than {self.max_len} characters with CRLF (no end after "
                    f"{len(self._buf)}): {excerpt(self._text())}",
                    line=self._text(),
                    kind="overlong",
                )
                self._error(out, err)
                self._buf.clear()
                self._in_sentence = False
                self._discarding = True
            return
        g = len(chunk.translate(None, _BLANK))
        self._garbage_run += g
        self.garbage_bytes += g

    def _delimiter(self, d: bytes, out: list[SplitItem]) -> None:
        if d in (b"\r", b"\n"):
            if self._in_sentence:
                self._complete(out)
            self._end_garbage(out)
            self._reset_sentence()
            return
        # '$' or '!': a new sentence starts, whatever was before
        if self._in_sentence:
            self._end_unterminated(out, f"{d.decode()!r} arrived")
        self._end_garbage(out)
        self._reset_sentence()
        self._in_sentence = True
        self._buf += d

    def _end_unterminated(self, out: list[SplitItem], why: str) -> None:
        """A sentence without CR/LF: complete if it ends in ``*hh`` (lost terminator, last line of a
        file), else truncated."""
        if len(self._buf) >= 4 and self._buf[-3] == 0x2A:  # '*'
            self._complete(out)
        else:
            self._error(out, FramingError(self._trunc_msg(why), line=self._text(), kind="truncated"))

    def _complete(self, out: list[SplitItem]) -> None:
        text = self._text()
        try:
            split_frame(text, require_checksum=self.require_checksum)
        except NmeaError as err:
            self._error(out, err)
            return
        self.counts["good"] += 1
        out.append(text)

    def _end_garbage(self, out: list[SplitItem]) -> None:
        if self._garbage_run:
            n, self._garbage_run = self._garbage_run, 0
            self._error(out, FramingError(f"{n} bytes of garbage outside any sentence", kind="garbage"))

    def _error(self, out: list[SplitItem], err: NmeaError) -> None:
        self.counts[err.kind] += 1
        out.append(err)

    def _reset_sentence(self) -> None:
        self._buf.clear()
        self._in_sentence = False
        self._discarding = False

    def _text(self) -> str:
        return self._buf.decode("latin-1")

    def _trunc_msg(self, why: str) -> str:
        return f"sentence cut short after {len(self._buf)} characters ({why} before CR/LF): {excerpt(self._text())}"
