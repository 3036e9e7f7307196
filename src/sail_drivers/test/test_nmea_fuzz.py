"""Hypothesis fuzzing of the splitter and the parsers.

Streams mix good sentences with bad ones of every kind (random bytes, bad
checksums, truncated and overlong lines, wrong field counts, NaN and inf in
fields, bytes >= 0x80), fed in random pieces. Every bad sentence is counted and
skipped, every good sentence between them is decoded, in order, and nothing
raises out of the splitter, the stream or the parser.
"""

from __future__ import annotations

import math
from dataclasses import fields as dc_fields

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sail_drivers.errors import NmeaError
from sail_drivers.nmea import NmeaSplitter, emit, parse
from sail_drivers.nmea.framing import nmea_checksum
from sail_drivers.nmea.parse import PARSERS
from sail_drivers.nmea.sentences import Hdt, Mwv, Rsa, Sentence, Transducer, Xdr
from sail_drivers.nmea.stream import NmeaStream

GOOD = [
    "$GPRMC,094737,A,5251.0093,N,00518.8170,E,5.6,230.5,200818,1.4,E,A*1F\r\n",
    "$GPGGA,094736,5251.0094,N,00518.8172,E,1,12,0.60,-4,M,46.8,M,,*4B\r\n",
    "$WIMWV,57.5,R,13.0,N,A*26\r\n",
    "$SDHDG,229.8,,,1.3,E*36\r\n",
    "$SDVHW,231.3,T,229.9,M,6.6,N,12.3,K*71\r\n",
    "$IIXDR,C,,C,AIRTEMP,A,-1.0,D,HEEL,A,2.9,D,TRIM,P,,B,BARO,A,-3.9,D,RUDDER*29\r\n",
    "$APHDM,218.634,M*39\r\n",
    emit(Hdt(1.0), talker="HC"),
    emit(Rsa(-0.2), talker="AG"),
    emit(Xdr((Transducer("A", 0.6, "D", "SAIL"),)), talker="AG"),
    emit(Mwv(5.5, "R", 7.25), talker="WI"),
]
NUMERIC_FIELD = {0: 6, 1: 7, 2: 0, 3: 0, 4: 4, 5: 5, 6: 0, 7: 0, 8: 0, 9: 1, 10: 2}
"""For each GOOD line, the index (among the data fields) of a numeric field to poison with NaN/inf."""


def framed(body: str) -> str:
    return f"${body}*{nmea_checksum(body):02X}\r\n"


def body_fields(good: str) -> list[str]:
    return good[1 : good.index("*")].split(",")


# -- bad sentences, each guaranteed to be counted once and decode to nothing -----------------------


@st.composite
def bad_checksum(draw: st.DrawFn) -> tuple[str, bytes]:
    g = draw(st.sampled_from(GOOD))
    cs = int(g[-4:-2], 16) ^ draw(st.integers(1, 255))
    return "checksum", (g[:-4] + f"{cs:02X}\r\n").encode()


@st.composite
def truncated(draw: st.DrawFn) -> tuple[str, bytes]:
    g = draw(st.sampled_from(GOOD))
    return "truncated", g[: draw(st.integers(1, g.index("*") - 1))].encode()  # never reaches '*'


@st.composite
def overlong(draw: st.DrawFn) -> tuple[str, bytes]:
    g = draw(st.sampled_from(GOOD))
    f = body_fields(g)
    f += ["1"] * draw(st.integers(45, 80))
    return "overlong", framed(",".join(f)).encode()


@st.composite
def wrong_count(draw: st.DrawFn) -> tuple[str, bytes]:
    i = draw(st.sampled_from([0, 1, 2, 3, 4, 6, 7]))  # fixed-count types (RMC allows 11-13, so drop 2)
    f = body_fields(GOOD[i])
    f = f[:-2] if i == 0 else ([*f, "", "1"] if draw(st.booleans()) else f[:-1])
    return "field_count", framed(",".join(f)).encode()


@st.composite
def non_finite(draw: st.DrawFn) -> tuple[str, bytes]:
    i = draw(st.sampled_from(range(len(GOOD))))
    f = body_fields(GOOD[i])
    f[1 + NUMERIC_FIELD[i]] = draw(st.sampled_from(["nan", "NaN", "inf", "-inf", "Infinity", "1e309", "0x1A"]))
    return "field", framed(",".join(f)).encode()


@st.composite
def high_bytes(draw: st.DrawFn) -> tuple[str, bytes]:
    g = draw(st.sampled_from(GOOD)).encode()
    pos = draw(st.integers(1, g.index(b"*")))  # inside the body (after '*' it is a checksum error)
    return "bad_char", g[:pos] + bytes([draw(st.integers(0x80, 0xFF))]) + g[pos:]


garbage = st.binary(min_size=1, max_size=60).map(lambda b: b.replace(b"$", b"").replace(b"!", b"").replace(b"*", b""))
BAD = st.one_of(bad_checksum(), truncated(), overlong(), wrong_count(), non_finite(), high_bytes())
SEGMENT = st.one_of(
    st.sampled_from(GOOD).map(lambda g: ("good", g.encode())),
    BAD,
    garbage.map(lambda b: ("garbage", b)),
)


def chunked(data: bytes, cuts: list[int]) -> list[bytes]:
    points = sorted({c % (len(data) + 1) for c in cuts})
    return [data[a:b] for a, b in zip([0, *points], [*points, len(data)], strict=True)]


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(SEGMENT, min_size=1, max_size=25), st.lists(st.integers(0, 10_000), max_size=12))
def test_every_bad_sentence_is_counted_and_every_good_one_used(segments, cuts) -> None:
    data = b"".join(seg for _, seg in segments)
    stream = NmeaStream()
    decoded: list[Sentence] = []
    for piece in chunked(data, cuts):
        decoded += stream.feed(piece)
    decoded += stream.flush()
    good_lines = [seg.decode() for kind, seg in segments if kind == "good"]
    assert [emit(s) for s in decoded] == [emit(parse(g)) for g in good_lines]
    assert stream.good == len(good_lines)
    n_bad = sum(1 for kind, _ in segments if kind not in ("good", "garbage"))
    assert stream.bad >= n_bad
    assert stream.skipped == 0
    for kind in {k for k, _ in segments} - {"good", "garbage", "truncated"}:
        assert stream.counts[kind] >= 1, (kind, stream.stats())


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=400), st.lists(st.integers(0, 10_000), max_size=20))
def test_splitter_never_raises_stays_bounded_and_ignores_chunking(data: bytes, cuts: list[int]) -> None:
    whole = NmeaSplitter()
    ref = whole.feed(data) + whole.flush()
    pieces = NmeaSplitter()
    out = []
    for piece in chunked(data, cuts):
        out += pieces.feed(piece)
        assert len(pieces._buf) <= pieces.max_len
    out += pieces.flush()

    def key(x):
        return ("ok", x) if isinstance(x, str) else (x.kind, str(x))

    assert [key(x) for x in out] == [key(x) for x in ref]
    assert pieces.counts == whole.counts and pieces.garbage_bytes == whole.garbage_bytes
    for x in out:
        assert isinstance(x, str | NmeaError)


def _finite_everywhere(s: object) -> bool:
    for f in dc_fields(s):
        v = getattr(s, f.name)
        if isinstance(v, float) and not math.isfinite(v):
            return False
        if isinstance(v, tuple) and not all(_finite_everywhere(t) for t in v):
            return False
    return True


@settings(max_examples=400, deadline=None)
@given(st.text(max_size=120))
def test_parse_of_any_text_raises_only_nmea_errors(text: str) -> None:
    try:
        s = parse(text)
    except NmeaError:
        return
    assert _finite_everywhere(s)


field_text = st.text(alphabet="0123456789.-+eEnaifNAIF ,TRMKVDW", max_size=12)


@settings(max_examples=600, deadline=None)
@given(st.sampled_from(sorted(PARSERS)), st.sampled_from(["GP", "WI", "AP", "II"]), st.lists(field_text, max_size=16))
def test_parse_of_random_fields_in_a_valid_frame(stype: str, talker: str, values: list[str]) -> None:
    body = ",".join([talker + stype, *values])
    try:
        s = parse(framed(body))
    except NmeaError as err:
        assert err.kind in {"field", "field_count"}, err
        return
    assert stype == s.TYPE and _finite_everywhere(s)
    assert stype == parse(emit(s, max_len=400)).TYPE


@settings(max_examples=600, deadline=None)
@given(st.sampled_from(GOOD), st.data())
def test_parse_of_good_lines_with_one_field_mutated(good: str, data: st.DataObject) -> None:
    """Near-valid input reaches every decoder's accept and reject paths; accepted values are finite."""
    f = body_fields(good)
    i = data.draw(st.integers(1, len(f) - 1))
    f[i] = data.draw(st.one_of(field_text.filter(lambda t: "," not in t), st.sampled_from(["", "0", "-0.0", "360"])))
    try:
        s = parse(framed(",".join(f)))
    except NmeaError as err:
        assert err.kind == "field", err
        return
    assert _finite_everywhere(s)
    assert emit(parse(emit(s, max_len=400)), max_len=400) == emit(s, max_len=400)
