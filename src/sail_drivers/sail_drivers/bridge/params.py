"""ROS parameters of ``serial_bridge_node`` and their mapping onto the plain bridge classes. No rclpy import."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from sail_drivers.bridge.bridge import PortSpec
from sail_drivers.bridge.link import BAUD_RATES, check_port_name
from sail_drivers.bridge.protocol import BridgeConfig
from sail_msgs_py.params import ParameterError, ParamSpec

SPEED_UNIT_LETTERS = {"knots": "N", "m/s": "M", "km/h": "K"}
"""``wind_speed_unit`` values and the MWV unit letter each one sends."""
BAUD_MIN, BAUD_MAX = min(BAUD_RATES), max(BAUD_RATES)


def _port(name: str, device: str, what: str) -> list[ParamSpec]:
    return [
        ParamSpec(f"{name}_port", device, f"{what}: device path, pty or pyserial URL (loop://, socket://host:port)"),
        ParamSpec(f"{name}_baud", 4800, f"{what}: baud rate (one of {', '.join(map(str, BAUD_RATES))})", "baud",
                  BAUD_MIN, BAUD_MAX),
    ]


SPECS: list[ParamSpec] = [
    *_port("gps", "/dev/ttyUSB0", "GPS UART to the MCU (RMC/GGA/WPL out, RSA/XDR in)"),
    *_port("wind", "/dev/ttyUSB1", "wind UART to the MCU (MWV out)"),
    *_port("compass", "/dev/ttyUSB2", "compass link to the MCU (HMC6343 commands in, 6-byte answers out)"),
    ParamSpec("gps_period_s", 0.0, "send the newest fix at most this often; 0 = each new /gps/fix at once", "s",
              0.0, 3600.0),
    ParamSpec("wind_period_s", 0.0, "send the newest apparent wind at most this often; 0 = each new message", "s",
              0.0, 3600.0),
    ParamSpec("send_gga", True, "send a GGA (fix quality, HDOP) after each RMC"),
    ParamSpec("wind_speed_unit", "knots", "MWV speed unit on the wire", choices=tuple(SPEED_UNIT_LETTERS)),
    ParamSpec("magnetic_variation_rad", 0.0, "east-positive variation: the compass reports true heading minus it",
              "rad", -math.pi / 2, math.pi / 2),
    ParamSpec("command_timeout_s", 3.0, "no RSA from the MCU for this long: /cmd/rudder is held at neutral (0)",
              "s", 0.1, 600.0),
    ParamSpec("status_period_s", 1.0, "period of /pilot/status and of the neutral rudder while timed out", "s",
              0.05, 60.0),
    ParamSpec("reconnect_max_s", 0.5, "longest wait between two attempts to reopen a lost port (backoff cap)", "s",
              0.05, 30.0),
    ParamSpec("send_waypoints", True, "forward /mission/waypoints to the MCU as WPL on the GPS port"),
    ParamSpec("origin_lat_deg", 0.0, "mission origin latitude (map frame origin, for WPL)", "deg", -90.0, 90.0),
    ParamSpec("origin_lon_deg", 0.0, "mission origin longitude (map frame origin, for WPL)", "deg", -180.0, 180.0),
]


def bridge_specs() -> list[ParamSpec]:
    return list(SPECS)


def port_specs(values: Mapping[str, Any], where: str) -> dict[str, PortSpec]:
    """The three :class:`PortSpec` from validated values; :class:`ParameterError` for a bad name or baud."""
    out = {}
    for p in ("gps", "wind", "compass"):
        name, baud = str(values[f"{p}_port"]), int(values[f"{p}_baud"])
        try:
            check_port_name(f"{where}: parameter '{p}_port'", name)
        except ValueError as err:
            raise ParameterError(str(err)) from None
        if baud not in BAUD_RATES:
            raise ParameterError(f"{where}: parameter '{p}_baud' = {baud} is not a standard baud rate; "
                                 f"allowed: {', '.join(map(str, BAUD_RATES))}")
        out[p] = PortSpec(name, baud)
    return out


def bridge_config(values: Mapping[str, Any]) -> BridgeConfig:
    return BridgeConfig(
        gps_period_s=float(values["gps_period_s"]), wind_period_s=float(values["wind_period_s"]),
        send_gga=bool(values["send_gga"]), wind_speed_unit=SPEED_UNIT_LETTERS[str(values["wind_speed_unit"])],
        variation_rad=float(values["magnetic_variation_rad"]), command_timeout_s=float(values["command_timeout_s"]),
    )
