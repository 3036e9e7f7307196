"""The serial bridge without ROS: three ports, their reader threads, the protocol and the status.

:class:`SerialBridge` is everything ``serial_bridge_node`` does, minus rclpy: the node gives it
readings (:meth:`on_gps`, :meth:`on_wind`, :meth:`on_imu`, :meth:`on_marks`) and receives
commands through the ``on_command`` callback (called from the port reader threads, as soon
as the sentence is complete). :meth:`tick` applies the command timeout and sends readings
held back by a period; :meth:`status` reports per port. A port whose device disappears is
reopened with backoff (:class:`~sail_drivers.bridge.link.SerialLink`); nothing raises.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from sail_drivers.bridge.link import LinkReader, SerialLink
from sail_drivers.bridge.protocol import BridgeConfig, BridgeProtocol, Command, RudderCommand
from sail_msgs_py.readings import GpsReading, ImuReading, WindReading

PORTS = ("gps", "wind", "compass")
LEVEL_OK, LEVEL_WARN, LEVEL_ERROR = 0, 1, 2


@dataclass(frozen=True)
class PortSpec:
    """One serial port: a device path, a pty or a pyserial URL, and its baud rate."""

    port: str
    baud: int = 4800


@dataclass(frozen=True)
class PortStatus:
    """One entry of ``/pilot/status`` (a ``diagnostic_msgs/DiagnosticStatus`` without rclpy)."""

    name: str
    level: int
    message: str
    values: dict[str, str] = field(default_factory=dict)


class SerialBridge:
    """See the module docstring. ``clock`` is wall-clock seconds (monotonic) for timeouts and periods."""

    def __init__(
        self,
        ports: dict[str, PortSpec],
        config: BridgeConfig | None = None,
        *,
        on_command: Callable[[Command], None],
        log: Callable[[str], None] | None = None,
        clock: Callable[[], float] = time.monotonic,
        read_timeout_s: float = 0.05,
        backoff_max_s: float = 0.5,
    ) -> None:
        missing = [p for p in PORTS if p not in ports]
        if missing:
            raise ValueError(f"SerialBridge: ports {missing} are missing; it needs {PORTS}")
        self.protocol = BridgeProtocol(config)
        self.clock = clock
        self.on_command = on_command
        self.log = log or (lambda _m: None)
        self._lock = threading.Lock()
        self.links = {
            name: SerialLink(name, spec.port, spec.baud, read_timeout_s=read_timeout_s,
                             backoff_max_s=backoff_max_s, clock=clock, on_event=self.log)
            for name, spec in ports.items()
        }
        self.handler_errors = 0
        self._bad_reported: dict[str, int] = {}
        self._readers = [
            LinkReader(self.links[name], self._handler(name), self._on_handler_error) for name in PORTS
        ]
        self.started_s = clock()

    def start(self) -> SerialBridge:
        for r in self._readers:
            r.start()
        return self

    def stop(self) -> None:
        for r in self._readers:
            r.stop()

    # -- bytes from the MCU --------------------------------------------------------------------

    def _handler(self, port: str) -> Callable[[bytes], None]:
        if port == "compass":
            def on_compass(data: bytes) -> None:
                with self._lock:
                    reply = self.protocol.compass_in(data)
                if reply:
                    self.links["compass"].write(reply)
            return on_compass

        def on_nmea(data: bytes) -> None:
            with self._lock:
                commands = self.protocol.nmea_in(port, data, self.clock())
            for c in commands:
                self.on_command(c)
        return on_nmea

    def _on_handler_error(self, err: BaseException) -> None:
        self.handler_errors += 1
        self.log(f"bridge handler error (ignored): {type(err).__name__}: {err}")

    # -- readings to the MCU -------------------------------------------------------------------

    def on_gps(self, reading: GpsReading) -> None:
        with self._lock:
            data = self.protocol.gps_bytes(reading, self.clock())
        if data:
            self.links["gps"].write(data)

    def on_wind(self, reading: WindReading) -> None:
        with self._lock:
            data = self.protocol.wind_bytes(reading, self.clock())
        if data:
            self.links["wind"].write(data)

    def on_imu(self, reading: ImuReading) -> None:
        with self._lock:
            self.protocol.set_attitude(reading)

    def on_marks(self, marks_latlon: Sequence[tuple[float, float]]) -> None:
        """The mission marks (WGS-84 degrees) as WPL on the GPS port."""
        with self._lock:
            data = self.protocol.wpl_bytes(marks_latlon)
        if data:
            self.links["gps"].write(data)

    def tick(self) -> RudderCommand | None:
        """Send readings held back by a period; return the neutral rudder while commands have timed out."""
        now = self.clock()
        with self._lock:
            gps = self.protocol.flush_gps(now)
            wind = self.protocol.flush_wind(now)
            neutral = self.protocol.check_timeout(now)
        if gps:
            self.links["gps"].write(gps)
        if wind:
            self.links["wind"].write(wind)
        return neutral

    # -- status --------------------------------------------------------------------------------

    def bad_input_report(self) -> str | None:
        """A one-line summary of the bad input since the last call (None when there was none).

        The node logs it at a bounded rate: malformed input is counted, logged and dropped.
        """
        with self._lock:
            parts = []
            for p in PORTS:
                bad = self.protocol.port_counts(p)["bad"]
                new = bad - self._bad_reported.get(p, 0)
                if new > 0:
                    self._bad_reported[p] = bad
                    last = ""
                    if p != "compass" and self.protocol.streams[p].recent_errors:
                        last = f" (last: {self.protocol.streams[p].recent_errors[-1]})"
                    elif p == "compass" and self.protocol.compass_errors:
                        last = f" (last: {self.protocol.compass_errors[-1]})"
                    parts.append(f"{p} port: {new} bad{last}")
        return "; ".join(parts) if parts else None


    def status(self, prefix: str = "serial_bridge") -> list[PortStatus]:
        """One entry per port (good/bad/skipped sentences, link state) and one for the commands."""
        now = self.clock()
        out: list[PortStatus] = []
        with self._lock:
            counts = {p: self.protocol.port_counts(p) for p in PORTS}
            age = self.protocol.command_age_s(now)
            timed_out = self.protocol.timed_out
            rudder, sheet = self.protocol.rudder_rad, self.protocol.sheet_rad
        for p in PORTS:
            link = self.links[p].snapshot()
            values = {k: str(v) for k, v in {**counts[p], **link}.items()}
            if not link["connected"]:
                level, msg = LEVEL_ERROR, f"disconnected ({link['last_error'] or 'not opened yet'})"
            elif counts[p]["bad"]:
                level, msg = LEVEL_WARN, f"{counts[p]['good']} good, {counts[p]['bad']} bad"
            else:
                level, msg = LEVEL_OK, f"{counts[p]['good']} good"
            out.append(PortStatus(f"{prefix}: {p}_port", level, msg, values))
        cmd_values = {
            "last_command_age_s": "none" if age is None else f"{age:.3f}",
            "timed_out": str(timed_out),
            "rudder_rad": "none" if rudder is None else f"{rudder:.4f}",
            "sheet_rad": "none" if sheet is None else f"{sheet:.4f}",
            "command_timeout_s": f"{self.protocol.config.command_timeout_s:g}",
            "handler_errors": str(self.handler_errors),
            **{f"sent_{k}": str(v) for k, v in sorted(self.protocol.sent.items())},
        }
        if timed_out:
            msg = "no rudder command yet: rudder held at neutral" if age is None else \
                f"last rudder command {age:.1f} s ago: rudder held at neutral"
            out.append(PortStatus(f"{prefix}: commands", LEVEL_WARN, msg, cmd_values))
        else:
            out.append(PortStatus(f"{prefix}: commands", LEVEL_OK, f"last rudder command {age:.2f} s ago",
                                  cmd_values))
        return out
