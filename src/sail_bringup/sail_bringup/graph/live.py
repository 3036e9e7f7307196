"""The live view as a node of the graph: ``sailbot run --live`` and ``sailbot bag play --live``.

:func:`live_spec` is the ``foxglove_node`` spec (server on ``host:port``,
the scene drawn with the mission's boat and mark radii); :func:`live_url` is
what the CLI prints. No rclpy import.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from sail_bringup.graph.registry import NODES
from sail_bringup.launch import OBSERVER_NICE, NodeSpec
from sail_bringup.live.server import DEFAULT_HOST
from sail_msgs_py.params import validate

LIVE_NODE = "foxglove_node"
LAYOUT = "config/foxglove/sailbot.json"


def live_spec(port: int, host: str = DEFAULT_HOST, world: Any = None, namespace: str = "") -> NodeSpec:
    """The ``foxglove_node`` of a graph; ``world`` (a mission's :class:`~sail_bringup.engine.world.World`)
    gives the scene its boat and mark radii."""
    values: dict[str, Any] = {"host": host, "port": int(port)}
    if world is not None:
        m = world.mission
        values["boat"] = str(Path(m.boat).resolve()) if Path(m.boat).is_file() else str(m.boat)
        if m.waypoints:
            values["waypoint_radii_m"] = [float(w.radius_m) for w in m.waypoints]
    info = NODES[LIVE_NODE]
    checked = validate(info.specs(), values, where=LIVE_NODE)
    return NodeSpec(LIVE_NODE, info.module, checked, package=info.package, executable=info.name,
                    namespace=namespace, nice=OBSERVER_NICE, sim_time=False)  # it reads /clock itself


def live_url(port: int, host: str = DEFAULT_HOST) -> str:
    """The line the CLI prints: where to point Foxglove, and the layout to import."""
    return (f"live view: ws://{host}:{port}  (Foxglove: Open connection > Foxglove WebSocket; "
            f"import the layout {LAYOUT} once)")


def live_ros_args(port: int, host: str = DEFAULT_HOST, scene: bool = True, sim_time: bool = True) -> list[str]:
    """``--ros-args`` of a ``foxglove_node`` started by hand (``sailbot live``, ``sailbot bag play --live``);
    ``sim_time``: it follows ``/clock`` (read by the node itself: ``use_sim_time`` stays false)."""
    return ["--ros-args", "-p", f"port:={int(port)}", "-p", f"host:={host}", "-p", f"scene:={str(scene).lower()}",
            "-p", f"sim_time:={str(sim_time).lower()}"]


def start_live_process(group: Any, port: int, scene: bool = True, sim_time: bool = True,
                       timeout_s: float = 60.0) -> Any:
    """Start ``foxglove_node`` in its own process (in ``group``, a ProcessGroup, which logs it to its
    ``log_dir``) and wait until it serves; a BringupError with its last log lines if it does not."""
    from sail_bringup.errors import BringupError
    from sail_msgs_py.rosutil import READY_PATTERN

    proc = group.start_python(LIVE_NODE, NODES[LIVE_NODE].module,
                              live_ros_args(port, scene=scene, sim_time=sim_time), nice=OBSERVER_NICE)
    try:
        proc.wait_for_log(READY_PATTERN, timeout_s)
    except Exception:
        tail = "\n".join(f"    {line}" for line in proc.tail(8))
        raise BringupError(f"{LIVE_NODE} did not start on port {port}; its log ({proc.log_path}):\n{tail}") from None
    return proc
