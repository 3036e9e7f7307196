"""NmeaStream counters and a real serial link: a pty pair and a pyserial URL, no mocks."""

from __future__ import annotations

import os
import random
import time
from pathlib import Path

import pytest
import serial

from sail_drivers.errors import SailDriversError
from sail_drivers.nmea import Hdt, Mwv, Rsa, emit
from sail_drivers.nmea.stream import NmeaStream, read_capture_lines

LINES = [emit(Hdt(0.01 * k), talker="HC") for k in range(50)] + [emit(Mwv(0.1, "R", 5.0 + k)) for k in range(50)]


def test_stats_separate_good_bad_and_skipped() -> None:
    s = NmeaStream(keep_errors=3)
    data = "".join(LINES[:5]) + "junk\r\n" + "$GPGSV,1,1,00*79\r\n" + "$HCHDT,1.0,T*00\r\n" * 5 + "$PGRMZ,1*00\r\n"
    out = s.feed(data.encode())
    assert len(out) == 5
    st = s.stats()
    assert st["good"] == 5 and st["garbage"] == 1 and st["checksum"] == 6 and st["bad"] == 7
    assert st["skipped"] == 1 and st["unsupported"] == 1 and st["bytes"] == len(data)
    assert len(s.recent_errors) == 3 and all(e.kind == "checksum" for e in s.recent_errors)
    assert s.by_type == {"HDT": 5}


def test_read_capture_lines_skips_comments_and_names_missing_files(tmp_path: Path) -> None:
    p = tmp_path / "c.log"
    p.write_bytes(b"# header\r\n\r\n$HCHDT,1.0,T*2A\r\n  # indented comment\n$X\xb0\n")
    assert list(read_capture_lines(p)) == [(3, "$HCHDT,1.0,T*2A"), (5, "$X\xb0")]
    with pytest.raises(SailDriversError, match=r"nope\.log: cannot read it"):
        list(read_capture_lines(tmp_path / "nope.log"))


def test_sentences_through_a_real_pty_in_random_pieces_with_noise() -> None:
    rng = random.Random(8)
    master, slave = os.openpty()
    port = serial.Serial(os.ttyname(slave), 115200, timeout=0.05)
    try:
        stream = NmeaStream()
        payload = bytearray()
        for line in LINES:
            payload += line.encode()
            if rng.random() < 0.2:
                payload += bytes(rng.randrange(256) for _ in range(rng.randrange(1, 20))).replace(b"$", b"")
                payload += b"\r\n"
        sent = 0
        got = []
        deadline = time.monotonic() + 10.0
        while (sent < len(payload) or len(got) < len(LINES)) and time.monotonic() < deadline:
            if sent < len(payload):
                n = rng.randrange(1, 40)
                os.write(master, payload[sent : sent + n])
                sent += n
            got += stream.feed(port.read(port.in_waiting or 1))
        assert [emit(s) for s in got] == LINES
        assert stream.good == len(LINES)
    finally:
        port.close()
        os.close(master)
        os.close(slave)


def test_pyserial_loop_url() -> None:
    port = serial.serial_for_url("loop://", timeout=0.1)
    try:
        stream = NmeaStream()
        cmd = emit(Rsa(0.2), talker="AG").encode()
        port.write(cmd[:7])
        assert stream.feed(port.read(7)) == []
        port.write(cmd[7:])
        (rsa,) = stream.feed(port.read(len(cmd) - 7))
        assert isinstance(rsa, Rsa) and rsa.talker == "AG"
    finally:
        port.close()
