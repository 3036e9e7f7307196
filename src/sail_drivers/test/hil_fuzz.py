"""Fuzz streams for the bridge and driver tests: good sentences with bad ones of every kind between them.

:func:`fuzz_stream` interleaves known-good sentences with random bytes, bad checksums, truncated and
overlong lines, wrong field counts, NaN/inf in numeric fields and bytes >= 0x80, and returns the
bytes, the good lines in order, and how many bad sentences it put in (garbage runs not included:
several may merge into one counted run).
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from sail_drivers.nmea.framing import nmea_checksum


@dataclass(frozen=True)
class Good:
    line: str
    """A good sentence with CRLF."""
    numeric_field: int
    """Index (among the comma-separated data fields) of a numeric field to poison."""
    droppable: bool = True
    """Dropping its last field makes it a field-count error (False for types with optional fields)."""


def framed(body: str) -> str:
    return f"${body}*{nmea_checksum(body):02X}\r\n"


def body_fields(line: str) -> list[str]:
    return line[1 : line.index("*")].split(",")


NON_FINITE = ["nan", "NaN", "inf", "-inf", "Infinity", "1e309"]
BAD_KINDS = ("checksum", "truncated", "overlong", "field_count", "field", "bad_char", "garbage")


def bad_segment(rng: random.Random, g: Good, kind: str) -> bytes:
    """One bad segment of ``kind`` built from the good sentence ``g``."""
    line = g.line
    if kind == "checksum":
        cs = int(line[-4:-2], 16) ^ rng.randint(1, 255)
        return (line[:-4] + f"{cs:02X}\r\n").encode()
    if kind == "truncated":
        return line[: rng.randint(2, line.index("*") - 1)].encode()  # no '*', no CRLF: the next '$' ends it
    if kind == "overlong":
        return framed(",".join(body_fields(line) + ["1"] * rng.randint(45, 90))).encode()
    if kind == "field_count":
        f = body_fields(line)
        f = [*f, "1", "2", "3"] if not g.droppable or rng.random() < 0.5 else f[:-1]
        return framed(",".join(f)).encode()
    if kind == "field":
        f = body_fields(line)
        f[1 + g.numeric_field] = rng.choice(NON_FINITE)
        return framed(",".join(f)).encode()
    if kind == "bad_char":
        b = line.encode()
        pos = rng.randint(1, b.index(b"*"))
        return b[:pos] + bytes([rng.randint(0x80, 0xFF)]) + b[pos:]
    if kind == "garbage":
        raw = bytes(rng.randint(0, 255) for _ in range(rng.randint(1, 40)))
        return raw.replace(b"$", b"").replace(b"!", b"").replace(b"*", b"") or b"\x00"
    raise ValueError(kind)


def fuzz_stream(rng: random.Random, goods: list[Good], n: int, bad_fraction: float = 0.5,
                kinds: tuple[str, ...] = BAD_KINDS) -> tuple[bytes, list[str], int]:
    """``n`` segments; returns (bytes, the good lines in order, the number of bad sentences)."""
    out: list[bytes] = []
    used: list[str] = []
    n_bad = 0
    for _ in range(n):
        g = rng.choice(goods)
        if rng.random() < bad_fraction:
            kind = rng.choice(kinds)
            out.append(bad_segment(rng, g, kind))
            n_bad += kind != "garbage"
        else:
            out.append(g.line.encode())
            used.append(g.line)
    out.append(b"\r\n")
    return b"".join(out), used, n_bad
