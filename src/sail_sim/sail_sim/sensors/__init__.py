"""Sensor-emulation cores: GPS, wind vane, IMU/compass and paddle wheel (no rclpy).

Each emulator is seeded (its own numpy Generator), takes the boat's ground truth as a
:class:`~sail_sim.sensors.truth.TruthSample`, and returns the shared domain readings of
:mod:`sail_msgs_py.readings` from ``sample(truth)``, or None when no new reading is due at its rate.
"""

from sail_sim.sensors.errors import SensorConfigError, SensorError
from sail_sim.sensors.gps import GpsConfig, GpsEmulator
from sail_sim.sensors.imu import ImuConfig, ImuEmulator
from sail_sim.sensors.suite import SensorReadings, SensorSuite, SensorSuiteConfig
from sail_sim.sensors.truth import TruthSample
from sail_sim.sensors.water_speed import WaterSpeedConfig, WaterSpeedEmulator
from sail_sim.sensors.wind_vane import WindVaneConfig, WindVaneEmulator

__all__ = [
    "GpsConfig",
    "GpsEmulator",
    "ImuConfig",
    "ImuEmulator",
    "SensorConfigError",
    "SensorError",
    "SensorReadings",
    "SensorSuite",
    "SensorSuiteConfig",
    "TruthSample",
    "WaterSpeedConfig",
    "WaterSpeedEmulator",
    "WindVaneConfig",
    "WindVaneEmulator",
]
