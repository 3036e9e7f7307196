"""NmeaSplitter: split writes, garbage, truncation, overlong lines, bad bytes, counters."""

from __future__ import annotations

import pytest

from sail_drivers.errors import NmeaError
from sail_drivers.nmea.framing import build_frame
from sail_drivers.nmea.splitter import NmeaSplitter

HDT = build_frame("HCHDT", ["123.4", "T"])
MWV = build_frame("WIMWV", ["57.5", "R", "13.00", "N", "A"])
RMC = "$GPRMC,094737,A,5251.0093,N,00518.8170,E,5.6,230.5,200818,1.4,E,A*1F\r\n"


def kinds(items: list) -> list[str]:
    return [i.kind if isinstance(i, NmeaError) else "ok" for i in items]


def test_clean_stream_gives_each_sentence_without_crlf() -> None:
    sp = NmeaSplitter()
    out = sp.feed((HDT + MWV + RMC).encode())
    assert out == [HDT.strip(), MWV.strip(), RMC.strip()]
    assert sp.counts == {"good": 3} and sp.bad == 0 and sp.bytes_in == len(HDT + MWV + RMC)


def test_byte_by_byte_writes_give_the_same_sentences() -> None:
    sp = NmeaSplitter()
    out = []
    for b in (HDT + RMC + MWV).encode():
        out += sp.feed(bytes([b]))
    assert out == [HDT.strip(), RMC.strip(), MWV.strip()]


@pytest.mark.parametrize("ending", ["\r\n", "\n", "\r", "\n\r"])
def test_any_line_ending_ends_a_sentence(ending: str) -> None:
    sp = NmeaSplitter()
    data = (HDT.strip() + ending + MWV.strip() + ending).encode()
    assert sp.feed(data) == [HDT.strip(), MWV.strip()]
    assert sp.bad == 0


def test_garbage_between_sentences_is_one_error_per_run() -> None:
    sp = NmeaSplitter()
    out = sp.feed(b"\x00\xff noise" + HDT.encode() + b"more junk\r\n  \t" + MWV.encode())
    assert kinds(out) == ["garbage", "ok", "garbage", "ok"]
    assert sp.garbage_bytes == len(b"\x00\xffnoise") + len(b"morejunk")
    assert sp.counts["garbage"] == 2 and sp.counts["good"] == 2


def test_new_dollar_truncates_the_partial_sentence_and_resyncs() -> None:
    sp = NmeaSplitter()
    out = sp.feed(RMC[:30].encode() + HDT.encode())
    assert kinds(out) == ["truncated", "ok"]
    assert "cut short after 30 characters" in str(out[0])
    assert out[1] == HDT.strip()


def test_lost_terminator_after_a_complete_checksum_is_tolerated() -> None:
    sp = NmeaSplitter()
    out = sp.feed((HDT.strip() + MWV.strip()).encode())  # CRLF lost between them; MWV still pending
    assert out == [HDT.strip()]
    assert sp.flush() == [MWV.strip()]  # e.g. the last line of a file without a newline
    bad = HDT.strip()[:-2] + ("00" if HDT.strip()[-2:] != "00" else "11")
    assert kinds(sp.feed(bad.encode() + MWV.encode())) == ["checksum", "ok"]


def test_overlong_line_is_dropped_and_the_next_sentence_used() -> None:
    sp = NmeaSplitter()
    longline = b"$GPXXX," + b"1," * 200 + b"*00\r\n"
    out = sp.feed(longline + HDT.encode())
    assert kinds(out) == ["overlong", "ok"]
    assert sp.counts["overlong"] == 1


def test_overlong_without_any_terminator_stays_bounded() -> None:
    sp = NmeaSplitter()
    for _ in range(1000):
        sp.feed(b"$GPRMC" + b"A" * 100)  # each '$' truncates the previous one, which was already overlong
        assert len(sp._buf) <= sp.max_len
    assert sp.counts["overlong"] == 1000 and sp.counts["truncated"] == 0
    assert sp.feed(b"\r\n" + HDT.encode()) == [HDT.strip()]


def test_high_bytes_inside_a_sentence_make_it_bad_char() -> None:
    sp = NmeaSplitter()
    bad = HDT.encode().replace(b"123", b"1\xb03")
    out = sp.feed(bad + MWV.encode())
    assert kinds(out) == ["bad_char", "ok"]


def test_bad_checksum_and_missing_checksum_are_counted() -> None:
    sp = NmeaSplitter()
    wrong = HDT[:-4] + ("00" if HDT[-4:-2] != "00" else "11") + "\r\n"
    out = sp.feed((wrong + HDT[:-5] + "\r\n" + MWV).encode())
    assert kinds(out) == ["checksum", "missing_checksum", "ok"]


def test_missing_checksum_accepted_when_not_required() -> None:
    sp = NmeaSplitter(require_checksum=False)
    assert sp.feed((HDT[:-5] + "\r\n").encode()) == [HDT[:-5]]


def test_flush_reports_a_partial_sentence_and_reset_forgets_it() -> None:
    sp = NmeaSplitter()
    assert sp.feed(RMC[:20].encode()) == []
    assert kinds(sp.flush()) == ["truncated"]
    sp.feed(RMC[:20].encode())
    sp.reset()
    # the tail alone is garbage (no '$'), not a sentence glued to the forgotten head
    assert kinds(sp.feed(RMC[20:].encode() + HDT.encode())) == ["garbage", "ok"]


def test_configurable_limit_for_receivers_beyond_the_standard() -> None:
    gga = "$GPGGA,132820.60,4134.49821229,N,09345.03351845,W,2,09,1.0,278.020,M,-31.442,M,7.6,0133*7E\r\n"
    assert kinds(NmeaSplitter().feed(gga.encode())) == ["overlong"]
    assert NmeaSplitter(max_len=128).feed(gga.encode()) == [gga.strip()]
    with pytest.raises(ValueError, match="max_len=5"):
        NmeaSplitter(max_len=5)
