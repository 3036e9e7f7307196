"""A real boat's NMEA 0183 instruments -> readings: the logic of ``nmea_driver_node``, without rclpy.

:class:`NmeaDriver` takes bytes (a serial port) or lines (a capture) from any talker and
returns what to publish, in order:

========================  ==========================================================================
sentence                  output
========================  ==========================================================================
GGA                       :class:`FixOut` (quality > 0 = valid; HDOP x UERE = 1-sigma; altitude)
RMC                       :class:`VelOut` (speed and course over ground); also a :class:`FixOut` when
                          no GGA came within ``gga_window_s`` (a receiver that sends RMC only)
MWV R                     :class:`WindOut` (apparent wind; MWV T is true wind: counted, not published)
HDT / HDG / HDM           :class:`ImuOut` (heading; roll/pitch from the latest XDR HEEL/TRIM, with
                          flags saying which are measured, for REP-145 marking)
XDR HEEL/ROLL, TRIM/PTCH  remembered for the next heading (an XDR alone publishes nothing)
VHW                       :class:`WaterOut` (speed through the water)
========================  ==========================================================================

HDG without a variation and HDM use the last RMC variation, else ``default_variation_rad``.
Sentences that decode but cannot give a reading (an invalid MWV, an RMC without position)
are counted in :attr:`NmeaDriver.unusable` by type; every other outcome is counted by the
:class:`~sail_drivers.nmea.NmeaStream`.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass

from sail_drivers.errors import ConversionError
from sail_drivers.nmea import Gga, Hdg, Hdm, Hdt, Mwv, NmeaStream, Rmc, Sentence, Vhw, Xdr
from sail_drivers.nmea import convert as cv
from sail_drivers.nmea.framing import RECEIVER_MAX_LEN
from sail_msgs_py.readings import GpsReading, ImuReading, WaterSpeedReading, WindReading


@dataclass(frozen=True, slots=True)
class FixOut:
    reading: GpsReading
    altitude_m: float = 0.0


@dataclass(frozen=True, slots=True)
class VelOut:
    reading: GpsReading


@dataclass(frozen=True, slots=True)
class WindOut:
    reading: WindReading


@dataclass(frozen=True, slots=True)
class ImuOut:
    reading: ImuReading
    roll_known: bool
    pitch_known: bool


@dataclass(frozen=True, slots=True)
class WaterOut:
    reading: WaterSpeedReading


Output = FixOut | VelOut | WindOut | ImuOut | WaterOut


@dataclass(frozen=True, slots=True)
class DriverConfig:
    """Tunables of the driver (SI units)."""

    default_variation_rad: float = 0.0
    """East-positive variation for HDM and HDG without one, until an RMC gives it."""
    use_rmc_variation: bool = True
    gps_sigma_m: float = 2.5
    """1-sigma horizontal error when no GGA HDOP is known."""
    heading_sigma_rad: float = math.radians(2.0)
    gga_window_s: float = 2.0
    """RMC also gives the fix when no GGA came within this long."""
    attitude_max_age_s: float = 5.0
    """XDR roll/pitch older than this is no longer attached to a heading."""
    max_len: int = RECEIVER_MAX_LEN
    """Longest sentence accepted (82 per NMEA 0183; real receivers exceed it)."""


class NmeaDriver:
    """See the module docstring. ``now_s`` is the stamp given to each reading (receive or capture time)."""

    def __init__(self, config: DriverConfig | None = None) -> None:
        self.config = config or DriverConfig()
        self.stream = NmeaStream(max_len=self.config.max_len)
        self.unusable: Counter[str] = Counter()
        self.published: Counter[str] = Counter()
        self.variation_rad: float | None = None
        self._attitude = cv.Attitude()
        self._attitude_s = -math.inf
        self._last_gga_s = -math.inf
        self._sigma_m = self.config.gps_sigma_m

    def feed(self, data: bytes, now_s: float) -> list[Output]:
        """Bytes from the instruments -> readings to publish."""
        out: list[Output] = []
        for s in self.stream.feed(data):
            out += self.sentence(s, now_s)
        return out

    def sentence(self, s: Sentence, now_s: float) -> list[Output]:
        """One decoded sentence -> its readings (see the table in the module docstring)."""
        handler = _HANDLERS.get(type(s))
        if handler is None:
            return []  # RSA, WPL: decoded, nothing to publish
        try:
            out = handler(self, s, now_s)
        except ConversionError:
            self.unusable[s.TYPE] += 1
            return []
        for o in out:
            self.published[type(o).__name__] += 1
        return out

    # -- handlers ------------------------------------------------------------------------------
    def _gga(self, s: Gga, now_s: float) -> list[Output]:
        if s.lat_deg is None or s.lon_deg is None:
            raise ConversionError("GGA without position")
        sigma = cv.sigma_from_gga(s)
        if sigma is not None:
            self._sigma_m = sigma
        self._last_gga_s = now_s
        r = GpsReading(now_s, s.lat_deg, s.lon_deg, 0.0, 0.0, valid=s.quality > 0,
                       horizontal_sigma_m=sigma if sigma is not None else self._sigma_m)
        alt = (s.altitude_m or 0.0) + (s.geoid_sep_m or 0.0)  # NavSatFix altitude is above the ellipsoid
        return [FixOut(r, alt)]

    def _rmc(self, s: Rmc, now_s: float) -> list[Output]:
        if s.mag_variation_rad is not None and self.config.use_rmc_variation:
            self.variation_rad = s.mag_variation_rad
        r = cv.gps_reading_from_rmc(s, now_s, sigma_m=self._sigma_m)
        out: list[Output] = [VelOut(r)]
        if now_s - self._last_gga_s > self.config.gga_window_s:
            out.append(FixOut(r))
        return out

    def _mwv(self, s: Mwv, now_s: float) -> list[Output]:
        if s.reference != "R":
            self.unusable["MWV_T"] += 1
            return []
        return [WindOut(cv.wind_reading_from_mwv(s, now_s))]

    def _heading(self, s: Hdg | Hdt | Hdm, now_s: float) -> list[Output]:
        var = self.variation_rad if self.variation_rad is not None else self.config.default_variation_rad
        att = self._attitude if now_s - self._attitude_s <= self.config.attitude_max_age_s else cv.Attitude()
        r = cv.imu_reading_from_heading(s, now_s, attitude=att, default_variation_rad=var,
                                        yaw_sigma_rad=self.config.heading_sigma_rad)
        return [ImuOut(r, att.roll_rad is not None, att.pitch_rad is not None)]

    def _xdr(self, s: Xdr, now_s: float) -> list[Output]:
        att = cv.attitude_from_xdr(s)
        if att.roll_rad is not None or att.pitch_rad is not None:
            self._attitude = self._attitude.merged(att)
            self._attitude_s = now_s
        return []

    def _vhw(self, s: Vhw, now_s: float) -> list[Output]:
        return [WaterOut(cv.water_speed_from_vhw(s, now_s))]

    def stats(self) -> dict[str, int]:
        """Stream counters plus unusable and published counts, for the log."""
        return {**self.stream.stats(), **{f"unusable_{k}": v for k, v in sorted(self.unusable.items())},
                **{f"out_{k}": v for k, v in sorted(self.published.items())}}


_HANDLERS = {Gga: NmeaDriver._gga, Rmc: NmeaDriver._rmc, Mwv: NmeaDriver._mwv, Hdg: NmeaDriver._heading,
             Hdt: NmeaDriver._heading, Hdm: NmeaDriver._heading, Xdr: NmeaDriver._xdr, Vhw: NmeaDriver._vhw}
