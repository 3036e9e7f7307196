"""The deterministic in-process engine: physics, environment, sensor emulation and pilot in one loop.

Discrete-event loop on the physics grid ``t_k = k * dt`` (the simulator's step): at each ``t_k``

1. the sensor emulators that are due sample the ground truth (boat 0's row of
   ``Simulator.outputs_array()``, which the advance's compiled call leaves in its ``out`` buffer), through
   the values ``sim_node`` publishes (:func:`sail_sim.sensors.truth.published_truth_of`, the builder of
   ``published_truth``, which a trajectory row due at the same step reuses), and their readings reach
   the pilot as the pilot nodes read them from the sensor topics (:func:`sail_msgs_py.msgconv.through_wire`);
2. the pilot runs the tasks whose timestamps have passed (:meth:`sail_pilot.pilot.Pilot.run_due`),
   reading the newest unread readings and writing rudder and sheet commands;
3. every ``trajectory_period_s`` a row goes to ``trajectory.csv`` and the run metrics are updated;
4. the physics advances with the latched commands to the next step at which one of 1-3 is due, in one
   compiled call (:meth:`sail_sim.simulator.Simulator.advance`, bit-identical to stepping one ``dt`` at a
   time: nothing reads the physics and the commands do not change in between).

Outputs in the run folder: ``trajectory.csv`` (:data:`~sail_bringup.engine.outputs.TRAJECTORY_COLUMNS`),
``events.csv`` (the pilot's events: ``waypoint``, ``tack``/``jibe`` commanded, ``mode``, ``watchdog``,
``done``; and ``tack_completed``/``jibe_completed`` seen in the physics), ``pilot_log.csv``,
``summary.json`` (validation time and max cross-track error of each mark, distance sailed over ground,
physical and commanded tack/jibe counts and the shortest interval between tacks, mean VMG towards the
active mark, success by the mission's rule), ``mission.yaml`` (the mission after overrides),
``track.png`` and ``vmg.png``.

The same seed and mission give the same bytes in ``summary.json`` (no wall-clock value in it).
Memory is flat: rows, events and the pilot's log records are streamed, plots use a bounded decimated
copy. No rclpy import.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path
from typing import Any

import yaml

import sail_sim.observables as ob
from sail_bringup.engine.outputs import EventWriter, RecordWriter, TrajectoryWriter, write_summary
from sail_bringup.engine.plots import Decimator, plot_track, plot_vmg
from sail_bringup.engine.registry import RunOptions, RunResult
from sail_bringup.engine.summary import RunSummary
from sail_bringup.engine.world import World, build_world
from sail_bringup.errors import UsageError
from sail_bringup.mission import Mission
from sail_bringup.progress import sim_seconds_bar
from sail_msgs_py.msgconv import quantize_s, through_wire
from sail_sim.fields.errors import OutOfDomainError
from sail_sim.sensors.truth import published_truth_of

PROGRESS_EVERY_STEPS = 2000


class _Run:
    """One run's loop state (see the module docstring)."""

    def __init__(self, world: World, out_dir: Path, options: RunOptions) -> None:
        self.w = world
        self.opts = options
        self.traj = TrajectoryWriter(out_dir / "trajectory.csv")
        self.events = EventWriter(out_dir / "events.csv")
        self.pilot_log = RecordWriter(out_dir / "pilot_log.csv")
        self.summary_builder = RunSummary(world.mission, world.boat.name, world.pilot.config, world.polar_path,
                                          world.sim.dt_s)
        self.plot = Decimator(("t", "e", "n", "vmg", "sog"))
        self.wind_sum = [0.0, 0.0, 0]
        self.t_end_s = 0.0
        self.stop_reason: str | None = None
        """Why the run stopped before its duration (a boat left a field file's domain), else None."""

    # -- events ---------------------------------------------------------------------------------------
    def _drain(self) -> None:
        for rec in self.w.pilot.drain_log():
            self.pilot_log.write(rec.as_row())
        for ev in self.w.pilot.drain_events():
            row = ev.as_row()
            self.events.write(row["stamp_s"], row["kind"], row["detail"])
            self.summary_builder.add_event(ev.stamp_s, row["kind"], getattr(ev, "index", None))

    # -- rows -----------------------------------------------------------------------------------------
    def _row(self, t_s: float, out: list[float], truth: Any = None) -> None:
        """A trajectory row at ``t_s`` from boat 0's outputs ``out`` (:func:`_boat_outputs`) and what sim_node
        publishes of them (``truth``, a :class:`~sail_sim.sensors.truth.PublishedTruth`; computed here when
        not given)."""
        pilot = self.w.pilot
        if truth is None:
            truth = _published(out, t_s)  # what sim_node publishes, and the graph's monitor summarises
        o = truth.odom
        r = self.summary_builder.add_row(o.t_s, o.east_m, o.north_m, o.rpy_rad[2], o.vel_ground_enu_mps,
                                         truth.true_wind_enu_mps)
        self.wind_sum[0] += truth.true_wind_enu_mps[0]
        self.wind_sum[1] += truth.true_wind_enu_mps[1]
        self.wind_sum[2] += 1
        if r.completed is not None:
            self.events.write(t_s, f"{r.completed}_completed", f"twa={math.degrees(r.twa_rad):.1f}deg")
        desired = pilot.desired_yaw_enu_rad
        self.traj.write({
            "t_s": t_s, "east_m": r.east_m, "north_m": r.north_m, "yaw_enu_rad": r.yaw_enu_rad,
            "u_water_mps": out[ob.C_U], "v_water_mps": out[ob.C_V],
            "sog_mps": r.sog_mps, "cog_enu_rad": math.atan2(r.vn_mps, r.ve_mps),
            "yaw_rate_radps": out[ob.C_R], "roll_rad": out[ob.C_HEEL],
            "rudder_rad": out[ob.C_RUDDER], "sheet_rad": out[ob.C_SHEET], "tws_mps": r.tws_mps,
            "twa_rad": r.twa_rad, "desired_yaw_enu_rad": math.nan if desired is None else desired,
            "mode": pilot.mode, "wp_index": pilot.waypoints.active_index, "dist_to_wp_m": r.dist_to_wp_m,
            "vmg_mps": r.vmg_mps,
        })
        self.plot.add(t_s, r.east_m, r.north_m, r.vmg_mps, r.sog_mps)

    # -- loop -----------------------------------------------------------------------------------------
    def run(self) -> None:
        dt = self.w.sim.dt_s
        n_steps = math.ceil(self.w.mission.duration_s / dt - 1e-9)
        bar = sim_seconds_bar(self.opts.progress, n_steps * dt, self.w.mission.name)
        self._bar_k = 0
        try:
            self._loop(n_steps, bar)
        except OutOfDomainError as exc:  # a boat left a field file's area: never hold the edge value
            # the run ends at the first instant whose state cannot be sampled (sim_node stops there too)
            self.stop_reason = str(exc)
            self.t_end_s = quantize_s(self.w.sim.t_s)
        finally:
            if bar is not None:
                bar.update(max(self.t_end_s - self._bar_k * dt, 0.0))
                bar.close()
            self.traj.close()
            self.events.close()
            self.pilot_log.close()

    def _loop(self, n_steps: int, bar: Any) -> None:
        import numpy as np

        from sail_sim.divergence import DivergenceGuard

        w, opts = self.w, self.opts
        sim, suite, pilot, port, latch = w.sim, w.sensors, w.pilot, w.port, w.latch
        reef_sent = sim.reef_target
        guard = DivergenceGuard(sim)
        dt = sim.dt_s
        traj_every = max(1, round(opts.trajectory_period_s / dt))
        suite_next = suite.next_event_s()
        pilot_next = pilot.next_due_s()
        k_suite = k_pilot = -1  # the steps at which suite_next and pilot_next fall due (-1: not known yet)
        # the outputs after each advance, computed in its compiled call (a Python-stepped environment, a field
        # file's, reads them at the event itself: a boat that leaves the file's area stops the run there)
        after = np.empty((sim.n, ob.NO)) if sim.advance_is_compiled else None
        ready = None  # `after` once it holds the outputs of step k
        k = 0
        while True:
            t = quantize_s(k * dt)  # the clock of the graph's lock-step: integer ns
            row_due = k % traj_every == 0 or k == n_steps
            out = truth = None
            if suite_next <= t + 1e-9:
                out = ready[0].tolist() if ready is not None else _boat_outputs(sim)
                truth = _published(out, t)  # what sim_node publishes: the sensors' truth, and the row's
                # the readings as the pilot nodes read them back from the sensor topics
                port.push(*(None if r is None else through_wire(r) for r in suite.sample(truth.sample())))
                suite_next = suite.next_event_s()
                k_suite = -1
            if pilot_next <= t:
                pilot.run_due(t)
                pilot_next = pilot.next_due_s()
                k_pilot = -1
                self._drain()
            done = pilot.done and opts.stop_when_done
            if row_due or done:
                if out is None:
                    out = ready[0].tolist() if ready is not None else _boat_outputs(sim)
                self._row(t, out, truth)
            self.t_end_s = t
            if done or k == n_steps:
                break
            if latch.sail_set != sim.sail_set_target:  # as sim_node on /cmd/sail_set (no spinnaker: ignored)
                sim.request_sail_set(latch.sail_set)
            if latch.reef != reef_sent:  # as sim_node on /cmd/reef (saturated by the boat; no reefing: ignored)
                reef_sent = latch.reef
                sim.request_reef(float(np.float32(reef_sent)))  # the value a Float32 carries
            # nothing reads the physics and the commands stay latched until the next event: advance to it
            # in one compiled call (bit-identical to one step at a time; it stops early on a divergence)
            k_next = k + 1
            if sim.compiled_advance:
                if k_suite <= k:
                    k_suite = _first_step_due(suite_next, k, dt, 1e-9)
                if k_pilot <= k:
                    k_pilot = _first_step_due(pilot_next, k, dt, 0.0)
                k_next = min(n_steps, (k // traj_every + 1) * traj_every, k_suite, k_pilot)
            k += sim.advance(k_next - k, latch.rudder_rad, latch.sheet_rad, out=after)
            ready = after
            guard.check()  # a diverging integration stops the run (DivergenceError, exit code 2)
            if bar is not None and k - self._bar_k >= PROGRESS_EVERY_STEPS:
                bar.update((k - self._bar_k) * dt)
                self._bar_k = k

    # -- results --------------------------------------------------------------------------------------
    def summary(self) -> dict[str, Any]:
        return self.summary_builder.build("inprocess", self.t_end_s, completed=self.w.pilot.done,
                                          stop_reason=self.stop_reason)

    def plots(self, out_dir: Path) -> dict[str, Path]:
        m = self.w.mission
        d = self.plot.data
        n = max(self.wind_sum[2], 1)
        title = f"{m.name}: {self.w.pilot.config.strategy}, seed {m.seed}"
        marks = [(wp.name, wp.east_m, wp.north_m, wp.radius_m) for wp in m.waypoints]
        track, vmg = out_dir / "track.png", out_dir / "vmg.png"
        plot_track(track, d["e"], d["n"], marks, (self.wind_sum[0] / n, self.wind_sum[1] / n),
                   (m.start.east_m, m.start.north_m), title)
        vals = [(wp.name, t) for wp, t in zip(m.waypoints, self.summary_builder.validated, strict=True)
                if t is not None]
        plot_vmg(vmg, d["t"], d["vmg"], d["sog"], vals, title)
        return {"track": track, "vmg": vmg}


def _boat_outputs(sim: Any) -> list[float]:
    """Boat 0's row of ``sim.outputs_array()`` as floats (columns :data:`sail_sim.observables.OUTPUT_COLUMNS`):
    the values of ``sim.outputs()`` for boat 0, without its 21 array views."""
    row: list[float] = sim.outputs_array()[0].tolist()
    return row


def _published(out: list[float], t_s: float) -> Any:
    """:func:`sail_sim.sensors.truth.published_truth` of boat 0 at ``t_s``, from its row ``out``."""
    return published_truth_of(t_s, out[ob.C_E], out[ob.C_N], out[ob.C_HEEL], out[ob.C_YAW], out[ob.C_UG],
                              out[ob.C_VG], out[ob.C_P], out[ob.C_R], out[ob.C_AX:ob.C_AY + 1],
                              out[ob.C_WE:ob.C_WN + 1], out[ob.C_CE:ob.C_CN + 1])


def _first_step_due(t_due_s: float, k: int, dt_s: float, slack_s: float) -> int:
    """The first step index after ``k`` whose clock ``quantize_s(j dt)`` reaches ``t_due_s - slack_s``.

    The same test the loop makes at each step (monotone in ``j``), started at the nearest step and
    walked down or up: an event on the step grid costs two tests.
    """
    if not math.isfinite(t_due_s):
        return sys.maxsize
    j = max(k + 1, round(t_due_s / dt_s))
    if t_due_s > quantize_s(j * dt_s) + slack_s:
        j += 1
        while t_due_s > quantize_s(j * dt_s) + slack_s:
            j += 1
        return j
    while j - 1 > k and not t_due_s > quantize_s((j - 1) * dt_s) + slack_s:
        j -= 1
    return j


def run_inprocess(mission: Mission, out_dir: str | Path, options: RunOptions | None = None) -> RunResult:
    """Run ``mission`` in this process and write its outputs to ``out_dir`` (created if needed)."""
    options = options or RunOptions()
    if options.engine_options is not None:
        raise UsageError(f"the in-process engine takes no engine options (got {type(options.engine_options).__name__})")
    out = Path(out_dir)
    world = build_world(mission)  # validates everything before any file is written
    out.mkdir(parents=True, exist_ok=True)
    (out / "mission.yaml").write_text(yaml.safe_dump(mission.portable_raw(), sort_keys=False))
    run = _Run(world, out, options)
    t0 = time.perf_counter()
    run.run()
    wall = time.perf_counter() - t0
    summary = run.summary()
    write_summary(out / "summary.json", summary)
    files = {"trajectory": out / "trajectory.csv", "events": out / "events.csv", "summary": out / "summary.json",
             "mission": out / "mission.yaml", "pilot_log": out / "pilot_log.csv"}
    if options.plots:
        files.update(run.plots(out))
    return RunResult(out, summary, bool(summary["success"]), wall, run.t_end_s, files)
