"""``sailbot run MISSION``: sail a mission with an engine.

``--engine graph`` (default): every node in its own process over DDS, the bag recorder included;
writes the node parameter files, logs, bag, summary.json and plots (from the bag) to ``--out``.
``--engine inprocess``: the same cores in one deterministic process; writes trajectory.csv,
events.csv, summary.json, track.png and vmg.png. Both write mission.yaml (the mission after
``--set``/``--pilot``/``--seed``, to reproduce the run). Exit code 0 when the run completes, 2 on
invalid input or a node that died, 130 on Ctrl-C, 1 with ``--require-success`` when the mission's
success rule failed.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

NAME = "run"
HELP = ("sail a mission through the ROS graph (default; with --hil, a microcontroller as the pilot) or the "
        "deterministic in-process engine, and write its summary, bag or trajectory, and plots")

EXIT_MISSION_FAILED = 1
DEFAULT_RTF = 10.0
"""Graph engine default: what the whole graph (recorder included) keeps up with on a 2-core laptop."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from sail_bringup.engine.registry import DEFAULT_ENGINE, engine_names
    from sail_msgs_py.lifeline import DEFAULT_RT_PRIORITY

    parser.add_argument("mission", metavar="MISSION", help="mission file, or a preset name in config/missions/")
    parser.add_argument("--engine", default=DEFAULT_ENGINE, choices=engine_names(),
                        help=f"how to run it (default: {DEFAULT_ENGINE})")
    parser.add_argument("--out", metavar="DIR", type=Path, default=None,
                        help="output folder (default: bags/<mission name>)")
    parser.add_argument("--pilot", metavar="NAME", default=None,
                        help="guidance strategy, overriding the mission's pilot.strategy (alves, sealeon, layline)")
    parser.add_argument("--seed", metavar="N", type=int, default=None, help="random seed (overrides the mission's)")
    parser.add_argument("--set", metavar="KEY=VALUE", dest="overrides", action="append", default=[],
                        help="override a mission value by its dotted path, e.g. pilot.periods.compass_s=2.0 "
                             "(repeatable)")
    parser.add_argument("--require-success", action="store_true",
                        help="exit 1 when the mission's success rule is not met")
    parser.add_argument("--trajectory-period", metavar="S", type=float, default=1.0,
                        help="simulated seconds between trajectory.csv rows (default 1.0)")
    parser.add_argument("--no-plots", action="store_true", help="skip track.png and vmg.png")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--full-duration", action="store_true",
                        help="sail on until the mission duration even after the last mark")
    graph = parser.add_argument_group("graph engine (separate node processes over DDS)")
    graph.add_argument("--rtf", metavar="X", type=float, default=None,
                       help=f"real-time factor: simulated seconds per wall second (default {DEFAULT_RTF:g}; "
                            "1 with a physical microcontroller)")
    graph.add_argument("--lockstep", action="store_true",
                       help="lock-step: the simulator advances a clock step only once every node has acknowledged "
                            "the previous one; deterministic (the summary equals --engine inprocess), as fast as "
                            "the nodes go (--rtf is not used); not with --hil")
    graph.add_argument("--realtime", action="store_true",
                       help="run the simulator, the sensors, the pilot and the HIL nodes at real-time priority "
                            "(SCHED_FIFO) so that no other process delays them: a node is served the moment its "
                            "clock tick arrives (at high --rtf a tick lasts a few milliseconds). Needs root, "
                            "CAP_SYS_NICE or `ulimit -r` >= the priority, else they run at normal priority with a "
                            "warning; not with --lockstep")
    graph.add_argument("--realtime-priority", metavar="PRIO", type=int, default=DEFAULT_RT_PRIORITY,
                       help=f"the SCHED_FIFO priority of --realtime, 1-99 (default {DEFAULT_RT_PRIORITY}: above "
                            "every ordinary process, below the kernel's interrupt threads)")
    graph.add_argument("--hil", metavar="SPEC", default=None,
                       help="put a microcontroller in the loop instead of the pilot nodes: 'virtual' (the virtual "
                            "MCU on pty cables) or gps=DEV,wind=DEV,compass=DEV (a physical one, real time only)")
    graph.add_argument("--hil-baud", metavar="BAUD", type=int, default=4800,
                       help="baud rate of the three HIL serial lines (default 4800)")
    graph.add_argument("--live", action="store_true",
                       help="watch the run live: also start the Foxglove WebSocket server (foxglove_node) and print "
                            "the URL to open")
    graph.add_argument("--live-port", metavar="PORT", type=int, default=8765,
                       help="TCP port of the live view on 127.0.0.1 (default 8765)")
    rec = graph.add_mutually_exclusive_group()
    rec.add_argument("--record", metavar="DIR", type=Path, default=None,
                     help="bag folder (default: <out>/bag)")
    rec.add_argument("--no-record", action="store_true", help="do not record a bag")


def run(args: argparse.Namespace) -> int:
    from sail_bringup.engine import RunOptions, get_engine
    from sail_bringup.errors import UsageError
    from sail_bringup.mission import load_mission
    from sail_msgs_py.lifeline import MAX_RT_PRIORITY

    if not (args.trajectory_period > 0):
        raise UsageError(f"--trajectory-period {args.trajectory_period!r} must be > 0 s")
    if args.seed is not None and args.seed < 0:
        raise UsageError(f"--seed {args.seed!r} must be >= 0")
    if args.rtf is not None and not (0.01 <= args.rtf <= 10000.0):
        raise UsageError(f"--rtf {args.rtf!r} is out of range; allowed: 0.01 to 10000")
    hil = None
    rtf = DEFAULT_RTF if args.rtf is None else args.rtf
    if args.lockstep and args.engine != "graph":
        raise UsageError(f"--lockstep needs --engine graph (got --engine {args.engine})")
    if args.hil is not None:
        from sail_bringup.graph.hil import hil_real_time_factor, parse_hil

        if args.engine != "graph":
            raise UsageError(f"--hil needs --engine graph (got --engine {args.engine})")
        hil = parse_hil(args.hil, args.hil_baud)
        if args.lockstep:
            from sail_bringup.graph.run import lockstep_hil_error

            raise UsageError(lockstep_hil_error(hil))
        rtf = hil_real_time_factor(hil, args.rtf, DEFAULT_RTF)
    if not 1 <= args.realtime_priority <= MAX_RT_PRIORITY:
        raise UsageError(f"--realtime-priority {args.realtime_priority!r} is out of range; allowed: 1 to "
                         f"{MAX_RT_PRIORITY}")
    if args.realtime:
        if args.engine != "graph":
            raise UsageError(f"--realtime needs --engine graph (got --engine {args.engine})")
        if args.lockstep:
            raise UsageError("--realtime with --lockstep: lock-step nodes run flat out, and at real-time priority "
                             "they would take the machine from everything else; use one or the other")
    if args.live and args.engine != "graph":
        raise UsageError(f"--live needs --engine graph (got --engine {args.engine})")
    if not 1 <= args.live_port <= 65535:
        raise UsageError(f"--live-port {args.live_port!r} is out of range; allowed: 1 to 65535")
    mission = load_mission(args.mission, args.overrides, pilot=args.pilot, seed=args.seed)
    out = args.out if args.out is not None else Path("bags") / mission.name
    engine = get_engine(args.engine)
    extra = None
    if args.engine == "graph":
        from sail_bringup.graph.run import GraphOptions

        extra = GraphOptions(real_time_factor=rtf, record=not args.no_record, bag_dir=args.record, hil=hil,
                             lockstep=args.lockstep, live_port=args.live_port if args.live else None,
                             realtime_priority=args.realtime_priority if args.realtime else 0)
    options = RunOptions(progress=not args.no_progress, trajectory_period_s=args.trajectory_period,
                         plots=not args.no_plots, stop_when_done=not args.full_duration, engine_options=extra)
    if args.live:
        from sail_bringup.graph.live import live_url

        print(live_url(args.live_port), flush=True)
    result = engine(mission, out, options)
    s = result.summary
    marks = ", ".join(
        f"{w['name']} " + (f"{w['validated_s']:.1f} s" if w["validated_s"] is not None else "not reached")
        for w in s.get("waypoints", [])
    )
    print(
        f"{mission.name} [{s.get('pilot')}, seed {mission.seed}]: {marks}; "
        f"{s.get('distance_m', 0.0):.0f} m sailed, {s.get('tacks', 0)} tacks, {s.get('jibes', 0)} jibes, "
        f"mean VMG {s.get('mean_vmg_mps', float('nan')):.2f} m/s; "
        f"{'SUCCESS' if result.success else 'FAILED'}; "
        f"{result.sim_time_s:.0f} s simulated in {result.wall_time_s:.2f} s ({result.real_time_factor:.0f}x); "
        f"outputs in {out}",
        file=sys.stdout,
    )
    if s.get("stop_reason"):
        print(f"  stopped early: {s['stop_reason']}", file=sys.stdout)
    from sail_bringup.graph.overruns import overrun_warning

    details = s.get("engine_details", {})
    rt = details.get("realtime")
    warning = overrun_warning(details.get("overruns", {}), details.get("real_time_factor"),
                              realtime=bool(rt and rt["granted"]))
    if warning:
        print(f"  {warning}", file=sys.stdout)
    for name, path in result.files.items():
        if name in ("bag", "params", "summary") or path.suffix == ".png":
            print(f"  {name}: {path}")
    if args.require_success and not result.success:
        return EXIT_MISSION_FAILED
    return 0
