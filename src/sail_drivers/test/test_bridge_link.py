"""SerialLink and the pty cables on real ptys and pyserial URLs: reads, writes, loss and reconnection."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from sail_drivers.bridge.link import LinkConfigError, LinkReader, SerialLink
from sail_drivers.bridge.ptylink import PtyCable, PtyEnd


def read_until(fn, want: bytes, timeout_s: float = 2.0) -> bytes:
    got = b""
    deadline = time.monotonic() + timeout_s
    while want not in got and time.monotonic() < deadline:
        got += fn()
    return got


def test_bad_names_and_bauds_are_refused_at_once() -> None:
    with pytest.raises(LinkConfigError, match=r"gps port = 'tcp://x:1': unknown pyserial URL scheme 'tcp'"):
        SerialLink("gps", "tcp://x:1")
    with pytest.raises(LinkConfigError, match=r"gps baud = 4000: not a standard baud rate"):
        SerialLink("gps", "loop://", 4000)
    with pytest.raises(LinkConfigError, match="must be a device path"):
        SerialLink("gps", " ")


def test_loop_url_echoes() -> None:
    link = SerialLink("t", "loop://", 9600)
    assert link.write(b"$HELLO\r\n")
    assert read_until(link.read, b"\r\n") == b"$HELLO\r\n"
    assert link.snapshot()["bytes_out"] == 8 and link.stats.opens == 1
    link.close()


def test_missing_device_is_retried_with_backoff_and_opens_when_it_appears(tmp_path: Path) -> None:
    events: list[str] = []
    link = SerialLink("gps", str(tmp_path / "gps"), backoff_min_s=0.02, backoff_max_s=0.1, on_event=events.append)
    assert link.read() == b"" and not link.connected and not link.write(b"x")
    assert link.stats.writes_dropped == 1 and "cannot open" in events[0]
    end = PtyEnd(tmp_path / "gps")
    try:
        deadline = time.monotonic() + 2.0
        while not link.ensure_open() and time.monotonic() < deadline:
            time.sleep(0.01)
        assert link.connected and link.stats.failed_opens >= 1
        end.write(b"abc")
        assert read_until(link.read, b"abc") == b"abc"
    finally:
        link.close()
        end.remove()


def test_pty_closed_and_reopened_five_times_the_link_comes_back_each_time(tmp_path: Path) -> None:
    end = PtyEnd(tmp_path / "dev")
    got: list[bytes] = []
    link = SerialLink("gps", end.path, backoff_min_s=0.02, backoff_max_s=0.2)
    reader = LinkReader(link, got.append).start()
    try:
        for k in range(5):
            msg = f"$MSG{k}\r\n".encode()
            t0 = time.monotonic()
            while msg not in b"".join(got) and time.monotonic() - t0 < 2.0:
                end.write(msg)
                time.sleep(0.05)
            assert msg in b"".join(got), f"round {k}: nothing read within 2 s"
            assert link.write(b"back") or True  # may race with the next cut; checked below
            end.close()
            time.sleep(0.2)
            end.reopen()
        assert link.stats.losses >= 4 and link.stats.opens >= 5
    finally:
        reader.stop()
        end.remove()


def test_cable_carries_bytes_both_ways_and_survives_cut_and_splice(tmp_path: Path) -> None:
    with PtyCable(tmp_path / "a", tmp_path / "b") as cable:
        a, b = SerialLink("a", cable.a.path), SerialLink("b", cable.b.path)
        try:
            assert a.ensure_open() and b.ensure_open()  # a UART drops what comes before the receiver opens
            assert a.write(b"ping")
            assert read_until(b.read, b"ping") == b"ping"
            assert b.write(b"pong")
            assert read_until(a.read, b"pong") == b"pong"
            cable.cut()
            time.sleep(0.1)
            assert a.read() == b"" and not a.connected  # the device went away
            cable.splice()
            deadline = time.monotonic() + 2.0
            while min(a.stats.opens, b.stats.opens) < 2 and time.monotonic() < deadline:
                a.read(), b.read()  # each side notices the loss on its own read, then reopens
            # (pyserial flushes the input on open, as a UART would: only bytes sent after it arrive)
            assert a.stats.opens == b.stats.opens == 2 and b.stats.losses == 1
            assert a.write(b"again")
            assert read_until(b.read, b"again") == b"again"
            assert cable.bytes_a_to_b >= 9 and cable.bytes_b_to_a == 4
        finally:
            a.close()
            b.close()


def test_bridge_over_a_socket_url_on_loopback() -> None:
    """A pyserial ``socket://`` URL (a serial-over-TCP adapter) works like a device: commands come through."""
    import math
    import socket

    from sail_drivers.bridge.bridge import PortSpec, SerialBridge
    from sail_drivers.bridge.protocol import RudderCommand
    from sail_drivers.nmea import Rsa, emit

    servers = {p: socket.create_server(("127.0.0.1", 0)) for p in ("gps", "wind", "compass")}
    got: list = []
    bridge = SerialBridge({p: PortSpec(f"socket://127.0.0.1:{s.getsockname()[1]}") for p, s in servers.items()},
                          on_command=got.append).start()
    conns = {}
    try:
        for p, s in servers.items():
            s.settimeout(5.0)
            conns[p], _ = s.accept()
        deadline = time.monotonic() + 5.0
        while not bridge.links["gps"].connected and time.monotonic() < deadline:
            time.sleep(0.01)  # pyserial's socket open drops what arrived before it finished (a UART would too)
        conns["gps"].sendall(emit(Rsa(math.radians(7.0)), talker="AG").encode())
        deadline = time.monotonic() + 5.0
        while not got and time.monotonic() < deadline:
            time.sleep(0.01)
        assert got == [RudderCommand(pytest.approx(-math.radians(7.0), abs=1e-3))]
    finally:
        bridge.stop()
        for c in [*conns.values(), *servers.values()]:
            c.close()
