"""The live view end to end: ``sailbot run --live`` against a real Foxglove protocol client.

A real graph run (every node its own process over DDS) with ``foxglove_node``;
the client (``websockets``, subprotocol foxglove.sdk.v1, see
``foxglove_client.py``) subscribes to /gps/fix, /cmd/rudder, /viz/scene and
/pilot/status, decodes the CDR with rosbags, and the run's bag is the
reference: the fixes equal the bag's (stamps, lat/lon) and the hull marker's
pose equals /sim/odom at the marker's stamp. The client also publishes a new
mission (the pilot takes it), calls /sim/pause, reads and sets a parameter,
and sends malformed messages (the server answers with a status and goes on).
A second client connects, subscribes to everything and never reads; the run
misses no pilot period at --rtf 20 (``summary.json``: ``engine_details.overruns``).
"""

from __future__ import annotations

import asyncio
import json
import struct
import sys
from pathlib import Path
from typing import Any

import pytest
from rosbags.highlevel import AnyReader

from sail_msgs_py.procs import ProcessGroup

sys.path.insert(0, str(Path(__file__).parent))
from foxglove_client import TYPESTORE, FoxgloveClient, free_port

pytestmark = pytest.mark.ros
NEW_MARK = (-150.0, 90.0)



def path_cdr(marks: list[tuple[float, float]]) -> bytes:
    T = TYPESTORE.types
    hdr = T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=0, nanosec=0), frame_id="map")
    poses = [T["geometry_msgs/msg/PoseStamped"](header=hdr, pose=T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=e, y=n, z=0.0),
        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))) for e, n in marks]
    return bytes(TYPESTORE.serialize_cdr(T["nav_msgs/msg/Path"](header=hdr, poses=poses), "nav_msgs/msg/Path"))


def guidance_kv(msg: Any) -> dict[str, str]:
    for st in msg.status:
        if st.name == "guidance":
            return {kv.key: kv.value for kv in st.values}
    return {}


def stamp_ns(h: Any) -> int:
    return int(h.stamp.sec) * 10**9 + int(h.stamp.nanosec)


async def session(url: str) -> dict[str, Any]:
    c, idle = FoxgloveClient(url), FoxgloveClient(url)
    await c.connect(120.0)
    await idle.connect(10.0)
    want = ("/gps/fix", "/cmd/rudder", "/viz/scene", "/pilot/status")
    assert await c.pump_until(lambda: all(t in c.channels for t in want) and "/sim/pause" in c.services, 60.0), \
        f"advertised: {sorted(c.channels)}, services {sorted(c.services)}"
    for t in want:
        assert c.channels[t]["encoding"] == "cdr" and c.channels[t]["schemaEncoding"] == "ros2msg"
    await c.subscribe(*want)
    await idle.pump_until(lambda: all(t in idle.channels for t in want), 10.0)
    await idle.subscribe(*idle.channels)  # and never reads again
    assert await c.pump_until(lambda: len(c.received("/gps/fix")) >= 5 and len(c.received("/viz/scene")) >= 3
                              and c.received("/cmd/rudder") and c.times_ns, 60.0)

    # a new mission from the client: the pilot's status names the new mark
    await c.advertise(7, "/mission/waypoints", "nav_msgs/msg/Path")
    await c.publish(7, path_cdr([NEW_MARK]))
    n_before = len(c.received("/pilot/status"))

    def new_mark_seen() -> bool:
        kvs = [guidance_kv(m.decode()) for m in c.received("/pilot/status")[n_before:]]
        return any(kv.get("active_mark_east_m") == f"{NEW_MARK[0]:.3f}" for kv in kvs)

    assert await c.pump_until(new_mark_seen, 30.0), "the pilot never named the new mark"

    # the simulator's pause service, called from the client (a SetBool request: CDR header, one bool)
    for call_id, pause in ((1, True), (2, False)):
        await c.call_service("/sim/pause", call_id, b"\x00\x01\x00\x00" + bytes([pause]))
        assert await c.pump_until(lambda i=call_id: i in c.responses or c.failures, 20.0)
        assert not c.failures, c.failures
        r = c.responses[call_id]  # SetBool response: CDR header, bool success, pad, uint32 length, string
        ok, n = r[4], struct.unpack_from("<I", r, 8)[0]
        message = r[12:12 + n - 1].decode()
        assert ok == 1 and message.startswith("paused" if pause else "running"), (ok, message)

    # parameters: read one, set one, read it back
    await c.send_json({"op": "getParameters", "parameterNames": ["/sim_node.real_time_factor"], "id": "g1"})
    assert await c.pump_until(lambda: any(p.get("id") == "g1" for p in c.parameter_values), 20.0)
    got = next(p for p in c.parameter_values if p.get("id") == "g1")["parameters"]
    assert [(p["name"], float(p["value"])) for p in got] == [("/sim_node.real_time_factor", 20.0)]
    await c.send_json({"op": "setParameters", "id": "s1",
                       "parameters": [{"name": "/guidance_node.status_period_s", "value": 0.5}]})
    assert await c.pump_until(lambda: any(p.get("id") == "s1" for p in c.parameter_values), 20.0)
    got = next(p for p in c.parameter_values if p.get("id") == "s1")["parameters"]
    assert [(p["name"], float(p["value"])) for p in got] == [("/guidance_node.status_period_s", 0.5)]

    # malformed client messages: each answered with a status, and the data keeps coming
    n_status = len(c.statuses)
    await c.send_json({"op": "noSuchOp"})
    await c.publish(4242, b"\x00\x01\x00\x00abcd")  # a channel id never advertised
    await c.advertise(8, "/cmd/rudder", "std_msgs/msg/Float64")  # not a writable topic
    await c.publish(7, b"\x00\x01\x00\x00" + b"\x00" * 8)  # a Float64's CDR on the Path channel
    assert await c.pump_until(lambda: len(c.statuses) >= n_status + 4, 20.0), c.statuses[n_status:]
    texts = " | ".join(s["message"] for s in c.statuses[n_status:])
    for part in ("noSuchOp", "4242", "/cmd/rudder", "not a CDR nav_msgs/msg/Path"):
        assert part in texts, texts
    n_fix = len(c.received("/gps/fix"))
    assert await c.pump_until(lambda: len(c.received("/gps/fix")) > n_fix + 2, 30.0), "the server stopped"
    await c.close()
    await idle.close()
    return {"client": c}


@pytest.mark.solo  # asserts no missed pilot period: run alone, not beside another test's graph
def test_live_view_end_to_end(node_procs: ProcessGroup, tmp_path: Path) -> None:
    port = free_port()
    out = tmp_path / "run"
    run = node_procs.start_python("sailbot_run", "sail_bringup.cli.main", [
        "run", "default", "--live", "--live-port", str(port), "--out", str(out), "--rtf", "20", "--realtime",
        "--no-progress", "--no-plots", "--full-duration", "--set", "duration_s=900"])
    run.wait_for_log(r"live view: ws://127\.0\.0\.1:\d+", 30)
    c = asyncio.run(session(f"ws://127.0.0.1:{port}"))["client"]
    assert run.wait(300) == 0, run.tail(30)
    log = (out / "logs" / "foxglove_node.log").read_text()
    assert "slow-client outbox-full reports" in log and "refused" in log
    # the client that never reads cost the graph no pilot period (nor the simulator its pace) at --rtf 20, with
    # the timed nodes at SCHED_FIFO where the machine permits it (root in CI), as the README's live-view figure
    # is measured: at normal priority a node of the 10-process graph on 2 cores was once not served for 30 ms
    details = json.loads((out / "summary.json").read_text())["engine_details"]
    assert details["realtime"]["dropped"] == [], details["realtime"]
    overruns = details["overruns"]
    assert set(overruns) == {"sim_node", "guidance_node", "heading_controller_node"}, overruns
    assert all(n == 0 for n in overruns.values()), overruns

    with AnyReader([out / "bag"], default_typestore=TYPESTORE) as bag:
        fixes: dict[int, tuple[float, float]] = {}
        odom: dict[int, Any] = {}
        for conn, _, raw in bag.messages([x for x in bag.connections if x.topic in ("/gps/fix", "/sim/odom")]):
            m = bag.deserialize(raw, conn.msgtype)
            if conn.topic == "/gps/fix":
                fixes[stamp_ns(m.header)] = (m.latitude, m.longitude)
            else:
                odom[stamp_ns(m.header)] = m.pose.pose
    live_fixes = [m.decode() for m in c.received("/gps/fix")]
    assert len(live_fixes) >= 5
    for f in live_fixes:
        assert fixes[stamp_ns(f.header)] == (f.latitude, f.longitude)
    scenes = [m.decode() for m in c.received("/viz/scene")]
    checked = 0
    for arr in scenes:
        hull = next(mk for mk in arr.markers if mk.ns == "hull")
        assert hull.header.frame_id == "map"
        truth = odom[stamp_ns(hull.header)]
        p, q = hull.pose.position, hull.pose.orientation
        assert (p.x, p.y, p.z) == (truth.position.x, truth.position.y, truth.position.z)
        assert (q.x, q.y, q.z, q.w) == (truth.orientation.x, truth.orientation.y, truth.orientation.z,
                                        truth.orientation.w)
        checked += 1
    assert checked >= 3
    rudder = [m.decode().data for m in c.received("/cmd/rudder")]
    assert rudder and all(abs(r) < 1.6 for r in rudder)


async def attach_session(url: str) -> FoxgloveClient:
    c = FoxgloveClient(url)
    await c.connect(90.0)
    await c.watch({"/sim/odom": 3, "/viz/scene": 2}, min_times=5)
    await c.send_json({"op": "getParameters", "parameterNames": [], "id": "all"})
    assert await c.pump_until(lambda: any(p.get("id") == "all" for p in c.parameter_values), 30.0)
    await c.close()
    return c


def test_sailbot_live_attaches_to_a_running_graph(node_procs: ProcessGroup, repo_root: Path) -> None:
    sim = node_procs.start_python("sim_node", "sail_sim.nodes.sim_node", [
        "--ros-args", "--params-file", str(repo_root / "config" / "nodes" / "sim_node.yaml")])
    # a hang guard, not a timing bound: on a clean clone sim_node first compiles its numba kernels
    sim.wait_for_log(r"node ready", 300)
    port = free_port()
    live = node_procs.start_python("live", "sail_bringup.cli.main", ["live", "--port", str(port)])
    live.wait_for_log(r"live view: ws://127\.0\.0\.1:\d+", 30)
    c = asyncio.run(attach_session(f"ws://127.0.0.1:{port}"))
    assert c.times_ns == sorted(c.times_ns) and c.times_ns[-1] > c.times_ns[0]  # the simulated clock runs
    odom = [m.decode() for m in c.received("/sim/odom")]
    assert odom and all(o.header.frame_id == "map" for o in odom)
    params = {p["name"]: p.get("value") for p in next(p for p in c.parameter_values if p.get("id") == "all")
              ["parameters"]}
    assert "/sim_node.real_time_factor" in params and "/sim_node.dt_s" in params
    assert not any(name.startswith("/foxglove_node.") for name in params)  # its own are not offered
