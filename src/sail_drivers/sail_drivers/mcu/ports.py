"""The virtual MCU's pilot ports over its three serial lines (DESIGN section 5, the MCU side).

:class:`SerialSensors` implements :class:`sail_pilot.pilot.SensorPort`:

- GPS UART: ``RMC`` (with the HDOP of the latest ``GGA``) becomes the newest unread fix, stamped
  on the MCU clock when its last byte arrived; ``WPL`` sentences are collected as mission marks;
- wind UART: ``MWV ... R`` becomes the newest unread apparent wind;
- compass link: :meth:`SerialSensors.read_compass` sends ``0x50`` and waits (wall clock, at most
  ``compass_timeout_s``) for the 6-byte answer, as an MCU polls an I2C/UART compass.

Each reading is returned once (the read-once ``SensorPort`` contract, with
:class:`sail_msgs_py.readings.ReadOnce` slots as in every host; each compass poll is a new reading). The GPS and
wind lines are read by :class:`~sail_drivers.bridge.link.LinkReader` threads; the compass link is
request/response on the pilot's own thread.

:class:`SerialActuators` implements :class:`sail_pilot.pilot.ActuatorPort`: ``set_rudder`` writes
``$AGRSA`` (positive to starboard: negated) and ``set_sheet`` ``$AGXDR,A,<deg>,D,SAIL`` on the GPS
UART; ``set_desired_heading`` sends the pilot's intent as ``$AGHSC,<deg>,T,,M``. ``set_sail_set`` keeps the
sail stage's set (:attr:`SerialActuators.sail_set`) and ``set_reef`` its reef (:attr:`SerialActuators.reef`),
and count their changes: the HIL wire carries two commands (rudder and sheet), so a simulated boat behind the
bridge sails on its upwind set at full hoist. No rclpy import.
"""

from __future__ import annotations

import math
import threading
import time
from collections import Counter
from collections.abc import Callable

from sail_drivers.bridge.link import SerialLink
from sail_drivers.errors import ConversionError, Hmc6343Error, NmeaError
from sail_drivers.hmc6343 import RESPONSE_LEN, Hmc6343Command, decode_heading, imu_reading_from_hmc6343
from sail_drivers.nmea import Gga, Mwv, NmeaStream, Rmc, Wpl, emit
from sail_drivers.nmea import convert as cv
from sail_msgs_py.readings import GpsReading, ImuReading, ReadOnce, WindReading


class SerialSensors:
    """See the module docstring. ``now_s`` is the MCU clock."""

    def __init__(self, gps: SerialLink, wind: SerialLink, compass: SerialLink, now_s: Callable[[], float], *,
                 compass_timeout_s: float = 0.05, variation_rad: float = 0.0) -> None:
        self.links = {"gps": gps, "wind": wind, "compass": compass}
        self.now_s = now_s
        self.compass_timeout_s = compass_timeout_s
        self.variation_rad = variation_rad
        self.streams = {"gps": NmeaStream(), "wind": NmeaStream()}
        self.unusable: Counter[str] = Counter()
        self.compass_stats: Counter[str] = Counter()
        self.waypoints: list[Wpl] = []
        self.waypoints_wall_s = 0.0
        self._lock = threading.Lock()
        self._gps: ReadOnce[GpsReading] = ReadOnce()
        self._wind: ReadOnce[WindReading] = ReadOnce()
        self._sigma_m = 2.5
        self.last_compass_s: float | None = None

    # -- reader threads ------------------------------------------------------------------------
    def on_gps_bytes(self, data: bytes) -> None:
        now = self.now_s()
        with self._lock:
            for s in self.streams["gps"].feed(data):
                try:
                    if isinstance(s, Gga):
                        sigma = cv.sigma_from_gga(s)
                        if sigma is not None:
                            self._sigma_m = sigma
                    elif isinstance(s, Rmc):
                        self._gps.put(cv.gps_reading_from_rmc(s, now, sigma_m=self._sigma_m))
                    elif isinstance(s, Wpl):
                        self.waypoints = [*self.waypoints, s] if time.monotonic() - self.waypoints_wall_s < 1.0 \
                            else [s]
                        self.waypoints_wall_s = time.monotonic()
                except ConversionError:
                    self.unusable[s.TYPE] += 1

    def on_wind_bytes(self, data: bytes) -> None:
        now = self.now_s()
        with self._lock:
            for s in self.streams["wind"].feed(data):
                if isinstance(s, Mwv):
                    try:
                        self._wind.put(cv.wind_reading_from_mwv(s, now))
                    except ConversionError:
                        self.unusable["MWV"] += 1

    # -- SensorPort ----------------------------------------------------------------------------
    def read_gps(self) -> GpsReading | None:
        return self._gps.take()

    def read_wind(self) -> WindReading | None:
        return self._wind.take()

    def read_compass(self) -> ImuReading | None:
        """Poll the compass with 0x50 and decode its answer (None on no answer or a bad one)."""
        link = self.links["compass"]
        link.read_available()  # drop stale bytes (a late answer to an earlier poll)
        if not link.write(bytes([Hmc6343Command.POST_HEADING])):
            self.compass_stats["not_connected"] += 1
            return None
        self.compass_stats["requests"] += 1
        answer = b""
        deadline = time.monotonic() + self.compass_timeout_s
        while len(answer) < RESPONSE_LEN and time.monotonic() < deadline:
            answer += link.read()  # waits at most the link's read timeout for the first byte
        if len(answer) != RESPONSE_LEN:
            self.compass_stats["timeouts" if not answer else "bad_length"] += 1
            return None
        try:
            att = decode_heading(answer)
        except Hmc6343Error:
            self.compass_stats["bad_answers"] += 1
            return None
        self.compass_stats["answers"] += 1
        now = self.now_s()
        self.last_compass_s = now
        return imu_reading_from_hmc6343(att, now, variation_rad=self.variation_rad)

    def take_waypoints(self, quiet_s: float = 0.5) -> list[Wpl] | None:
        """The WPL list once no WPL came for ``quiet_s`` (wall); None while none is pending."""
        with self._lock:
            if not self.waypoints or time.monotonic() - self.waypoints_wall_s < quiet_s:
                return None
            out, self.waypoints = self.waypoints, []
        return out

    def stats(self) -> dict[str, int]:
        with self._lock:
            g, w = self.streams["gps"].stats(), self.streams["wind"].stats()
        return {"gps_good": g["good"], "gps_bad": g["bad"], "wind_good": w["good"], "wind_bad": w["bad"],
                **{f"compass_{k}": v for k, v in sorted(self.compass_stats.items())},
                **{f"unusable_{k}": v for k, v in sorted(self.unusable.items())}}


class SerialActuators:
    """RSA, XDR SAIL and HSC on the GPS UART (see the module docstring)."""

    def __init__(self, gps: SerialLink, talker: str = "AG") -> None:
        self.link = gps
        self.talker = talker
        self.rudder_rad = 0.0
        self.sheet_rad = 0.0
        self.desired_yaw_rad: float | None = None
        self.sail_set = 0
        self.reef = 1.0
        self.written: Counter[str] = Counter()

    def set_rudder(self, rudder_rad: float) -> None:
        """Rudder, rad, positive to port (sent as RSA, positive to starboard)."""
        if not math.isfinite(rudder_rad):
            self.written["rejected"] += 1
            return
        self.rudder_rad = float(rudder_rad)
        self._send(emit(cv.rsa_from_rudder_cmd(self.rudder_rad, talker=self.talker)), "RSA")

    def set_sheet(self, sheet_rad: float) -> None:
        """Sheet limit, rad, in [0, pi/2] (clipped), sent as XDR SAIL."""
        if not math.isfinite(sheet_rad):
            self.written["rejected"] += 1
            return
        self.sheet_rad = min(max(float(sheet_rad), 0.0), cv.SHEET_MAX_RAD)
        self._send(emit(cv.xdr_from_sail_cmd(self.sheet_rad, talker=self.talker)), "XDR")

    def set_sail_set(self, sail_set: int) -> None:
        """The sail stage's set (0 upwind, 1 spinnaker): kept, not sent (no sail-set sentence on the wire)."""
        if int(sail_set) != self.sail_set:
            self.sail_set = int(sail_set)
            self.written["sail_set_kept"] += 1

    def set_reef(self, reef: float) -> None:
        """The sail stage's reef (fraction of full hoist): kept, not sent (no reef sentence on the wire)."""
        if math.isfinite(reef) and float(reef) != self.reef:
            self.reef = float(reef)
            self.written["reef_kept"] += 1

    def set_desired_heading(self, yaw_enu_rad: float) -> None:
        """The heading the pilot steers for (ENU yaw, rad), sent as ``$--HSC,<deg>,T,,M`` when it changed
        by at least the wire's resolution (0.1 deg)."""
        if not math.isfinite(yaw_enu_rad):
            self.written["rejected"] += 1
            return
        last = self.desired_yaw_rad
        if last is not None and abs(math.remainder(yaw_enu_rad - last, 2 * math.pi)) < math.radians(0.05):
            return
        self.desired_yaw_rad = float(yaw_enu_rad)
        self._send(emit(cv.hsc_from_desired_yaw(self.desired_yaw_rad, talker=self.talker)), "HSC")

    def _send(self, text: str, kind: str) -> None:
        try:
            ok = self.link.write(text.encode("ascii"))
        except (NmeaError, ConversionError):
            ok = False
        self.written[kind if ok else f"{kind}_dropped"] += 1
