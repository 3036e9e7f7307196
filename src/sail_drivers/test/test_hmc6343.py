"""HMC6343 compass protocol: 6-byte big-endian answers, range checks, commands, responder over a real pty."""

from __future__ import annotations

import math
import os
import struct

import pytest
import serial
from hypothesis import given, settings
from hypothesis import strategies as st

from sail_drivers.errors import Hmc6343Error, ResponseError, SailDriversError, UnsupportedCommandError
from sail_drivers.hmc6343 import (
    COMMANDS,
    Hmc6343Attitude,
    Hmc6343Command,
    Hmc6343Responder,
    Hmc6343Tilt,
    command_from_byte,
    decode_heading,
    decode_tilt,
    encode_heading,
    encode_tilt,
    hmc6343_from_imu_reading,
    imu_reading_from_hmc6343,
)
from sail_msgs_py.readings import ImuReading

D = math.radians


def test_heading_answer_layout_is_big_endian_tenths() -> None:
    raw = encode_heading(Hmc6343Attitude(D(123.4), D(-5.6), D(7.8)))
    assert raw == bytes([0x04, 0xD2, 0xFF, 0xC8, 0x00, 0x4E])  # 1234, -56, 78
    att = decode_heading(raw)
    assert math.degrees(att.heading_rad) == pytest.approx(123.4)
    assert math.degrees(att.pitch_rad) == pytest.approx(-5.6)
    assert math.degrees(att.roll_rad) == pytest.approx(7.8)


def test_heading_wraps_into_0_3599() -> None:
    assert struct.unpack(">H", encode_heading(Hmc6343Attitude(D(359.97), 0.0, 0.0))[:2])[0] == 0
    assert struct.unpack(">H", encode_heading(Hmc6343Attitude(D(-10.0), 0.0, 0.0))[:2])[0] == 3500
    assert struct.unpack(">H", encode_heading(Hmc6343Attitude(D(725.0), 0.0, 0.0))[:2])[0] == 50
    assert decode_heading(struct.pack(">Hhh", 3600, 0, 0)).heading_rad == 0.0  # datasheet's 3600 = north


@pytest.mark.parametrize(
    ("att", "match"),
    [
        (Hmc6343Attitude(float("nan"), 0.0, 0.0), "heading = nan"),
        (Hmc6343Attitude(0.0, D(90.1), 0.0), r"pitch = 90.1 deg: must be in \[-90, 90\]"),
        (Hmc6343Attitude(0.0, 0.0, D(-91.0)), "roll"),
        (Hmc6343Attitude(0.0, float("inf"), 0.0), "pitch = inf"),
    ],
)
def test_encode_refuses_out_of_range(att: Hmc6343Attitude, match: str) -> None:
    with pytest.raises(ResponseError, match=match):
        encode_heading(att)


@pytest.mark.parametrize(
    ("raw", "match"),
    [
        (b"\x00" * 5, "5 bytes: must be exactly 6"),
        (b"\x00" * 7, "7 bytes"),
        (struct.pack(">Hhh", 3601, 0, 0), r"heading = 3601 tenths of a degree: must be in \[0, 3600\]"),
        (struct.pack(">Hhh", 0, 901, 0), "pitch = 901"),
        (struct.pack(">Hhh", 0, 0, -901), "roll = -901"),
    ],
)
def test_decode_refuses_bad_answers(raw: bytes, match: str) -> None:
    with pytest.raises(ResponseError, match=match) as info:
        decode_heading(raw)
    assert isinstance(info.value, Hmc6343Error) and isinstance(info.value, SailDriversError)


@settings(max_examples=300, deadline=None)
@given(st.floats(-10.0, 10.0), st.floats(D(-90.0), D(90.0)), st.floats(D(-90.0), D(90.0)))
def test_encode_decode_round_trip_to_a_twentieth_of_a_degree(h: float, p: float, r: float) -> None:
    back = decode_heading(encode_heading(Hmc6343Attitude(h, p, r)))
    dh = (back.heading_rad - h + math.pi) % (2 * math.pi) - math.pi
    assert abs(dh) <= D(0.05) + 1e-12
    assert abs(back.pitch_rad - p) <= D(0.05) + 1e-12 and abs(back.roll_rad - r) <= D(0.05) + 1e-12
    assert 0.0 <= back.heading_rad < 2 * math.pi


def test_tilt_answer() -> None:
    raw = encode_tilt(Hmc6343Tilt(D(-1.5), D(2.5), 21.3))
    assert raw == struct.pack(">hhh", -15, 25, 213)
    t = decode_tilt(raw)
    assert math.degrees(t.pitch_rad) == pytest.approx(-1.5) and t.temperature_c == pytest.approx(21.3)
    with pytest.raises(ResponseError, match="temperature"):
        encode_tilt(Hmc6343Tilt(0.0, 0.0, 200.0))


def test_imu_reading_conversion_signs() -> None:
    """Heading 90 deg magnetic (east) with 0 variation is ENU yaw 0; chip pitch up is FLU pitch negative."""
    imu = imu_reading_from_hmc6343(Hmc6343Attitude(D(90.0), D(5.0), D(-3.0)), 1.5)
    assert imu.yaw_enu_rad == pytest.approx(0.0, abs=1e-12)
    assert imu.pitch_rad == pytest.approx(D(-5.0)) and imu.roll_rad == pytest.approx(D(-3.0))
    with_var = imu_reading_from_hmc6343(Hmc6343Attitude(D(88.0), 0.0, 0.0), 0.0, variation_rad=D(2.0))
    assert with_var.yaw_enu_rad == pytest.approx(0.0, abs=1e-12)
    r = ImuReading(stamp_s=0.0, yaw_enu_rad=D(120.0), pitch_rad=D(-4.0), roll_rad=D(10.0))
    att = hmc6343_from_imu_reading(r, variation_rad=D(1.0))
    assert math.degrees(att.heading_rad) == pytest.approx(330.0 - 1.0)
    back = imu_reading_from_hmc6343(decode_heading(encode_heading(att)), 0.0, variation_rad=D(1.0))
    assert back.yaw_enu_rad == pytest.approx(r.yaw_enu_rad, abs=D(0.05))
    assert back.pitch_rad == pytest.approx(r.pitch_rad, abs=D(0.05))


def test_every_documented_command_has_a_spec() -> None:
    assert set(COMMANDS) == set(Hmc6343Command)
    assert COMMANDS[Hmc6343Command.POST_HEADING].response_len == 6 and COMMANDS[Hmc6343Command.POST_HEADING].answered
    assert int(Hmc6343Command.POST_ACCEL) == 0x40 and int(Hmc6343Command.POST_MAG) == 0x45
    assert int(Hmc6343Command.POST_TILT) == 0x55
    with pytest.raises(UnsupportedCommandError, match="0x51 is not a command") as info:
        command_from_byte(0x51)
    assert info.value.command == 0x51


def test_responder_answers_heading_tilt_and_op_mode() -> None:
    resp = Hmc6343Responder(Hmc6343Attitude(D(10.0), D(1.0), D(-2.0)), temperature_c=18.0)
    out, errors = resp.feed(b"\x50\x55\x65")
    assert errors == [] and len(out) == 6 + 6 + 1
    assert math.degrees(decode_heading(out[:6]).heading_rad) == pytest.approx(10.0)
    assert decode_tilt(out[6:12]).temperature_c == pytest.approx(18.0)
    assert out[12] == 0x11  # run mode, level orientation
    assert resp.feed(b"\x73\x76\x65")[0] == bytes([0x0A])  # upright edge, standby
    assert resp.answered == 6


def test_responder_rejects_raw_posts_and_eeprom_explicitly() -> None:
    resp = Hmc6343Responder()
    out, errors = resp.feed(b"\x40\x45")
    assert out == b"" and [e.command for e in errors] == [0x40, 0x45]
    assert "POST_ACCEL" in str(errors[0]) and "answered: 0x50, 0x55, 0x65" in str(errors[0])
    # EEPROM read: its address byte (0x50 here!) is consumed, not answered as post-heading
    out, errors = resp.feed(b"\xe1\x50")
    assert out == b"" and [e.command for e in errors] == [0xE1]
    # EEPROM write split across reads: 0xF1, address, data; then a real 0x50
    assert resp.feed(b"\xf1") == (b"", [])
    assert resp.feed(b"\x50")[0] == b""
    out, errors = resp.feed(b"\x55\x50")
    assert [e.command for e in errors] == [0xF1] and len(out) == 6
    out, errors = resp.feed(b"\x00\x50")
    assert [e.command for e in errors] == [0x00] and len(out) == 6
    assert resp.rejected == 5


def test_compass_exchange_over_a_real_pty() -> None:
    """The MCU side polls 0x50 through a pty; the emulated compass answers 6 bytes each time."""
    master, slave = os.openpty()
    try:
        mcu = serial.Serial(os.ttyname(slave), 115200, timeout=1.0)
        resp = Hmc6343Responder()
        for k in range(20):
            resp.attitude = Hmc6343Attitude(D(18.0 * k), D(k - 10.0), D(10.0 - k))
            mcu.write(bytes([Hmc6343Command.POST_HEADING]))
            mcu.flush()
            cmd = os.read(master, 16)
            out, errors = resp.feed(cmd)
            assert errors == []
            os.write(master, out)
            got = decode_heading(mcu.read(6))
            assert math.degrees(got.heading_rad) == pytest.approx(18.0 * k)
            assert math.degrees(got.pitch_rad) == pytest.approx(k - 10.0)
        mcu.close()
    finally:
        os.close(master)
        os.close(slave)


def test_responder_never_raises_on_an_attitude_it_cannot_encode() -> None:
    resp = Hmc6343Responder(Hmc6343Attitude(float("nan"), 0.0, 0.0))
    out, errors = resp.feed(b"\x50")
    assert out == b"" and len(errors) == 1 and isinstance(errors[0], ResponseError)
    resp.attitude = Hmc6343Attitude(D(45.0), 0.0, 0.0)
    out, errors = resp.feed(b"\x50")
    assert errors == [] and math.degrees(decode_heading(out).heading_rad) == pytest.approx(45.0)
    with pytest.raises(UnsupportedCommandError, match="POST_MAG"):
        resp.answer(Hmc6343Command.POST_MAG)
