"""NMEA 0183 framing: checksum, building and splitting frames, typed framing errors."""

from __future__ import annotations

import pynmea2
import pytest

from sail_drivers.errors import ChecksumError, FieldError, FramingError, NmeaError, SailDriversError
from sail_drivers.nmea.framing import MAX_SENTENCE_LEN, build_frame, nmea_checksum, split_frame
from sail_msgs_py.errors import SailbotError

# Real lines from the B&G Zeus capture, with the checksums the instrument computed.
REAL = [
    "$SDDPT,5.3,0.4,*79",
    "$SDHDG,229.8,,,1.3,E*36",
    "$WIMWV,57.5,R,13.0,N,A*26",
    "$GPRMC,094737,A,5251.0093,N,00518.8170,E,5.6,230.5,200818,1.4,E,A*1F",
]


@pytest.mark.parametrize("line", REAL)
def test_checksum_matches_real_instruments(line: str) -> None:
    body, hh = line[1:].split("*")
    assert nmea_checksum(body) == int(hh, 16)
    assert pynmea2.NMEASentence.checksum(body) == int(hh, 16)


def test_split_frame_takes_a_real_line_apart() -> None:
    f = split_frame(REAL[1] + "\r\n")
    assert (f.address, f.talker, f.sentence_type, f.proprietary) == ("SDHDG", "SD", "HDG", False)
    assert f.fields == ("229.8", "", "", "1.3", "E")


def test_proprietary_address_is_recognised() -> None:
    body = "PGRME,15.0,M,45.0,M,25.0,M"
    f = split_frame(f"${body}*{nmea_checksum(body):02X}")
    assert f.proprietary and f.talker == "P" and f.sentence_type == "GRME"


def test_lowercase_checksum_is_read_but_uppercase_is_written() -> None:
    assert split_frame("$SDDPT,5.3,0.4,*79").fields == ("5.3", "0.4", "")
    line = build_frame("HCHDT", ["10.0", "T"])
    assert line.endswith("\r\n") and line[-4:-2] == line[-4:-2].upper()
    body = line[1:-5]
    assert split_frame(line[:-4] + f"{nmea_checksum(body):02x}").address == "HCHDT"


@pytest.mark.parametrize(
    ("line", "exc", "kind"),
    [
        ("$SDDPT,5.3,0.4,*78", ChecksumError, "checksum"),
        ("$SDDPT,5.3,0.4,", ChecksumError, "missing_checksum"),
        ("$SDDPT,5.3,0.4,*7", ChecksumError, "checksum"),
        ("$SDDPT,5.3,0.4,*7G", ChecksumError, "checksum"),
        ("SDDPT,5.3,0.4,*79", FramingError, "framing"),
        ("", FramingError, "framing"),
        ("$SD,5.3*13", FramingError, "framing"),
        (f"$GP-MC,5.3*{nmea_checksum('GP-MC,5.3'):02X}", FramingError, "framing"),
        ("$SDDPT,5.\xb03,0.4,*79", FramingError, "bad_char"),
        ("$SDDPT,5.3\x07,0.4,*79", FramingError, "bad_char"),
        ("$SDDPT,5.3*,0.4,*79", FramingError, "bad_char"),
    ],
)
def test_bad_frames_raise_typed_errors(line: str, exc: type[NmeaError], kind: str) -> None:
    with pytest.raises(exc) as info:
        split_frame(line)
    assert info.value.kind == kind
    assert isinstance(info.value, SailDriversError) and isinstance(info.value, SailbotError)
    assert isinstance(info.value, ValueError)


def test_missing_checksum_can_be_allowed() -> None:
    assert split_frame("$SDDPT,5.3,0.4,", require_checksum=False).fields == ("5.3", "0.4", "")


def test_length_limit_counts_dollar_and_crlf() -> None:
    fields = ["X" * (MAX_SENTENCE_LEN - len("$IIXDR,*hh\r\n"))]
    line = build_frame("IIXDR", fields)
    assert len(line) == MAX_SENTENCE_LEN
    split_frame(line, max_len=MAX_SENTENCE_LEN)
    with pytest.raises(FramingError) as info:
        build_frame("IIXDR", [fields[0] + "X"])
    assert info.value.kind == "overlong" and "83 characters" in str(info.value)
    with pytest.raises(FramingError, match="over the limit of 82"):
        split_frame(build_frame("IIXDR", [fields[0] + "X"], max_len=None), max_len=MAX_SENTENCE_LEN)


def test_build_frame_refuses_reserved_characters_in_fields() -> None:
    for bad in ("1*2", "a,b", "$", "\r", "é"):
        with pytest.raises(FieldError, match="field 1"):
            build_frame("GPWPL", [bad])
