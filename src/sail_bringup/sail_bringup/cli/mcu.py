"""``sailbot mcu``: the virtual microcontroller, running the pilot over three serial lines.

It reads the mission (marks, origin, pilot section with its task periods), then runs
:class:`sail_drivers.mcu.core.VirtualMcu` until Ctrl-C / SIGTERM, ``--duration`` or (with
``--exit-when-done``) the last mark. It logs ``mcu ready`` once it runs; a launcher waits for it.
"""

from __future__ import annotations

import argparse
from pathlib import Path

NAME = "mcu"
HELP = "run the virtual microcontroller: the pilot on paper 2's task scheduler, talking only serial"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--gps-port", required=True, metavar="P",
                        help="GPS UART: device path, pty or pyserial URL (reads RMC/GGA/WPL, writes RSA and XDR)")
    parser.add_argument("--wind-port", required=True, metavar="P", help="wind UART (reads MWV)")
    parser.add_argument("--compass-port", required=True, metavar="P", help="compass link (polls HMC6343 0x50)")
    parser.add_argument("--mission", required=True, metavar="FILE", help="mission file, or a preset name")
    parser.add_argument("--pilot", metavar="NAME", default=None,
                        help="guidance strategy, overriding the mission's (alves, sealeon, layline)")
    parser.add_argument("--time-scale", metavar="X", type=float, default=1.0,
                        help="run the MCU clock X times faster than wall time, to match a faster-than-real-time "
                             "simulation (default 1.0; a physical MCU always runs at 1.0)")
    parser.add_argument("--baud", type=int, default=4800, help="baud rate of the three lines (default 4800)")
    parser.add_argument("--set", metavar="KEY=VALUE", dest="overrides", action="append", default=[],
                        help="override a mission value, e.g. pilot.periods.compass_s=1.0 (repeatable)")
    parser.add_argument("--log", metavar="FILE", type=Path, default=Path("mcu_log.csv"),
                        help="CSV log, a row every log period (default mcu_log.csv)")
    parser.add_argument("--duration", metavar="S", type=float, default=None,
                        help="stop after S seconds of MCU time (default: run until stopped)")
    parser.add_argument("--exit-when-done", action="store_true", help="stop once the last mark is validated")
    parser.add_argument("--compass-timeout", metavar="S", type=float, default=0.05,
                        help="wall seconds to wait for the compass answer to a 0x50 poll (default 0.05)")
    parser.add_argument("--watchdog", metavar="S", type=float, default=2.0,
                        help="wall seconds without a loop pass before the watchdog centres the rudder (default 2)")


def run(args: argparse.Namespace) -> int:
    import signal

    from sail_bringup.engine.world import find_polar
    from sail_bringup.errors import UsageError
    from sail_bringup.mission import MissionError, load_mission
    from sail_drivers.mcu.core import McuOptions, McuPorts, VirtualMcu
    from sail_msgs_py.errors import SailbotError
    from sail_pilot.config import PilotConfig
    from sail_pilot.polar import Polar
    from sail_pilot.waypoints import Mark, Origin
    from sail_sim.boat import load_boat

    if not (args.time_scale > 0.0):
        raise UsageError(f"--time-scale {args.time_scale!r} must be > 0")
    if args.duration is not None and not args.duration > 0.0:
        raise UsageError(f"--duration {args.duration!r} must be > 0 s")
    if not args.watchdog > 0.0:
        raise UsageError(f"--watchdog {args.watchdog!r} must be > 0 s")
    if not 0.0 < args.compass_timeout <= 5.0:
        raise UsageError(f"--compass-timeout {args.compass_timeout!r} must be in (0, 5] s")
    mission = load_mission(args.mission, args.overrides, pilot=args.pilot)
    try:
        config = PilotConfig.from_dict(dict(mission.pilot), where="pilot")
    except SailbotError as exc:
        raise MissionError(f"{mission.source}: {exc}") from None
    polar = None
    polar_path = find_polar(load_boat(mission.boat).name)
    if polar_path is not None:
        polar = Polar.load(polar_path)
    origin = Origin(mission.origin_lat_deg, mission.origin_lon_deg, mission.geo_model)  # type: ignore[arg-type]
    marks = [Mark(w.east_m, w.north_m, w.radius_m, w.name) for w in mission.waypoints]
    options = McuOptions(time_scale=args.time_scale, log_path=args.log, duration_s=args.duration,
                         exit_when_done=args.exit_when_done, watchdog_s=args.watchdog,
                         compass_timeout_s=args.compass_timeout)
    mcu = VirtualMcu(config, marks, origin, McuPorts(args.gps_port, args.wind_port, args.compass_port, args.baud),
                     options, polar, log=lambda m: print(m, flush=True))
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: mcu.stop())
    return mcu.run()
