"""NMEA 0183 framing: the ``*hh`` checksum, building a frame and taking one apart.

A sentence is ``$`` + address + ``,`` + fields separated by ``,`` + ``*hh`` + CRLF,
where ``hh`` is the XOR of every character strictly between ``$`` and ``*``,
written as two hexadecimal digits (uppercase when we write; either case is read),
and the whole, ``$`` and CRLF included, is at most 82 characters (NMEA 0183 v4.11
section 5.3). The address is a two-letter talker and a three-letter type
(``GPRMC``), or ``P`` + a manufacturer code for proprietary sentences (``PGRME``).
Sentences starting with ``!`` are encapsulated (AIS) and recognised as such.

Pure functions, no state; :mod:`sail_drivers.nmea.splitter` applies them to a byte stream.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import reduce
from operator import xor

from sail_drivers.errors import ChecksumError, FieldError, FramingError, excerpt

MAX_SENTENCE_LEN = 82
"""NMEA 0183 limit on one sentence, ``$`` and CRLF included (characters)."""
RECEIVER_MAX_LEN = 128
"""A tolerant limit for real receivers that exceed the standard (a Trimble RTK GGA with
8-decimal minutes is 91 characters). Use it when reading captures or real devices."""
START_CHARS = "$!"
"""Start delimiters: ``$`` for parametric sentences, ``!`` for encapsulated (AIS) ones."""
RESERVED_CHARS = frozenset("\r\n$*,!\\^~\x7f")
"""Characters that may not appear inside a field (NMEA 0183 table 1)."""

_ADDRESS_RE = re.compile(r"^(?:P[A-Z0-9]{1,19}|[A-Z][A-Z0-9][A-Z]{3})$")
_BODY_CHAR_RE = re.compile(r"[^\x20-\x7e]|[$!*\\^~]")
_HEX = "0123456789ABCDEFabcdef"


def nmea_checksum(body: str) -> int:
    """XOR of the characters of ``body`` (the text strictly between ``$`` and ``*``)."""
    return reduce(xor, body.encode("ascii", errors="strict"), 0)


@dataclass(frozen=True, slots=True)
class Frame:
    """A well-framed sentence taken apart (checksum already verified)."""

    start: str
    """``$`` or ``!``."""
    address: str
    """``GPRMC``, ``PGRME``, ... (uppercase)."""
    fields: tuple[str, ...]
    """The data fields after the address, as text (empty string = null field)."""

    @property
    def proprietary(self) -> bool:
        """True for ``$P...`` manufacturer sentences."""
        return self.address.startswith("P") and self.start == "$"

    @property
    def talker(self) -> str:
        """Two-letter talker (``GP``, ``WI``, ...); ``P`` for proprietary sentences."""
        return "P" if self.proprietary else self.address[:2]

    @property
    def sentence_type(self) -> str:
        """Three-letter type (``RMC``); for proprietary sentences, the manufacturer part and the rest."""
        return self.address[1:] if self.proprietary else self.address[2:]


def build_frame(address: str, fields: list[str] | tuple[str, ...], *, max_len: int | None = MAX_SENTENCE_LEN) -> str:
    """``$address,f1,f2,...*hh\\r\\n`` with the checksum, checking characters and length.

    Raises :class:`FieldError` if a field holds a reserved or non-printable character,
    and :class:`FramingError` if the address is malformed or the sentence is longer than ``max_len``.
    """
    if not _ADDRESS_RE.match(address):
        raise FramingError(f"address {address!r} is not a talker+type (e.g. 'GPRMC') or 'P'+manufacturer")
    for i, f in enumerate(fields, start=1):
        bad = [c for c in f if c in RESERVED_CHARS or not " " <= c <= "~"]
        if bad:
            raise FieldError(f"{address} field {i} = {f!r} holds reserved or non-printable characters {bad!r}")
    body = ",".join((address, *fields))
    line = f"${body}*{nmea_checksum(body):02X}\r\n"
    if max_len is not None and len(line) > max_len:
        raise FramingError(
            f"{address} sentence is {len(line)} characters with CRLF, over the limit of {max_len}: {excerpt(line)}",
            line=line,
            kind="overlong",
        )
    return line


def split_frame(line: str, *, require_checksum: bool = True, max_len: int | None = None) -> Frame:
    """Verify the framing and checksum of one sentence and split it into address and fields.

    ``line`` is one sentence, with or without its CRLF (surrounding whitespace is
    ignored). ``max_len`` (``$`` and CRLF included) is not checked when None: the
    stream limit is the splitter's business, and real captures exceed 82.

    Raises :class:`FramingError` (bad start, characters, address or length) or
    :class:`ChecksumError` (missing or wrong ``*hh``).
    """
    text = line.strip(" \t\r\n")
    if not text or text[0] not in START_CHARS:
        raise FramingError(f"sentence must start with '$' or '!': {excerpt(line)}", line=line, kind="framing")
    if max_len is not None and len(text) + 2 > max_len:
        raise FramingError(
            f"sentence is {len(text) + 2} characters with CRLF, over the limit of {max_len}: {excerpt(line)}",
            line=line,
            kind="overlong",
        )
    star = text.rfind("*")
    if star >= 0:
        body, tail = text[1:star], text[star + 1 :]
        if len(tail) != 2 or tail[0] not in _HEX or tail[1] not in _HEX:
            raise ChecksumError(
                f"checksum {tail!r} after '*' is not two hex digits: {excerpt(line)}", line=line, kind="checksum"
            )
        bad = _BODY_CHAR_RE.search(body)
        if bad:
            raise FramingError(
                f"character {bad.group()!r} at column {bad.start() + 1} is not allowed in a sentence: {excerpt(line)}",
                line=line,
                kind="bad_char",
            )
        want, got = nmea_checksum(body), int(tail, 16)
        if want != got:
            raise ChecksumError(f"checksum *{tail} does not match the computed *{want:02X}: {excerpt(line)}", line=line)
    else:
        body = text[1:]
        bad = _BODY_CHAR_RE.search(body)
        if bad:
            raise FramingError(
                f"character {bad.group()!r} at column {bad.start() + 1} is not allowed in a sentence: {excerpt(line)}",
                line=line,
                kind="bad_char",
            )
        if require_checksum:
            raise ChecksumError(f"sentence has no '*hh' checksum: {excerpt(line)}", line=line, kind="missing_checksum")
    address, *fields = body.split(",")
    address = address.upper()
    if not _ADDRESS_RE.match(address):
        raise FramingError(
            f"address {address!r} is not a talker+type (e.g. 'GPRMC') or 'P'+manufacturer: {excerpt(line)}",
            line=line,
            kind="framing",
        )
    return Frame(start=text[0], address=address, fields=tuple(fields))
