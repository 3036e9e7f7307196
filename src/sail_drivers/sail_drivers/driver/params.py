"""ROS parameters of ``nmea_driver_node`` and the core config they make. No rclpy import."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from sail_drivers.bridge.link import BAUD_RATES
from sail_drivers.driver.core import DriverConfig
from sail_drivers.nmea.framing import MAX_SENTENCE_LEN, RECEIVER_MAX_LEN
from sail_msgs_py.params import ParamSpec

SPECS: list[ParamSpec] = [
    ParamSpec("port", "/dev/ttyUSB0", "instrument port: device path, pty or pyserial URL (unused when replaying)"),
    ParamSpec("baud", 4800, f"baud rate (one of {', '.join(map(str, BAUD_RATES))})", "baud",
              min(BAUD_RATES), max(BAUD_RATES)),
    ParamSpec("replay_file", "", "replay this capture file instead of reading the port (empty: read the port)"),
    ParamSpec("replay_rate", 1.0, "replay speed as a multiple of the capture's own timing (0 = as fast as "
              "possible)", "", 0.0, 1000.0),
    ParamSpec("replay_lines_per_s", 0.0, "replay at this fixed line rate instead (0 = the capture's timing)",
              "lines/s", 0.0, 100000.0),
    ParamSpec("replay_loop", False, "start the capture again at its end"),
    ParamSpec("replay_exit_at_end", False, "shut the node down when a replay (without replay_loop) ends"),
    ParamSpec("replay_delay_s", 2.0, "wait this long (wall) before the replay starts, so that subscribers can "
              "connect", "s", 0.0, 600.0),
    ParamSpec("stamp_source", "receive", "message stamps: 'receive' (node clock) or 'capture' (the capture's "
              "UTC time, replay only)", choices=("receive", "capture")),
    ParamSpec("gps_frame_id", "gps", "frame id of /gps/fix and /gps/vel"),
    ParamSpec("frame_id", "base_link", "frame id of /wind/apparent, /imu/data and /speed/water"),
    ParamSpec("magnetic_variation_rad", 0.0, "east-positive variation for HDM and HDG without one (until an RMC "
              "gives it)", "rad", -math.pi / 2, math.pi / 2),
    ParamSpec("use_rmc_variation", True, "take the variation from RMC when it has one"),
    ParamSpec("gps_sigma_m", 2.5, "1-sigma horizontal error when no GGA HDOP is known", "m", 0.01, 1000.0),
    ParamSpec("heading_sigma_rad", math.radians(2.0), "1-sigma heading error", "rad", 0.0, math.pi / 2),
    ParamSpec("max_sentence_len", RECEIVER_MAX_LEN, "longest sentence accepted, $ and CRLF included "
              f"(NMEA 0183 says {MAX_SENTENCE_LEN})", "characters", 11, 1024),
    ParamSpec("stats_period_s", 10.0, "log the good/bad sentence counters this often (0 = never)", "s",
              0.0, 3600.0),
]


def driver_specs() -> list[ParamSpec]:
    return list(SPECS)


def driver_config(values: Mapping[str, Any]) -> DriverConfig:
    return DriverConfig(
        default_variation_rad=float(values["magnetic_variation_rad"]),
        use_rmc_variation=bool(values["use_rmc_variation"]), gps_sigma_m=float(values["gps_sigma_m"]),
        heading_sigma_rad=float(values["heading_sigma_rad"]), max_len=int(values["max_sentence_len"]),
    )
