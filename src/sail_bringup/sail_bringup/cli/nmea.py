"""``sailbot nmea``: replay an NMEA 0183 capture, live on the graph or straight into a bag.

``sailbot nmea replay FILE --record DIR`` decodes the capture with the driver core
(:class:`sail_drivers.driver.core.NmeaDriver`) and writes ``/gps/fix``, ``/gps/vel``,
``/wind/apparent``, ``/imu/data`` and ``/speed/water`` into a rosbag2 (MCAP) directly, without
DDS, stamped with the capture's own UTC time (:func:`sail_drivers.driver.replay.capture_times`),
so that ``sailbot bag plot DIR`` draws it. Without ``--record`` it runs ``nmea_driver_node``
replaying the file at ``--rate`` times its own timing (or ``--lines-per-s``), and exits at its end
(unless ``--loop``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

NAME = "nmea"
HELP = "replay an NMEA 0183 capture file: into a bag (--record) or live on the ROS graph"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="nmea_command", metavar="ACTION", required=True)
    p = sub.add_parser("replay", help="replay a capture (see sailbot nmea --help)",
                       description="Replay a capture: --record DIR writes a bag at once; otherwise the driver "
                                   "node publishes it live.")
    p.add_argument("file", type=Path, metavar="FILE", help="capture file ($-lines, # comments)")
    p.add_argument("--record", type=Path, metavar="DIR", default=None, help="write a bag here (no DDS)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing bag at --record DIR")
    p.add_argument("--rate", type=float, default=1.0,
                   help="live replay speed, a multiple of the capture's own timing (0 = as fast as possible)")
    p.add_argument("--lines-per-s", type=float, default=0.0, help="live replay at a fixed line rate instead")
    p.add_argument("--loop", action="store_true", help="live replay: start again at the end")
    p.add_argument("--variation-deg", type=float, default=0.0,
                   help="east-positive magnetic variation for HDM/HDG without one, until an RMC gives it")


def run(args: argparse.Namespace) -> int:
    from sail_bringup.errors import UsageError

    if args.rate < 0 or args.lines_per_s < 0:
        raise UsageError(f"--rate {args.rate} and --lines-per-s {args.lines_per_s} must be >= 0")
    if not -90.0 <= args.variation_deg <= 90.0:
        raise UsageError(f"--variation-deg {args.variation_deg} must be in [-90, 90]")
    if args.record is not None:
        return record(args.file, args.record, overwrite=args.overwrite, variation_deg=args.variation_deg)
    return live(args)


def record(capture: Path, out: Path, *, overwrite: bool = False, variation_deg: float = 0.0) -> int:
    """Decode ``capture`` and write the contract topics to the bag ``out``; print a summary."""
    import math
    import sys

    from rclpy.serialization import serialize_message
    from tqdm import tqdm

    from sail_bringup.bag.qos import qos_from_spec
    from sail_bringup.bag.writer import BagWriter
    from sail_drivers.driver.core import DriverConfig, NmeaDriver
    from sail_drivers.driver.messages import PUBLISHED_TOPICS, to_messages
    from sail_drivers.driver.replay import load_capture

    lines = load_capture(capture)
    driver = NmeaDriver(DriverConfig(default_variation_rad=math.radians(variation_deg)))
    with BagWriter(out, overwrite=overwrite, custom_data={"source": f"sailbot nmea replay {capture}"}) as bag:
        for t in PUBLISHED_TOPICS:
            bag.add_topic(t.name, t.type_name, [qos_from_spec(t.qos)])
        for line in tqdm(lines, desc="replay", unit="line", file=sys.stderr, disable=len(lines) < 20000):
            t_ns = round(line.t_s * 1e9)
            for o in driver.feed(line.text.encode("latin-1") + b"\r\n", line.t_s):
                for topic, msg in to_messages(o):
                    bag.write(topic.name, t_ns, serialize_message(msg))
        driver.stream.flush()
        counts = dict(bag.counts)
    st = driver.stats()
    span = lines[-1].t_s - lines[0].t_s
    print(f"{capture}: {len(lines)} lines over {span:.1f} s; sentences good={st['good']} bad={st['bad']} "
          f"skipped={st['skipped']}")
    for name, n in counts.items():
        print(f"  {name}: {n} messages")
    print(f"bag written: {out}  (draw it with: sailbot bag plot {out} --out {out}/plots)")
    return 0


def live(args: argparse.Namespace) -> int:
    import math

    from sail_drivers.driver.node import NmeaDriverNode
    from sail_msgs_py.rosutil import spin_node

    ros_args = ["--ros-args", "-p", f"replay_file:={args.file}", "-p", f"replay_rate:={float(args.rate)}",
                "-p", f"replay_lines_per_s:={float(args.lines_per_s)}", "-p", f"replay_loop:={str(args.loop).lower()}",
                "-p", f"magnetic_variation_rad:={math.radians(args.variation_deg)}",
                "-p", f"replay_exit_at_end:={str(not args.loop).lower()}"]
    return spin_node(NmeaDriverNode, ros_args)
