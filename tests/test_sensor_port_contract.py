"""The read-once SensorPort contract, in the three hosts: one message stream, the same reads.

The in-process engine's ``ReadingsPort`` is fed readings, the ROS nodes' ``SensorInbox`` the contract
messages built from them (``sail_msgs_py.msgconv``, as the emulator nodes publish them; its
subscription callbacks are called with real message objects), and the virtual MCU's ``SerialSensors``
the NMEA sentences the serial bridge would send (``$GPRMC``, ``$WIMWV``; its MCU clock reads the
stream's time). Every host must return each reading once, the newest unread one, and None when
there is none: the reads are compared by stamp. The MCU's compass is request/response (each poll is
a new reading), so the compass is compared between the other two hosts.
"""

from __future__ import annotations

import datetime as dt
import math
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from sail_bringup.engine.ports import ReadingsPort
from sail_drivers.bridge.link import SerialLink
from sail_drivers.mcu.ports import SerialSensors
from sail_drivers.nmea import convert as cv
from sail_drivers.nmea import emit
from sail_msgs_py import msgconv, wire
from sail_msgs_py.readings import GpsReading, ImuReading, WindReading
from sail_pilot.nodes.host import SensorInbox

KINDS = ("gps", "wind", "compass")
ops = st.lists(st.tuples(st.sampled_from(("put", "read")), st.sampled_from(KINDS)), max_size=60)


def _reading(kind: str, t_s: float) -> Any:
    if kind == "gps":
        return GpsReading(t_s, 38.7 + 1e-5 * t_s, -9.1, 1.2, 0.3, valid=True)
    if kind == "wind":
        return WindReading.from_velocity_flu(t_s, -4.0, 1.0)
    return ImuReading(t_s, 0.4, gyro_flu_radps=(0.0, 0.0, 0.01))


class _Mcu:
    """The virtual MCU's serial sensors, fed NMEA bytes; its clock is the stream's time."""

    def __init__(self) -> None:
        self.t_s = 0.0
        links = [SerialLink(n, "loop://") for n in ("gps", "wind", "compass")]
        self.sensors = SerialSensors(*links, now_s=lambda: self.t_s)

    def put(self, kind: str, r: Any) -> None:
        self.t_s = r.stamp_s
        if kind == "gps":
            utc = dt.datetime(2026, 1, 1, tzinfo=dt.UTC) + dt.timedelta(seconds=r.stamp_s)
            self.sensors.on_gps_bytes(emit(cv.rmc_from_gps_reading(r, utc)).encode())
        elif kind == "wind":
            self.sensors.on_wind_bytes(emit(cv.mwv_from_wind_reading(r)).encode())

    def read(self, kind: str) -> Any:
        return self.sensors.read_gps() if kind == "gps" else self.sensors.read_wind()


def _feed_inbox(inbox: SensorInbox, kind: str, r: Any) -> None:
    if kind == "gps":
        inbox.on_vel(msgconv.gps_vel_msg(r))
        inbox.on_fix(msgconv.gps_fix_msg(r))
    elif kind == "wind":
        inbox.on_wind(msgconv.wind_msg(r))
    else:
        inbox.on_imu_cdr(wire.imu_cdr(r))  # as the graph's raw subscription delivers it


def _read(port: Any, kind: str) -> Any:
    return {"gps": port.read_gps, "wind": port.read_wind, "compass": port.read_compass}[kind]()


def _stamp(r: Any) -> float | None:
    return None if r is None else round(r.stamp_s, 6)


@settings(max_examples=60, deadline=None)
@given(ops)
def test_the_three_hosts_read_the_same_stream_the_same_way(stream: list[tuple[str, str]]) -> None:
    port, inbox, mcu = ReadingsPort(), SensorInbox(), _Mcu()
    expected: dict[str, float | None] = dict.fromkeys(KINDS)
    for i, (op, kind) in enumerate(stream):
        t = 0.5 * (i + 1)
        if op == "put":
            r = _reading(kind, t)
            port.push(r if kind == "gps" else None, r if kind == "wind" else None, r if kind == "compass" else None,
                      None)
            _feed_inbox(inbox, kind, r)
            mcu.put(kind, r)
            expected[kind] = t
            continue
        reads = {"in-process": _stamp(_read(port, kind)), "graph inbox": _stamp(_read(inbox, kind))}
        if kind != "compass":
            reads["virtual MCU"] = _stamp(mcu.read(kind))
        assert set(reads.values()) == {expected[kind]}, (kind, reads)
        expected[kind] = None  # read once


def test_a_reading_is_read_once_not_again() -> None:
    inbox = SensorInbox()
    fix = _reading("gps", 1.0)
    _feed_inbox(inbox, "gps", fix)
    first = inbox.read_gps()
    assert first is not None and math.isclose(first.lat_deg, fix.lat_deg)
    assert inbox.read_gps() is None  # a GPS dropout is no fix, not the last fix again
