"""The cores never import rclpy (DESIGN section 2).

Each module is imported in a fresh interpreter, which then asserts that
``rclpy`` is not in ``sys.modules``. Add every new core module here.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

CORE_MODULES = [
    # sail_msgs_py: the contract itself must be importable without rclpy
    "sail_msgs_py",
    "sail_msgs_py.errors",
    "sail_msgs_py.frames",
    "sail_msgs_py.geo",
    "sail_msgs_py.topics",
    "sail_msgs_py.paths",
    "sail_msgs_py.procs",
    "sail_msgs_py.lifeline",
    "sail_msgs_py.readings",
    "sail_msgs_py.validation",
    "sail_msgs_py.validation.spec",
    "sail_msgs_py.validation.mapping",
    # sail_drivers codecs (NMEA 0183, HMC6343)
    "sail_drivers",
    "sail_drivers.errors",
    "sail_drivers.hmc6343",
    "sail_drivers.nmea",
    "sail_drivers.nmea.framing",
    "sail_drivers.nmea.splitter",
    "sail_drivers.nmea.sentences",
    "sail_drivers.nmea.fields",
    "sail_drivers.nmea.xdr_units",
    "sail_drivers.nmea.parse",
    "sail_drivers.nmea.emit",
    "sail_drivers.nmea.stream",
    "sail_drivers.nmea.convert",
    "sail_msgs_py.params",
    "sail_msgs_py.msgconv",
    "sail_msgs_py.cdr",
    "sail_msgs_py.wire",
    "sail_msgs_py.stopsignals",
    "sail_sim.nodes.sensor_params",
    "sail_sim.nodes.sim_params",
    "sail_sim.env_config",
    "sail_sim.divergence",
    "sail_sim.jit",
    "sail_sim.aot",
    "sail_sim.aot.loader",
    "sail_sim.aot.workload",
    "sail_sim.aot.build",
    "sail_pilot.nodes.pilot_params",
    # sail_sim met-ocean field files
    "sail_sim.fields",
    "sail_sim.fields.errors",
    "sail_sim.fields.names",
    "sail_sim.fields.grid",
    "sail_sim.fields.site",
    "sail_sim.fields.reader",
    "sail_sim.fields.sources",
    "sail_sim.fields.seam",
    "sail_sim.fields.writers",
    "sail_sim.fields.synthetic",
    "sail_bringup.engine.deviation",
    # sail_sim sensor emulation
    "sail_sim.sensors",
    "sail_sim.sensors.truth",
    "sail_sim.sensors.gps",
    "sail_sim.sensors.wind_vane",
    "sail_sim.sensors.imu",
    "sail_sim.sensors.water_speed",
    "sail_sim.sensors.suite",
    # sail_bringup mission format
    "sail_bringup.mission",
    "sail_bringup.mission.loader",
    "sail_bringup.mission.overrides",
    "sail_bringup.mission.model",
    # sail_bringup experiment sweeps
    "sail_bringup.sweep",
    "sail_bringup.sweep.experiment",
    "sail_bringup.sweep.plan",
    "sail_bringup.sweep.runner",
    "sail_bringup.sweep.executors",
    "sail_bringup.sweep.results",
    "sail_bringup.sweep.table",
    "sail_bringup.sweep.plots",
    "sail_bringup.sweep.driver",
    # sail_pilot core (waypoints, guidance, control, scheduler)
    "sail_pilot",
    "sail_pilot.errors",
    "sail_pilot.validation",
    "sail_pilot.config",
    "sail_pilot.events",
    "sail_pilot.modes",
    "sail_pilot.stages",
    "sail_pilot.guidance_stage",
    "sail_pilot.waypoints",
    "sail_pilot.scheduler",
    "sail_pilot.polar",
    "sail_pilot.wind_estimator",
    "sail_pilot.heading_controller",
    "sail_pilot.sail_controller",
    "sail_pilot.sail_set",
    "sail_pilot.reef",
    "sail_pilot.guidance",
    "sail_pilot.guidance.base",
    "sail_pilot.guidance.alves",
    "sail_pilot.guidance.sealeon",
    "sail_pilot.guidance.layline",
    "sail_pilot.holding",
    "sail_pilot.overshoot",
    "sail_pilot.irons",
    "sail_pilot.maneuver",
    "sail_pilot.pilot",
    # sail_bringup.bag: bag format logic, reader, recover, info, plots (only the two nodes import rclpy)
    "sail_bringup.bag.errors",
    "sail_bringup.bag.qos",
    "sail_bringup.bag.mcapfile",
    "sail_bringup.bag.writer",
    "sail_bringup.bag.reader",
    "sail_bringup.bag.recover",
    "sail_bringup.bag.info",
    "sail_bringup.bag.selection",
    "sail_bringup.bag.pacing",
    "sail_bringup.bag.options",
    "sail_bringup.bag.plotdata",
    "sail_bringup.bag.plot",
    "sail_bringup.cli.bag",
    "sail_bringup.bag.discovery",
    "sail_bringup.bag.typedefs",
    # sail_bringup live view: scene core, marker conversion, the Foxglove server wrapper (the nodes use rclpy)
    "sail_bringup.viz.geometry",
    "sail_bringup.viz.scene",
    "sail_bringup.viz.markers",
    "sail_bringup.live.server",
    "sail_bringup.live.calls",
    "sail_bringup.graph.live",
    # sail_sim physics and environment core
    "sail_sim.errors",
    "sail_sim.boat",
    "sail_sim.wing",
    "sail_sim.hull",
    "sail_sim.sail",
    "sail_sim.heel",
    "sail_sim.waves",
    "sail_sim.wind",
    "sail_sim.current",
    "sail_sim.environment",
    "sail_sim.model",
    "sail_sim.params",
    "sail_sim.integrator",
    "sail_sim.forces",
    "sail_sim.simulator",
    "sail_sim.kernel_cache",
    "sail_sim.pacing",
    # sail_drivers: serial bridge, NMEA driver and virtual MCU cores (the nodes are the only rclpy users)
    "sail_drivers.bridge.link",
    "sail_drivers.bridge.ptylink",
    "sail_drivers.bridge.protocol",
    "sail_drivers.bridge.bridge",
    "sail_drivers.bridge.params",
    "sail_drivers.driver.core",
    "sail_drivers.driver.replay",
    "sail_drivers.driver.params",
    "sail_drivers.driver.messages",
    "sail_drivers.mcu.clock",
    "sail_drivers.mcu.csvlog",
    "sail_drivers.mcu.watchdog",
    "sail_drivers.mcu.ports",
    "sail_drivers.mcu.core",
    # sail_bringup in-process engine
    "sail_bringup.engine",
    "sail_bringup.engine.registry",
    "sail_bringup.engine.inprocess",
    "sail_bringup.engine.world",
    "sail_bringup.engine.ports",
    "sail_bringup.engine.outputs",
    "sail_bringup.engine.metrics",
    "sail_bringup.engine.plots",
    # sail_sim VPP
    "sail_sim.vpp",
    "sail_sim.vpp.errors",
    "sail_sim.vpp.grid",
    "sail_sim.vpp.balance",
    "sail_sim.vpp.newton",
    "sail_sim.vpp.sheet_search",
    "sail_sim.vpp.result",
    "sail_sim.vpp.equilibrium",
    "sail_sim.vpp.steady",
    "sail_sim.vpp.simulation",
    "sail_sim.vpp.compare",
    "sail_sim.vpp.output",
    "sail_sim.vpp.plot",
]


@pytest.mark.parametrize("module", CORE_MODULES)
def test_core_module_does_not_import_rclpy(module: str) -> None:
    code = (
        f"import sys, importlib; importlib.import_module({module!r}); "
        "bad = sorted(m for m in sys.modules if m == 'rclpy' or m.startswith('rclpy.')); "
        "print(','.join(bad)); sys.exit(1 if bad else 0)"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, f"{module} imports rclpy: {res.stdout.strip()} {res.stderr.strip()[-500:]}"


def test_the_check_can_fail() -> None:
    """The probe really detects rclpy: sail_msgs_py.rosutil's ros_session imports it when used."""
    code = (
        "import sys; from sail_msgs_py.topics import SENSOR_QOS; SENSOR_QOS.to_rclpy(); "
        "sys.exit(0 if 'rclpy' in sys.modules else 1)"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr[-500:]
