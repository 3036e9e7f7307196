"""The pilot's sensor and actuator ports for the in-process engine.

:class:`ReadingsPort` holds the newest reading of each sensor that the pilot has not read yet:
a ``read_*`` call returns it once, then None until the emulator produces a new one. So a GPS
dropout is seen by the pilot as no fix (not a stale fix counted again by the waypoint rule),
exactly as from a real serial receiver. :class:`CommandLatch` keeps the last rudder and sheet
commands for the physics. No rclpy import.
"""

from __future__ import annotations

from sail_msgs_py.readings import GpsReading, ImuReading, ReadOnce, WaterSpeedReading, WindReading


class ReadingsPort:
    """Implements :class:`sail_pilot.pilot.SensorPort` (read-once) over the emulators' outputs."""

    __slots__ = ("gps", "imu", "water_speed", "wind")

    def __init__(self) -> None:
        self.gps: ReadOnce[GpsReading] = ReadOnce()
        self.wind: ReadOnce[WindReading] = ReadOnce()
        self.imu: ReadOnce[ImuReading] = ReadOnce()
        self.water_speed: ReadOnce[WaterSpeedReading] = ReadOnce()

    def push(self, gps: GpsReading | None, wind: WindReading | None, imu: ImuReading | None,
             water_speed: WaterSpeedReading | None) -> None:
        """Store what the emulators just produced (None leaves the previous unread reading)."""
        if gps is not None:
            self.gps.put(gps)
        if wind is not None:
            self.wind.put(wind)
        if imu is not None:
            self.imu.put(imu)
        if water_speed is not None:
            self.water_speed.put(water_speed)

    def read_gps(self) -> GpsReading | None:
        return self.gps.take()

    def read_wind(self) -> WindReading | None:
        return self.wind.take()

    def read_compass(self) -> ImuReading | None:
        return self.imu.take()

    def read_water_speed(self) -> WaterSpeedReading | None:
        return self.water_speed.take()


class CommandLatch:
    """Implements :class:`sail_pilot.pilot.ActuatorPort`: the last commands, rad."""

    __slots__ = ("reef", "rudder_rad", "sail_set", "sheet_rad")

    def __init__(self, rudder_rad: float = 0.0, sheet_rad: float = 0.0, sail_set: int = 0, reef: float = 1.0) -> None:
        self.rudder_rad = rudder_rad
        self.sheet_rad = sheet_rad
        self.sail_set = sail_set
        self.reef = reef

    def set_rudder(self, rudder_rad: float) -> None:
        """Rudder angle, rad, positive turns to port."""
        self.rudder_rad = float(rudder_rad)

    def set_sheet(self, sheet_rad: float) -> None:
        """Sheet limit, rad, in [0, pi/2]."""
        self.sheet_rad = float(sheet_rad)

    def set_sail_set(self, sail_set: int) -> None:
        """Sail set: 0 main + headsail, 1 main + spinnaker (``/cmd/sail_set``)."""
        self.sail_set = int(sail_set)

    def set_reef(self, reef: float) -> None:
        """Reef: fraction of full hoist, 1 = full sail (``/cmd/reef``)."""
        self.reef = float(reef)
