"""Hardware in the loop for ``sailbot run``: the serial bridge and a real or virtual microcontroller.

``--hil virtual``: three pty cables (GPS UART, wind UART, compass link) are made
in the run folder (``hil/bridge_gps`` <-> ``hil/mcu_gps`` ...), the virtual
microcontroller (``sailbot mcu``) is started on one end, ``serial_bridge_node``
on the other, and the graph runs without its pilot nodes: the pilot is the
MCU, which sees only serial lines. Its clock is time-scaled to the simulation's
real-time factor.

``--hil gps=/dev/ttyUSB0,wind=/dev/ttyUSB1,compass=/dev/ttyUSB2``: a physical
microcontroller on those ports. It runs in real time, so the real-time factor
is forced to 1, and any other value is refused.

No rclpy import.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

from sail_bringup.errors import UsageError
from sail_bringup.graph.registry import NODES
from sail_bringup.launch import NodeSpec
from sail_msgs_py.params import validate

LINKS = ("gps", "wind", "compass")
BRIDGE = "serial_bridge_node"
MCU = "virtual_mcu"
MCU_READY = r"\bmcu ready\b"


@dataclass(frozen=True)
class HilSetup:
    """``physical_ports`` None: a virtual MCU on pty cables; else the device of each link."""

    physical_ports: Mapping[str, str] | None = None
    baud: int = 4800

    @property
    def virtual(self) -> bool:
        return self.physical_ports is None


def parse_hil(text: str, baud: int = 4800) -> HilSetup:
    """``virtual`` or ``gps=DEV,wind=DEV,compass=DEV`` (the ``--hil`` argument)."""
    if text.strip() == "virtual":
        return HilSetup(None, baud)
    ports: dict[str, str] = {}
    for item in filter(None, (x.strip() for x in text.split(","))):
        key, sep, dev = item.partition("=")
        if not sep or key not in LINKS or not dev:
            raise UsageError(f"--hil {text!r}: {item!r} is not LINK=DEVICE; allowed: 'virtual', or "
                             f"gps=DEV,wind=DEV,compass=DEV (links: {', '.join(LINKS)})")
        ports[key] = dev
    missing = [k for k in LINKS if k not in ports]
    if missing:
        raise UsageError(f"--hil {text!r}: no device for {', '.join(missing)}; give gps=, wind= and compass=")
    return HilSetup(ports, baud)


def hil_real_time_factor(setup: HilSetup, requested: float | None, default: float) -> float:
    """The real-time factor to run at: a physical MCU forces 1.0 and refuses anything else."""
    if setup.virtual:
        return default if requested is None else requested
    if requested not in (None, 1.0):
        raise UsageError(f"--rtf {requested:g} with a physical microcontroller: it runs in real time, so the "
                         "real-time factor must be 1 (omit --rtf or give --rtf 1)")
    return 1.0


@contextlib.contextmanager
def hil_links(setup: HilSetup, run_dir: Path) -> Iterator[tuple[dict[str, str], dict[str, str]]]:
    """``(bridge_ports, mcu_ports)``; for a virtual MCU, pty cables that live as long as the block."""
    if not setup.virtual:
        yield dict(setup.physical_ports or {}), {}
        return
    from sail_drivers.bridge.ptylink import PtyCable

    d = run_dir / "hil"
    d.mkdir(parents=True, exist_ok=True)
    cables = [PtyCable(d / f"bridge_{k}", d / f"mcu_{k}") for k in LINKS]
    try:
        yield ({k: str(d / f"bridge_{k}") for k in LINKS}, {k: str(d / f"mcu_{k}") for k in LINKS})
    finally:
        for c in cables:
            c.close()


def hil_specs(setup: HilSetup, bridge_ports: Mapping[str, str], mcu_ports: Mapping[str, str], mission_file: Path,
              origin: tuple[float, float], time_scale: float, run_dir: Path) -> list[NodeSpec]:
    """The bridge node, and (virtual) the MCU process."""
    info = NODES[BRIDGE]
    values: dict[str, object] = {"origin_lat_deg": origin[0], "origin_lon_deg": origin[1]}
    for k in LINKS:
        values[f"{k}_port"], values[f"{k}_baud"] = bridge_ports[k], setup.baud
    specs = [NodeSpec(BRIDGE, info.module, validate(info.specs(), values, where=BRIDGE), package=info.package,
                      executable=BRIDGE, realtime=True)]
    if setup.virtual:
        specs.append(NodeSpec(
            MCU, "sail_bringup.cli.main", {}, ros=False, ready_pattern=MCU_READY, realtime=True,
            extra_args=["mcu", "--gps-port", mcu_ports["gps"], "--wind-port", mcu_ports["wind"],
                        "--compass-port", mcu_ports["compass"], "--mission", str(mission_file),
                        "--time-scale", f"{time_scale:g}", "--baud", str(setup.baud),
                        "--log", str(run_dir / "mcu_log.csv")]))
    return specs
