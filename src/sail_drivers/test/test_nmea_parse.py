"""parse(): any talker, typed errors naming the field and what is allowed, SI values."""

from __future__ import annotations

import datetime as dt
import math

import pytest

from sail_drivers.errors import FieldError, NmeaError, UnsupportedSentence
from sail_drivers.nmea import parse
from sail_drivers.nmea.framing import nmea_checksum
from sail_drivers.nmea.sentences import Gga, Hdg, Hdm, Hdt, Mwv, Rmc, Rsa, Vhw, Wpl, Xdr
from sail_msgs_py.frames import KNOT_MPS


def line(body: str) -> str:
    return f"${body}*{nmea_checksum(body):02X}\r\n"


@pytest.mark.parametrize("talker", ["GP", "GN", "GL", "II", "WI", "SD", "HC", "AP", "AG", "U0"])
def test_any_talker_is_accepted_and_kept(talker: str) -> None:
    s = parse(line(f"{talker}HDT,12.5,T"))
    assert isinstance(s, Hdt) and s.talker == talker
    assert s.heading_rad == pytest.approx(math.radians(12.5))


def test_bytes_are_accepted() -> None:
    assert isinstance(parse(line("HCHDM,1.0,M").encode()), Hdm)


@pytest.mark.parametrize(
    ("text", "kind", "stype"),
    [
        (line("PGRME,15.0,M,45.0,M,25.0,M"), "proprietary", "GRME"),
        (line("PSMDST,1,2"), "proprietary", "SMDST"),
        ("!AIVDM,1,1,,A,13aEOK?P00PD2wVMdLDRhgvL289?,0*26", "encapsulated", "VDM"),
        (line("GPGSV,3,1,12,07,10,333,39"), "unsupported", "GSV"),
        (line("SDDPT,5.3,0.4,"), "unsupported", "DPT"),
    ],
)
def test_well_formed_but_unsupported_is_reported_as_such(text: str, kind: str, stype: str) -> None:
    with pytest.raises(UnsupportedSentence) as info:
        parse(text)
    assert info.value.kind == kind and info.value.sentence_type == stype


@pytest.mark.parametrize(
    ("body", "needs"),
    [
        ("GPRMC,094737,A,5251.0093,N,00518.8170,E,5.6,230.5,200818,1.4", "11 to 13"),
        ("GPRMC,094737,A,5251.0093,N,00518.8170,E,5.6,230.5,200818,1.4,E,A,S,X", "11 to 13"),
        ("HCHDT,12.0", "needs 2"),
        ("HCHDT,12.0,T,", "needs 2"),
        ("WIMWV,57.5,R,13.0,N", "needs 5"),
        ("IIXDR,A,1.0,D", "4 to 80 in steps of 4"),
        ("IIXDR,A,1.0,D,HEEL,A", "4 to 80 in steps of 4"),
    ],
)
def test_wrong_field_counts_are_field_count_errors(body: str, needs: str) -> None:
    with pytest.raises(FieldError, match=needs) as info:
        parse(line(body))
    assert info.value.kind == "field_count"


@pytest.mark.parametrize(
    ("body", "match"),
    [
        ("HCHDT,nan,T", r"field 1 \(heading, deg true\) = 'nan': must be a plain finite decimal"),
        ("HCHDT,inf,T", "'inf'"),
        ("HCHDT,-Infinity,T", "'-Infinity'"),
        ("HCHDT,1e2,T", "'1e2'"),
        ("HCHDT,361.0,T", r"must be in \[0, 360\]"),
        ("HCHDT,,T", "a value is required"),
        ("WIMWV,57.5,R,NaN,N,A", r"field 3 \(wind speed\)"),
        ("WIMWV,57.5,R,13.0,X,A", "must be one of N, M, K, S"),
        ("WIMWV,57.5,Q,13.0,N,A", "reference"),
        ("GPRMC,094737,A,9151.0093,N,00518.8170,E,5.6,230.5,200818,,,A", "at most 90 degrees"),
        ("GPRMC,094737,A,5260.5000,N,00518.8170,E,5.6,230.5,200818,,,A", "minutes < 60"),
        ("GPRMC,094737,A,5251.0093,X,00518.8170,E,5.6,230.5,200818,,,A", "latitude direction"),
        ("GPRMC,094737,A,5251.0093,N,518.8170,E,5.6,230.5,200818,,,A", "dddmm.mmmm"),
        ("GPRMC,094737,A,5251.0093,N,,E,5.6,230.5,200818,,,A", "longitude"),
        ("GPRMC,254737,A,5251.0093,N,00518.8170,E,5.6,230.5,200818,,,A", "time of day"),
        ("GPRMC,094737,A,5251.0093,N,00518.8170,E,5.6,230.5,320818,,,A", "valid calendar date"),
        ("GPRMC,094737,A,5251.0093,N,00518.8170,E,-5.6,230.5,200818,,,A", "speed over ground"),
        ("GPRMC,094737,X,5251.0093,N,00518.8170,E,5.6,230.5,200818,,,A", "status"),
        ("GPGGA,094736,5251.0094,N,00518.8172,E,,12,0.60,-4,M,46.8,M,,", "fix quality"),
        ("GPGGA,094736,5251.0094,N,00518.8172,E,1,1x,0.60,-4,M,46.8,M,,", "satellites"),
        ("AGRSA,95.0,A,,V", r"must be in \[-90, 90\]"),
        ("IIXDR,AB,1.0,D,HEEL", "type"),
        ("IIXDR,A,nan,D,HEEL", "transducer 1 value"),
        ("GPWPL,,,,,WP1", "latitude"),
    ],
)
def test_bad_fields_name_the_field_the_value_and_what_is_allowed(body: str, match: str) -> None:
    with pytest.raises(FieldError, match=match) as info:
        parse(line(body))
    assert info.value.kind == "field" and body[:5] in str(info.value)


def test_rmc_versions_and_values_in_si() -> None:
    v20 = parse(line("GPRMC,225446,A,4916.45,N,12311.12,W,000.5,054.7,191194,020.3,E"))
    assert isinstance(v20, Rmc) and v20.mode is None
    assert v20.lat_deg == pytest.approx(49 + 16.45 / 60) and v20.lon_deg == pytest.approx(-(123 + 11.12 / 60))
    assert v20.sog_mps == pytest.approx(0.5 * KNOT_MPS) and v20.course_true_rad == pytest.approx(math.radians(54.7))
    assert v20.mag_variation_rad == pytest.approx(math.radians(20.3))
    assert v20.datetime_utc == dt.datetime(1994, 11, 19, 22, 54, 46, tzinfo=dt.UTC)
    v41 = parse(line("GNRMC,001031.00,A,4404.13993,N,12118.86023,W,0.146,,100117,,,A,V"))
    assert isinstance(v41, Rmc) and v41.nav_status == "V" and v41.course_true_rad is None and v41.talker == "GN"
    void = parse(line("GPRMC,,V,,,,,,,,,,N"))
    assert isinstance(void, Rmc) and not void.valid and void.lat_deg is None and void.time_utc is None


def test_leap_second_and_fractional_time() -> None:
    s = parse(line("GPRMC,235960.50,A,5251.0093,N,00518.8170,E,5.6,230.5,311216,,,A"))
    assert isinstance(s, Rmc) and s.time_utc == dt.time(23, 59, 59, 999_999, tzinfo=dt.UTC)
    s = parse(line("GPGGA,132820.70,4134.49822493,N,09345.03347183,W,2,09,1.0,277.995,M,-31.442,M,7.6,0133"))
    assert isinstance(s, Gga) and s.time_utc.microsecond == 700_000 and s.dgps_station == "0133"
    assert s.geoid_sep_m == pytest.approx(-31.442) and s.dgps_age_s == pytest.approx(7.6)


def test_mwv_units_and_invalid_status() -> None:
    for unit, scale in (("N", KNOT_MPS), ("M", 1.0), ("K", 1 / 3.6), ("S", 1609.344 / 3600)):
        s = parse(line(f"WIMWV,270.0,R,10.0,{unit},A"))
        assert isinstance(s, Mwv) and s.speed_mps == pytest.approx(10.0 * scale) and s.speed_unit == unit
        assert s.angle_rad == pytest.approx(1.5 * math.pi)
    v = parse(line("WIMWV,,R,,N,V"))
    assert isinstance(v, Mwv) and not v.valid and v.angle_rad is None and v.speed_mps is None
    with pytest.raises(FieldError, match="a value is required"):
        parse(line("WIMWV,,R,,N,A"))


def test_hdg_true_heading_and_vhw() -> None:
    s = parse(line("SDHDG,229.8,2.0,W,1.3,E"))
    assert isinstance(s, Hdg)
    assert s.magnetic_heading_rad == pytest.approx(math.radians(227.8))
    assert s.true_heading_rad == pytest.approx(math.radians(229.1))
    assert parse(line("SDHDG,229.8,,,,")).true_heading_rad is None
    v = parse(line("SDVHW,,T,,M,,N,18.0,K"))
    assert isinstance(v, Vhw) and v.speed_mps == pytest.approx(5.0) and v.heading_true_rad is None


def test_xdr_quadruples_in_si_and_rsa() -> None:
    s = parse(line("IIXDR,C,21.5,C,AIRTEMP,A,-1.0,D,HEEL,A,2.9,D,TRIM,P,1.013,B,BARO,A,,D,RUDDER"))
    assert isinstance(s, Xdr) and [t.name for t in s.transducers] == ["AIRTEMP", "HEEL", "TRIM", "BARO", "RUDDER"]
    assert s.angle_rad("heel") == pytest.approx(math.radians(-1.0))
    assert s.angle_rad("RUDDER", "TRIM") == pytest.approx(math.radians(2.9))  # RUDDER is empty: next name
    assert s.get("BARO").value == pytest.approx(101_300.0) and s.get("AIRTEMP").value == 21.5
    assert s.get("NOPE") is None
    r = parse(line("IIRSA,-10.0,A,,V"))
    assert isinstance(r, Rsa) and r.starboard_rad == pytest.approx(math.radians(-10.0)) and r.port_rad is None
    assert r.starboard_valid and not r.port_valid


def test_wpl() -> None:
    w = parse(line("GPWPL,4917.16,N,12310.64,W,003"))
    assert isinstance(w, Wpl) and w.name == "003" and w.lon_deg == pytest.approx(-(123 + 10.64 / 60))


def test_every_error_is_an_nmea_error_with_the_line() -> None:
    with pytest.raises(NmeaError) as info:
        parse(line("HCHDT,400,T"))
    assert info.value.line.startswith("$HCHDT,400,T")
