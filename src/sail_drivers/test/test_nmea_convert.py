"""Sentences <-> sail_msgs_py.readings: frames, signs and the DESIGN section 5 wire conventions."""

from __future__ import annotations

import datetime as dt
import math

import pynmea2
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sail_drivers.errors import ConversionError
from sail_drivers.nmea import convert as cv
from sail_drivers.nmea import emit, parse
from sail_drivers.nmea.sentences import Gga, Hdg, Hdm, Hdt, Mwv, Rmc, Rsa, Vhw, Xdr
from sail_msgs_py.frames import KNOT_MPS, wrap_pi
from sail_msgs_py.readings import GpsReading, ImuReading, WaterSpeedReading, WindReading

ZEUS_RMC = "$GPRMC,094737,A,5251.0093,N,00518.8170,E,5.6,230.5,200818,1.4,E,A*1F"
ZEUS_GGA = "$GPGGA,094736,5251.0094,N,00518.8172,E,1,12,0.60,-4,M,46.8,M,,*4B"
ZEUS_XDR = "$IIXDR,C,,C,AIRTEMP,A,-1.0,D,HEEL,A,2.9,D,TRIM,P,,B,BARO,A,-3.9,D,RUDDER*29"
UTC = dt.datetime(2026, 6, 1, 12, 30, 15, 250_000, tzinfo=dt.UTC)


def test_gps_reading_from_a_real_rmc_and_gga() -> None:
    rmc, gga = parse(ZEUS_RMC), parse(ZEUS_GGA)
    assert isinstance(rmc, Rmc) and isinstance(gga, Gga)
    r = cv.gps_reading_from_rmc(rmc, 12.5, gga=gga)
    assert r.stamp_s == 12.5 and r.valid
    assert r.lat_deg == pytest.approx(52.850155) and r.lon_deg == pytest.approx(5.313616666)
    assert r.sog_mps == pytest.approx(5.6 * KNOT_MPS)
    # course 230.5 deg true (towards south-west) is ENU yaw 90 - 230.5 = -140.5 deg
    assert math.degrees(r.cog_enu_rad) == pytest.approx(-140.5)
    ve, vn = r.vel_enu_mps
    assert ve < 0 and vn < 0
    assert r.horizontal_sigma_m == pytest.approx(0.60 * 4.0)
    assert cv.gps_reading_from_rmc(rmc, 0.0).horizontal_sigma_m == 2.5
    assert cv.sigma_from_gga(Gga(None, 1.0, 2.0, quality=4, hdop=0.8)) == pytest.approx(0.016)  # RTK fixed
    assert cv.sigma_from_gga(Gga(None, 1.0, 2.0, quality=1, hdop=0.0)) is None
    assert cv.sigma_from_gga(Gga(None, 1.0, 2.0, quality=0, hdop=1.0)) is None


def test_invalid_fixes() -> None:
    void = parse("$GPRMC,,V,,,,,,,,,,N*53")
    with pytest.raises(ConversionError, match="no position"):
        cv.gps_reading_from_rmc(void, 0.0)
    rmc = Rmc(None, False, 1.0, 2.0, 0.0, None, None)
    assert not cv.gps_reading_from_rmc(rmc, 0.0).valid
    gga0 = Gga(None, 1.0, 2.0, quality=0)
    assert not cv.gps_reading_from_rmc(Rmc(None, True, 1.0, 2.0, None, None, None), 0.0, gga=gga0).valid


@settings(max_examples=200, deadline=None)
@given(st.floats(-80, 80), st.floats(-179.9, 179.9), st.floats(0.0, 10.0), st.floats(-math.pi, math.pi))
def test_gps_reading_to_rmc_to_pynmea2_and_back(lat: float, lon: float, sog: float, cog: float) -> None:
    reading = GpsReading(stamp_s=3.0, lat_deg=lat, lon_deg=lon, sog_mps=sog, cog_enu_rad=cog, horizontal_sigma_m=3.0)
    line = emit(cv.rmc_from_gps_reading(reading, UTC))
    p = pynmea2.parse(line, check=True)
    assert p.latitude == pytest.approx(lat, abs=1e-6) and p.longitude == pytest.approx(lon, abs=1e-6)
    assert p.datetime == UTC.replace(microsecond=250_000)
    # pynmea2's true course, clockwise from north, is the ENU yaw mirrored about 45 deg
    assert abs(wrap_pi(math.radians(90.0 - float(p.true_course)) - cog)) < math.radians(0.051) or sog < 1e-9
    back = cv.gps_reading_from_rmc(parse(line), 3.0, gga=parse(emit(cv.gga_from_gps_reading(reading, UTC))))
    assert back.sog_mps == pytest.approx(sog, abs=0.003) and back.horizontal_sigma_m == pytest.approx(3.0, abs=0.02)


def test_mwv_wind_from_starboard_beam() -> None:
    """Wind from 90 deg clockwise of the bow = from starboard: awa is -90 deg; the air moves to port (+y)."""
    r = cv.wind_reading_from_mwv(
        parse("$WIMWV,90.0,R,10.0,M,A*" + f"{pynmea2.NMEASentence.checksum('WIMWV,90.0,R,10.0,M,A'):02X}"), 1.0
    )
    assert math.degrees(r.awa_rad) == pytest.approx(-90.0)
    vx, vy = r.velocity_flu_mps
    assert vx == pytest.approx(0.0, abs=1e-9) and vy == pytest.approx(10.0)


@settings(max_examples=200, deadline=None)
@given(st.floats(-math.pi, math.pi, exclude_max=True), st.floats(0.0, 40.0))
def test_wind_reading_mwv_round_trip(awa: float, aws: float) -> None:
    reading = WindReading(stamp_s=2.0, awa_rad=awa, aws_mps=aws)
    line = emit(cv.mwv_from_wind_reading(reading))
    assert line.startswith("$WIMWV,") and ",R," in line
    p = pynmea2.parse(line, check=True)
    assert abs(wrap_pi(-math.radians(float(p.wind_angle)) - awa)) <= math.radians(0.05) + 1e-9
    back = cv.wind_reading_from_mwv(parse(line), 2.0)
    assert abs(wrap_pi(back.awa_rad - awa)) <= math.radians(0.05) + 1e-9
    assert back.aws_mps == pytest.approx(aws, abs=0.005 * KNOT_MPS + 1e-9)


def test_true_or_invalid_mwv_is_not_apparent_wind() -> None:
    with pytest.raises(ConversionError, match="needs 'R'"):
        cv.wind_reading_from_mwv(Mwv(0.1, "T", 5.0), 0.0)
    with pytest.raises(ConversionError, match="invalid"):
        cv.wind_reading_from_mwv(Mwv(0.1, "R", 5.0, valid=False), 0.0)


def test_headings_to_enu_yaw() -> None:
    assert cv.imu_reading_from_heading(Hdt(math.radians(90.0)), 0.0).yaw_enu_rad == pytest.approx(0.0)
    assert cv.imu_reading_from_heading(Hdt(0.0), 0.0).yaw_enu_rad == pytest.approx(math.pi / 2)
    hdg = parse("$SDHDG,229.8,,,1.3,E*36")
    assert isinstance(hdg, Hdg)
    assert math.degrees(cv.true_heading_rad(hdg)) == pytest.approx(231.1)
    hdm = Hdm(math.radians(218.634))
    with pytest.raises(ConversionError, match="default_variation_rad"):
        cv.true_heading_rad(hdm)
    assert math.degrees(cv.true_heading_rad(hdm, default_variation_rad=math.radians(-2.0))) == pytest.approx(216.634)
    with pytest.raises(ConversionError):
        cv.true_heading_rad(Hdg(1.0))
    r = ImuReading(stamp_s=0.0, yaw_enu_rad=-2.0)
    assert cv.imu_reading_from_heading(parse(emit(cv.hdt_from_imu_reading(r))), 0.0).yaw_enu_rad == pytest.approx(
        -2.0, abs=math.radians(0.05)
    )


def test_attitude_from_real_xdr_and_pypilot() -> None:
    zeus = parse(ZEUS_XDR)
    assert isinstance(zeus, Xdr)
    att = cv.attitude_from_xdr(zeus)
    assert math.degrees(att.roll_rad) == pytest.approx(-1.0)  # heel -1.0: port side down
    assert math.degrees(att.pitch_rad) == pytest.approx(-2.9)  # trim 2.9 bow up = FLU pitch -2.9
    ptch, roll = parse("$APXDR,A,0.135,D,PTCH*7C"), parse("$APXDR,A,3.861,D,ROLL*65")
    merged = cv.attitude_from_xdr(ptch).merged(cv.attitude_from_xdr(roll))
    assert math.degrees(merged.pitch_rad) == pytest.approx(-0.135)
    assert math.degrees(merged.roll_rad) == pytest.approx(3.861)
    imu = cv.imu_reading_from_heading(parse("$APHDM,218.634,M*39"), 4.0, attitude=merged, default_variation_rad=0.0)
    assert imu.roll_rad == merged.roll_rad and imu.pitch_rad == merged.pitch_rad
    assert math.degrees(imu.yaw_enu_rad) == pytest.approx(90.0 - 218.634)
    again = cv.attitude_from_xdr(parse(emit(cv.xdr_from_attitude(att))))
    assert again.roll_rad == pytest.approx(att.roll_rad) and again.pitch_rad == pytest.approx(att.pitch_rad)
    with pytest.raises(ConversionError):
        cv.xdr_from_attitude(cv.Attitude())


def test_water_speed() -> None:
    vhw = parse("$SDVHW,231.3,T,229.9,M,6.6,N,12.3,K*71")
    assert isinstance(vhw, Vhw)
    assert cv.water_speed_from_vhw(vhw, 1.0).speed_mps == pytest.approx(6.6 * KNOT_MPS)
    line = emit(cv.vhw_from_water_speed(WaterSpeedReading(stamp_s=0.0, speed_mps=2.0)))
    p = pynmea2.parse(line, check=True)
    assert float(p.water_speed_knots) == pytest.approx(2.0 / KNOT_MPS, abs=0.005)
    assert float(p.water_speed_km) == pytest.approx(7.2, abs=0.005)
    with pytest.raises(ConversionError):
        cv.water_speed_from_vhw(Vhw(None, None, None), 0.0)


def test_rudder_is_negated_between_ros_and_the_wire() -> None:
    """/cmd/rudder +0.1 rad turns to port; on the wire RSA is positive to starboard: -5.7 deg."""
    line = emit(cv.rsa_from_rudder_cmd(0.1))
    assert line.startswith("$AGRSA,-5.7,A,,V*")
    rsa = parse(line)
    assert isinstance(rsa, Rsa)
    assert cv.rudder_cmd_from_rsa(rsa) == pytest.approx(0.1, abs=math.radians(0.05))
    assert float(pynmea2.parse(line, check=True).rsa_starboard) == pytest.approx(-5.7)
    with pytest.raises(ConversionError):
        cv.rudder_cmd_from_rsa(Rsa(0.1, starboard_valid=False))
    with pytest.raises(ConversionError):
        cv.rsa_from_rudder_cmd(float("nan"))


def test_sail_sheet_xdr() -> None:
    line = emit(cv.xdr_from_sail_cmd(math.radians(34.4)))
    assert line.startswith("$AGXDR,A,34.4,D,SAIL*")
    assert math.degrees(cv.sail_cmd_from_xdr(parse(line))) == pytest.approx(34.4)
    assert cv.sail_cmd_from_xdr(parse(emit(cv.xdr_from_sail_cmd(math.pi / 2)))) == math.pi / 2
    for bad in (-0.01, 1.6, float("nan"), float("inf")):
        with pytest.raises(ConversionError, match="sheet limit"):
            cv.xdr_from_sail_cmd(bad)
    assert cv.sail_cmd_from_xdr(parse(ZEUS_XDR)) is None
    with pytest.raises(ConversionError, match=r"95\.0 deg"):
        cv.sail_cmd_from_xdr(
            parse("$AGXDR,A,95.0,D,SAIL*" + f"{pynmea2.NMEASentence.checksum('AGXDR,A,95.0,D,SAIL'):02X}")
        )
