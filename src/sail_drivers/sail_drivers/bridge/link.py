"""A serial port that survives its device: open by path or pyserial URL, reconnect with backoff.

:class:`SerialLink` wraps one pyserial port (``/dev/ttyUSB0``, a pty such as
``/dev/pts/7`` or a symlink to one, ``loop://``, ``socket://host:port``, ...). When
the device disappears (a USB adapter pulled out, the other end of a pty closed),
reads and writes stop raising: the link closes the port, counts the loss and
tries to open the same name again after a backoff that doubles from
``backoff_min_s`` up to ``backoff_max_s``. :class:`LinkReader` runs a link in a
thread: blocking reads (``read_timeout_s``) handed to a callback as they arrive.

No rclpy import; unit-tested on real ptys (``os.openpty``) and pyserial URLs.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import serial

from sail_drivers.errors import SailDriversError

BAUD_RATES = (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600)
"""Baud rates a link accepts (4800 is NMEA 0183's standard, 38400 NMEA-HS)."""
KNOWN_SCHEMES = ("loop", "socket", "rfc2217", "spy", "alt", "hwgrep", "cp2110")
"""pyserial URL schemes (``scheme://...``); anything else with ``://`` is refused at start-up."""


OPEN_LOG_PERIOD_S = 30.0
"""A port that keeps failing to open is logged at most this often."""


class LinkConfigError(SailDriversError, ValueError):
    """A port name or baud rate that can never work (empty name, unknown URL scheme, odd baud rate)."""


def check_port_name(what: str, name: str) -> None:
    """Raise :class:`LinkConfigError` for an empty name or an unknown ``scheme://`` URL."""
    if not name.strip():
        raise LinkConfigError(f"{what} = {name!r}: must be a device path, a pty or a pyserial URL")
    if "://" in name:
        scheme = name.split("://", 1)[0]
        if scheme not in KNOWN_SCHEMES:
            raise LinkConfigError(
                f"{what} = {name!r}: unknown pyserial URL scheme {scheme!r}; allowed: "
                + ", ".join(f"{s}://" for s in KNOWN_SCHEMES) + " or a device path"
            )


def check_baud(what: str, baud: int) -> None:
    if baud not in BAUD_RATES:
        raise LinkConfigError(f"{what} = {baud!r}: not a standard baud rate; allowed: {BAUD_RATES}")


@dataclass
class LinkStats:
    """Counters of one link, for the status report."""

    opens: int = 0
    """Successful opens (the first one included): ``opens - 1`` reconnections."""
    failed_opens: int = 0
    losses: int = 0
    """Times an open port failed on read or write and was closed."""
    bytes_in: int = 0
    bytes_out: int = 0
    writes_dropped: int = 0
    """Writes attempted while disconnected (the data is dropped, as on a wire)."""
    last_error: str = ""


class SerialLink:
    """One serial port by name, reopened with exponential backoff when it fails (see the module docstring).

    Thread safety: one reader thread and any number of writers (writes are serialised by a lock).
    """

    def __init__(
        self,
        name: str,
        port: str,
        baud: int = 4800,
        *,
        read_timeout_s: float = 0.05,
        backoff_min_s: float = 0.05,
        backoff_max_s: float = 0.5,
        clock: Callable[[], float] = time.monotonic,
        on_event: Callable[[str], None] | None = None,
    ) -> None:
        check_port_name(f"{name} port", port)
        check_baud(f"{name} baud", baud)
        self.name = name
        self.port = port
        self.baud = baud
        self.read_timeout_s = read_timeout_s
        self.backoff_min_s = backoff_min_s
        self.backoff_max_s = backoff_max_s
        self.clock = clock
        self.on_event = on_event or (lambda _msg: None)
        self.stats = LinkStats()
        self._ser: serial.SerialBase | None = None
        self._backoff_s = backoff_min_s
        self._next_try_s = -float("inf")
        self._last_open_log_s = -float("inf")
        self._write_lock = threading.Lock()
        self._open_lock = threading.Lock()

    @property
    def connected(self) -> bool:
        return self._ser is not None

    def ensure_open(self) -> bool:
        """Open the port if it is closed and its backoff has passed; return whether it is open."""
        if self._ser is not None:
            return True
        with self._open_lock:
            if self._ser is not None:
                return True
            now = self.clock()
            if now < self._next_try_s:
                return False
            try:
                ser = serial.serial_for_url(self.port, baudrate=self.baud, timeout=self.read_timeout_s,
                                            write_timeout=1.0, exclusive=None, do_not_open=True)
                ser.open()
            except (serial.SerialException, OSError, ValueError) as err:
                self.stats.failed_opens += 1
                self.stats.last_error = f"open: {err}"
                if now - self._last_open_log_s >= OPEN_LOG_PERIOD_S:
                    self._last_open_log_s = now
                    self.on_event(f"{self.name} port {self.port}: cannot open ({err}); retrying "
                                  f"every {self.backoff_max_s:g} s at most (logged every {OPEN_LOG_PERIOD_S:g} s)")
                self._next_try_s = now + self._backoff_s
                self._backoff_s = min(2.0 * self._backoff_s, self.backoff_max_s)
                return False
            self._ser = ser
            self._backoff_s = self.backoff_min_s
            self.stats.opens += 1
            if self.stats.opens > 1:
                self.on_event(f"{self.name} port {self.port}: reconnected (open #{self.stats.opens})")
            return True

    def _lost(self, what: str, err: BaseException) -> None:
        ser, self._ser = self._ser, None
        if ser is None:
            return
        with contextlib.suppress(Exception):
            ser.close()
        self.stats.losses += 1
        self.stats.last_error = f"{what}: {err}"
        self._next_try_s = self.clock() + self.backoff_min_s
        self.on_event(f"{self.name} port {self.port}: lost ({what}: {err}); reconnecting")

    def read(self) -> bytes:
        """Whatever arrived (waits up to ``read_timeout_s`` for the first byte); b'' when closed or idle.

        Never raises on a device error: the port is closed and will be reopened.
        """
        if not self.ensure_open():
            time.sleep(min(self.read_timeout_s, max(0.0, self._next_try_s - self.clock())))
            return b""
        ser = self._ser
        assert ser is not None
        try:
            data = ser.read(1)
            if data:
                waiting = ser.in_waiting
                if waiting:
                    data += ser.read(waiting)
        except (serial.SerialException, OSError, TypeError, AttributeError) as err:
            # TypeError/AttributeError: pyserial on a port closed by another thread
            self._lost("read", err)
            return b""
        self.stats.bytes_in += len(data)
        return data

    def read_available(self) -> bytes:
        """What is waiting now, without blocking (b'' when closed or idle; never raises)."""
        if not self.ensure_open():
            return b""
        ser = self._ser
        assert ser is not None
        try:
            waiting = ser.in_waiting
            data = ser.read(waiting) if waiting else b""
        except (serial.SerialException, OSError, TypeError, AttributeError) as err:
            self._lost("read", err)
            return b""
        self.stats.bytes_in += len(data)
        return data

    def write(self, data: bytes) -> bool:
        """Send ``data``; False (and the data dropped) when the port is closed or fails."""
        with self._write_lock:
            if not self.ensure_open():
                self.stats.writes_dropped += 1
                return False
            ser = self._ser
            assert ser is not None
            try:
                ser.write(data)
            except (serial.SerialException, OSError, TypeError, AttributeError) as err:
                self._lost("write", err)
                self.stats.writes_dropped += 1
                return False
        self.stats.bytes_out += len(data)
        return True

    def close(self) -> None:
        ser, self._ser = self._ser, None
        if ser is not None:
            with contextlib.suppress(Exception):
                ser.close()

    def snapshot(self) -> dict[str, int | str | bool]:
        """Counters and state for a status report."""
        s = self.stats
        return {"port": self.port, "baud": self.baud, "connected": self.connected,
                "reconnects": max(0, s.opens - 1), "losses": s.losses, "failed_opens": s.failed_opens,
                "bytes_in": s.bytes_in, "bytes_out": s.bytes_out, "writes_dropped": s.writes_dropped,
                "last_error": s.last_error}


class LinkReader:
    """A daemon thread that reads a :class:`SerialLink` and hands each chunk to ``on_data(bytes)``.

    ``on_data`` must not raise (an exception is reported through ``on_error`` and the thread goes on).
    """

    def __init__(self, link: SerialLink, on_data: Callable[[bytes], None],
                 on_error: Callable[[BaseException], None] | None = None) -> None:
        self.link = link
        self.on_data = on_data
        self.on_error = on_error or (lambda _e: None)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f"link-{link.name}", daemon=True)

    def start(self) -> LinkReader:
        self._thread.start()
        return self

    def _run(self) -> None:
        while not self._stop.is_set():
            data = self.link.read()
            if not data:
                continue
            try:
                self.on_data(data)
            except Exception as err:
                self.on_error(err)

    def stop(self, timeout_s: float = 2.0) -> None:
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout_s)
        self.link.close()
