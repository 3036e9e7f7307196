"""``sailbot open-loop``: sail one boat with fixed rudder and sheet commands and write the run to CSV (and PNG).

User-facing angles are degrees: the wind direction is where it blows FROM and the
current direction where it flows TO (compass, clockwise from north), the start
heading is a compass heading, the rudder is positive to port (DESIGN section 3) and
the sheet is the sheet limit. The CSV is in SI units and radians (ENU/FLU).
"""

from __future__ import annotations

import argparse
import csv
import math
import queue
import sys
import threading
from pathlib import Path
from typing import Any, TextIO

from sail_bringup.progress import progress_bar

NAME = "open-loop"
HELP = "simulate one boat with fixed rudder and sheet; write a CSV (and a PNG of the track and speed)"

CSV_COLUMNS = ("t", "east_m", "north_m", "yaw_enu_rad", "u_mps", "v_mps", "r_radps", "heel_rad", "sog_mps",
               "awa_rad", "aws_mps", "sail_rad", "rudder_rad")
"""One row per step; ``u_mps, v_mps`` are the body velocity through the water (FLU)."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--boat", required=True, metavar="FILE", help="boat file or preset name (config/boats)")
    p.add_argument("--wind-from-deg", type=float, required=True, metavar="D", help="true wind FROM, compass deg")
    p.add_argument("--wind-mps", type=float, required=True, metavar="S", help="true wind speed, m/s")
    g = p.add_argument_group("gusts (Gauss-Markov, off unless a sigma is given)")
    g.add_argument("--gust-speed-sigma-mps", type=float, default=0.0, metavar="S", help="speed std dev, m/s")
    g.add_argument("--gust-speed-tau-s", type=float, default=20.0, metavar="T", help="speed correlation time, s")
    g.add_argument("--gust-dir-sigma-deg", type=float, default=0.0, metavar="D", help="direction std dev, deg")
    g.add_argument("--gust-dir-tau-s", type=float, default=60.0, metavar="T", help="direction correlation time, s")
    c = p.add_argument_group("current (uniform)")
    c.add_argument("--current-to-deg", type=float, default=0.0, metavar="D", help="current flows TO, compass deg")
    c.add_argument("--current-mps", type=float, default=0.0, metavar="S", help="current speed, m/s")
    w = p.add_argument_group("waves (regular Airy)")
    w.add_argument("--waves-height-m", type=float, default=0.0, metavar="H", help="height, peak to trough, m")
    w.add_argument("--waves-period-s", type=float, default=3.5, metavar="T", help="period, s")
    w.add_argument("--waves-from-deg", type=float, default=None, metavar="D",
                   help="waves come FROM, compass deg (default: the wind direction)")
    p.add_argument("--rudder-deg", type=float, required=True, metavar="R", help="rudder command, deg, + to port")
    p.add_argument("--sheet-deg", type=float, required=True, metavar="S", help="sheet limit, deg in [0, 90]")
    p.add_argument("--duration", type=float, required=True, metavar="T", help="simulated time, s")
    p.add_argument("--dt", type=float, default=0.05, metavar="S", help="integration step, s (default 0.05)")
    p.add_argument("--heading-deg", type=float, default=0.0, metavar="H0", help="start heading, compass deg")
    p.add_argument("--speed-mps", type=float, default=0.0, metavar="U0", help="start speed through the water, m/s")
    p.add_argument("--seed", type=int, default=0, help="seed of the gust processes (default 0)")
    p.add_argument("--out", required=True, metavar="FILE.csv", help="CSV to write, one row per step")
    p.add_argument("--plot", default=None, metavar="FILE.png", help="PNG with the track and the speed over time")


def environment_from_args(args: argparse.Namespace) -> dict:
    """The plain-dict environment (sail_sim.environment format) these options describe."""
    wind: dict = {"from_deg": args.wind_from_deg, "speed_mps": args.wind_mps}
    if args.gust_speed_sigma_mps > 0.0 or args.gust_dir_sigma_deg > 0.0:
        wind["gusts"] = {"speed_sigma_mps": args.gust_speed_sigma_mps, "speed_tau_s": args.gust_speed_tau_s,
                         "dir_sigma_deg": args.gust_dir_sigma_deg, "dir_tau_s": args.gust_dir_tau_s}
    cfg: dict = {"wind": wind}
    if args.current_mps != 0.0:
        cfg["current"] = {"to_deg": args.current_to_deg, "speed_mps": args.current_mps}
    if args.waves_height_m > 0.0:
        from_deg = args.wind_from_deg if args.waves_from_deg is None else args.waves_from_deg
        cfg["waves"] = {"height_m": args.waves_height_m, "period_s": args.waves_period_s, "from_deg": from_deg}
    return cfg


def _check(args: argparse.Namespace) -> None:
    from sail_sim.errors import SimulatorError

    for name, ok, allowed in (
        ("--duration", args.duration > 0.0 and math.isfinite(args.duration), "> 0"),
        ("--dt", 0.0 < args.dt <= 1.0, "in (0, 1]"),
        ("--sheet-deg", 0.0 <= args.sheet_deg <= 90.0, "in [0, 90]"),
        ("--rudder-deg", abs(args.rudder_deg) <= 90.0, "in [-90, 90]"),
        ("--speed-mps", math.isfinite(args.speed_mps), "finite"),
    ):
        if not ok:
            value = getattr(args, name[2:].replace("-", "_"))
            raise SimulatorError(f"{name} {value} is out of range; allowed: {allowed}")


def plot_run(rows: list[dict[str, float]], path: Path, title: str) -> None:
    """Track (ENU metres, equal axes) and speed through the water and over ground against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = [r["t"] for r in rows]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [1, 1.3]})
    ax1.plot([r["east_m"] for r in rows], [r["north_m"] for r in rows], "b-", lw=1.2)
    ax1.plot(rows[0]["east_m"], rows[0]["north_m"], "go", label="start")
    ax1.plot(rows[-1]["east_m"], rows[-1]["north_m"], "rs", label="end")
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_xlabel("east (m)")
    ax1.set_ylabel("north (m)")
    ax1.set_title("track")
    ax1.grid(True, alpha=0.3)
    ax1.legend(loc="best")
    ax2.plot(t, [r["u_mps"] for r in rows], label="speed through water u (m/s)")
    ax2.plot(t, [r["sog_mps"] for r in rows], "--", label="speed over ground (m/s)")
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("m/s")
    ax2.grid(True, alpha=0.3)
    ax3 = ax2.twinx()
    ax3.plot(t, [math.degrees(r["heel_rad"]) for r in rows], "g:", label="heel (deg)")
    ax3.set_ylabel("heel (deg, + to starboard)")
    lines = ax2.get_lines() + ax3.get_lines()
    ax2.legend(lines, [ln.get_label() for ln in lines], loc="lower right")
    ax2.set_title("speed and heel")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


CHUNK_STEPS = 2000
"""Steps advanced (and recorded) per compiled call of :meth:`sail_sim.simulator.Simulator.advance`, at most."""
EDGE_STEPS = 250
"""The first and the last chunk (:func:`chunk_steps`): the writer has nothing to format while the first
one is computed, and the last one is formatted after the physics is over."""
PLOT_POINTS = 20000
"""About how many steps the PNG draws (every step up to twice this many, then every k-th and the last)."""
PROGRESS_MIN_STEPS = 200_000
"""Runs of this many steps or more show a progress bar: about a second of work on the ahead-of-time kernels
(``bench/startup.py``: 30,000 steps, CSV included, take 0.3 s); shorter ones would only flash one."""
BUFFERS = 3
"""Record buffers of :class:`_ChunkWriter`: one advanced into while another is formatted and a third waits."""
SWITCH_INTERVAL_S = 0.001
"""Python's thread switch interval while the CSV writer runs (:class:`_ChunkWriter`)."""
_ROW = "%.6f," + ",".join(["%.9g"] * (len(CSV_COLUMNS) - 1)) + "\r\n"
"""One CSV row (``t`` in microsecond-resolution seconds, the rest 9 significant digits), csv module line end."""


class _ChunkWriter:
    """Turns recorded chunks into CSV rows and writes them on one background thread, in order.

    The main thread advances the physics into one of :data:`BUFFERS` record buffers while this thread
    formats the one before: :func:`sail_sim.advance.rk4_advance` releases the GIL, so on two cores the
    physics and the formatting (a third of a 1500 s run each) overlap. The same format, the same bytes.
    While it runs, Python's thread switch interval is :data:`SWITCH_INTERVAL_S`: when the kernel returns,
    the main thread waits that long at most for the GIL that the formatting holds (5 ms by default,
    about a chunk's physics).
    """

    def __init__(self, f: TextIO, cols: list[int], rows: int, n_outputs: int) -> None:
        import numpy as np

        self._np = np
        self._f = f
        self._cols = cols
        self._free: queue.Queue[tuple[np.ndarray, np.ndarray]] = queue.Queue()
        for _ in range(BUFFERS):
            self._free.put((np.empty(rows), np.empty((rows, 1, n_outputs))))
        self._full: queue.Queue[tuple[np.ndarray, np.ndarray, int] | None] = queue.Queue()
        self._error: BaseException | None = None
        self._interval_s = sys.getswitchinterval()
        sys.setswitchinterval(min(self._interval_s, SWITCH_INTERVAL_S))
        self._thread: threading.Thread | None = threading.Thread(target=self._write, name="open-loop CSV",
                                                                 daemon=True)
        self._thread.start()

    def buffer(self) -> tuple[Any, Any]:
        """A record buffer ``(t_s, rows)`` the thread is done with (waits for one); raise a writing error."""
        self._raise()
        return self._free.get()

    def put(self, buffer: tuple[Any, Any], done: int) -> None:
        """Write the first ``done`` steps of ``buffer`` (from :meth:`buffer`) after the chunks put before."""
        self._full.put((*buffer, done))

    def _write(self) -> None:
        np = self._np
        while (chunk := self._full.get()) is not None:
            rec_t, rec, done = chunk
            if self._error is None:  # after an error, the rest is dropped (the caller raises it)
                try:
                    block = np.column_stack((rec_t[:done], rec[:done, 0][:, self._cols])).tolist()
                    self._f.write("".join([_ROW % tuple(r) for r in block]))
                except BaseException as exc:  # raised again in the caller's thread
                    self._error = exc
            self._free.put((rec_t, rec))

    def close(self) -> None:
        """Write every chunk put, stop the thread, restore the switch interval; raise a writing error."""
        if self._thread is not None:
            self._full.put(None)
            self._thread.join()
            self._thread = None
            sys.setswitchinterval(self._interval_s)
        self._raise()

    def _raise(self) -> None:
        if self._error is not None:
            error, self._error = self._error, None
            raise error


def chunk_steps(k: int, n: int) -> int:
    """Steps of the chunk from step ``k`` of ``n``: :data:`EDGE_STEPS` first, doubling up to
    :data:`CHUNK_STEPS`, and a last chunk of :data:`EDGE_STEPS` (any chunking gives the same bits)."""
    left = n - k
    m = min(CHUNK_STEPS, left, max(EDGE_STEPS, k))
    if EDGE_STEPS < left <= m:  # the rest fits in this chunk: leave a small last one
        m = left - EDGE_STEPS
    return m


def _columns() -> list[int]:
    """The :data:`sail_sim.observables.OUTPUT_COLUMNS` index of each CSV column after ``t``."""
    from sail_sim import observables as ob

    names = {"u_mps": "u_water_mps", "v_mps": "v_water_mps"}
    return [ob.OUTPUT_COLUMNS.index(names.get(c, c)) for c in CSV_COLUMNS[1:]]


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from sail_msgs_py.frames import heading_deg_to_yaw_enu
    from sail_sim import observables as ob
    from sail_sim.boat import load_boat
    from sail_sim.environment import environment_from_config
    from sail_sim.simulator import Simulator

    _check(args)
    boat = load_boat(args.boat)
    env = environment_from_config(environment_from_args(args), seed=args.seed)
    sim = Simulator(boat, env, n_boats=1, dt_s=args.dt)
    rudder = math.radians(args.rudder_deg)
    sheet = math.radians(args.sheet_deg)
    sim.reset(yaw_enu_rad=float(heading_deg_to_yaw_enu(args.heading_deg)), u_mps=args.speed_mps, rudder_rad=rudder,
              sheet_rad=sheet)
    n = max(1, round(args.duration / args.dt))
    keep_every = max(1, n // PLOT_POINTS)  # the CSV gets every step, the plot about PLOT_POINTS of them
    plotted: list[list[float]] | None = [] if args.plot else None
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    cols = _columns()

    with out.open("w", newline="", encoding="utf-8") as f:
        csv.writer(f).writerow(CSV_COLUMNS)
        last = [sim.t_s, *sim.outputs_array()[0][cols].tolist()]
        f.write(_ROW % tuple(last))
        if plotted is not None:
            plotted.append(last)
        writer = _ChunkWriter(f, cols, rows=min(n, CHUNK_STEPS), n_outputs=ob.NO)
        bar = progress_bar(n >= PROGRESS_MIN_STEPS, total=n, desc="open-loop", unit="step")
        try:
            k = 0
            while k < n:
                m = chunk_steps(k, n)
                rec_t, rec = buf = writer.buffer()
                # the kernel runs without the GIL: meanwhile the writer formats the chunk before
                done = sim.advance(m, rudder, sheet, buf)
                last = [float(rec_t[done - 1]), *rec[done - 1, 0][cols].tolist()]
                if plotted is not None:
                    kept = slice(-(k + 1) % keep_every, done, keep_every)
                    plotted.extend(np.column_stack((rec_t[kept], rec[kept, 0][:, cols])).tolist())
                    if k + done == n and n % keep_every:
                        plotted.append(last)
                writer.put(buf, done)
                k += done
                if bar is not None:
                    bar.update(done)
                if done < m:  # the state left the divergence bounds: say when and why, exit 2
                    from sail_sim.divergence import DivergenceGuard

                    writer.close()
                    DivergenceGuard(sim).check()
        finally:
            writer.close()  # every row computed is in the file, whatever stopped the run
            if bar is not None:
                bar.close()
    end = dict(zip(CSV_COLUMNS, last, strict=True))
    print(f"{boat.name}: {n} steps of {args.dt} s; end at E {end['east_m']:.1f} m, N {end['north_m']:.1f} m, "
          f"u {end['u_mps']:.2f} m/s ({100 * end['u_mps'] / boat.hull_speed_mps:.0f} % of hull speed), "
          f"heel {math.degrees(end['heel_rad']):.1f} deg; wrote {out}")
    if plotted is not None:
        rows = [dict(zip(CSV_COLUMNS, r, strict=True)) for r in plotted]
        title = (f"{boat.name}: wind from {args.wind_from_deg:g} deg at {args.wind_mps:g} m/s, "
                 f"rudder {args.rudder_deg:g} deg, sheet {args.sheet_deg:g} deg")
        plot_run(rows, Path(args.plot), title)
        print(f"wrote {args.plot}")
    return 0
