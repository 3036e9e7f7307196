"""The sensor-emulator nodes: gps_node, wind_vane_node, imu_node and water_speed_node.

Each subscribes to the simulator's ground truth (``/sim/odom``, and
``/sim/true_wind`` for the wind vane, ``/sim/current`` for the log, ``/sim/accel``
for the IMU), turns it into the emulators' truth with the builder the in-process
engine uses too (:func:`sail_sim.sensors.truth.truth_from_odometry`), gives it
to its emulator core from ``sail_sim.sensors`` (which decides, on the
simulation clock, when a reading is due, adds noise, latency and dropouts), and
publishes what comes out on the contract topic with the sensor-data QoS.
Odometry arrives serialized: a sensor slower than the odometry decodes only
the messages at which a reading is due (:mod:`sail_msgs_py.cdr` reads the
stamp), and decodes them with :mod:`sail_msgs_py.wire` (the fields it uses, not
a whole rclpy message); the truth vectors arrive serialized too, are paired
with the odometry by stamp (DDS does not order messages across topics; in
lock-step a reading waits for the vectors of its step) and are decoded only when
a reading uses them; the IMU's readings go out as the bytes of
:func:`sail_msgs_py.wire.imu_cdr`. Parameters: ``sensor_params.py``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rclpy.node import Node

from sail_msgs_py import msgconv, topics, wire
from sail_msgs_py.cdr import header_stamp_s
from sail_msgs_py.errors import CdrError
from sail_msgs_py.lockstep import SENSOR_TOL_S, ack_msg, next_step_k, step_index
from sail_msgs_py.params import declare_params
from sail_msgs_py.rosutil import spin_node
from sail_sim.nodes.sensor_params import core_config_dict, node_specs
from sail_sim.sensors.base import EPS_S
from sail_sim.sensors.suite import SensorSuite, SensorSuiteConfig
from sail_sim.sensors.truth import truth_from_odometry


@dataclass(frozen=True)
class SensorKind:
    """What distinguishes one emulator node from another."""

    key: str
    topics: tuple[topics.Topic, ...]
    frame_id: str
    to_msgs: Callable[[Any, str], list[Any]]
    emulator: Callable[[SensorSuite], Any]
    truth: tuple[str, ...] = ()
    """The ground-truth vectors it needs besides ``/sim/odom``: ``true_wind``, ``current`` and/or ``accel``."""


TRUTH_VECTORS: dict[str, topics.Topic] = {
    "true_wind": topics.SIM_TRUE_WIND,
    "current": topics.SIM_CURRENT,
    "accel": topics.SIM_ACCEL,
}
"""Ground-truth vector topics, by key (the others stay zero in the node's truth)."""

KINDS: dict[str, SensorKind] = {
    # velocity first, then the fix: a subscriber that pairs them on the fix sees this fix's velocity
    "gps": SensorKind("gps", (topics.GPS_VEL, topics.GPS_FIX), "gps",
                      lambda r, f: [msgconv.gps_vel_msg(r, f), msgconv.gps_fix_msg(r, f)], lambda s: s.gps),
    "wind_vane": SensorKind("wind_vane", (topics.WIND_APPARENT,), topics.FRAME_BASE_LINK,
                            lambda r, f: [msgconv.wind_msg(r, f)], lambda s: s.wind_vane, ("true_wind",)),
    "imu": SensorKind("imu", (topics.IMU_DATA,), topics.FRAME_BASE_LINK,
                      lambda r, f: [wire.imu_cdr(r, f)], lambda s: s.imu, ("accel",)),
    "water_speed": SensorKind("water_speed", (topics.SPEED_WATER,), topics.FRAME_BASE_LINK,
                              lambda r, f: [msgconv.water_speed_msg(r, f)], lambda s: s.water_speed,
                              ("current",)),
}


class SensorEmulatorNode(Node):
    """One emulated sensor, driven by the simulator's ground truth (see the module docstring)."""

    def __init__(self, kind: SensorKind) -> None:
        super().__init__(f"{kind.key}_node")
        self.kind = kind
        values = declare_params(self, node_specs(kind.key))
        suite_cfg = SensorSuiteConfig.from_dict({kind.key: core_config_dict(kind.key, values)},
                                                where=f"{self.get_fully_qualified_name()} parameters")
        suite = SensorSuite(suite_cfg, float(values.get("origin_lat_deg", 0.0)),
                            float(values.get("origin_lon_deg", 0.0)), int(values["seed"]), int(values["boat_index"]))
        self.emulator = kind.emulator(suite)
        self.frame_id = str(values["frame_id"]) or kind.frame_id
        self.lockstep_dt_s = float(values["lockstep_dt_s"]) if bool(values["lockstep"]) else None
        self.vectors: dict[str, tuple[float, float]] = dict.fromkeys(TRUTH_VECTORS, (0.0, 0.0))
        self._vector_bytes: dict[str, dict[float, bytes]] = {key: {} for key in kind.truth}
        """The last serialized truth vectors of each topic, by stamp (s): a reading pairs the odometry of t with
        the vectors of t (DDS does not order messages across topics); decoded only when a reading uses them."""
        self._pending: bytes | None = None
        """Lock-step: an odometry message a reading is due on, waiting for the vectors of its stamp."""
        self.undecodable = 0
        self.pubs = [self.create_publisher(t.msg_class(), t.relative, t.qos.to_rclpy()) for t in kind.topics]
        self.published = 0
        self.odom_used = 0
        self.odom_skipped = 0
        sim = topics.SIM_ODOM
        self._odom_type = sim.msg_class()
        self.create_subscription(self._odom_type, sim.relative, self._on_odom_bytes, sim.qos.to_rclpy(), raw=True)
        if self.lockstep_dt_s is not None:
            a = topics.SIM_STEP_ACK
            self.pub_ack = self.create_publisher(a.msg_class(), a.relative, a.qos.to_rclpy())
        for key in kind.truth:  # only what this sensor reads: every subscription costs a callback per message
            t = TRUTH_VECTORS[key]
            self.create_subscription(t.msg_class(), t.relative, self._vector_setter(key), t.qos.to_rclpy(), raw=True)

    def _vector_setter(self, key: str) -> Callable[[bytes], None]:
        kept = self._vector_bytes[key]

        def keep(data: bytes) -> None:
            try:
                kept[header_stamp_s(data)] = data
            except CdrError:
                self._undecodable(key)
                return
            while len(kept) > VECTORS_KEPT:
                del kept[min(kept)]
            if self._pending is not None:
                self._on_odom_bytes(self._pending)
        return keep

    def _read_vectors(self, t_s: float) -> dict[str, tuple[float, float]]:
        """The truth vectors of stamp ``t_s`` (where one has not come: the latest one before it, if any)."""
        for key, kept in self._vector_bytes.items():
            data = kept.get(t_s)
            if data is None:
                before = [k for k in kept if k <= t_s]
                if not before:
                    continue
                data = kept[max(before)]
            try:
                _, v = wire.accel_from_cdr(data) if key == "accel" else wire.vector3_from_cdr(data)
            except CdrError:
                self._undecodable(key)
                continue
            self.vectors[key] = (v[0], v[1])
        return self.vectors

    def _on_odom_bytes(self, data: bytes) -> None:
        """Decode the odometry only when the emulator will use it (its stamp is read from the bytes). In
        lock-step, a reading waits until the truth vectors of its stamp are in (sim_node sends every vector
        of every step, first, but DDS does not order topics), so that both engines see the same truth."""
        try:
            t_s = header_stamp_s(data)
        except CdrError:
            self._undecodable("odom")
            return
        if t_s < self.emulator.next_event_s() - EPS_S:
            self.odom_skipped += 1
        elif self.lockstep_dt_s is not None and any(t_s not in kept for kept in self._vector_bytes.values()):
            self._pending = data  # handled when the last vector of t_s comes
            return
        else:
            self._pending = None
            try:
                odom = wire.odometry_from_cdr(data)
            except CdrError:
                self._undecodable("odom")
                return
            self._on_odom(odom)
        if self.lockstep_dt_s is not None:  # handled (read or skipped): acknowledge, with the next step needed
            dt = self.lockstep_dt_s
            nxt = next_step_k(self.emulator.next_event_s(), dt, step_index(t_s, dt), SENSOR_TOL_S)
            self.pub_ack.publish(ack_msg(t_s, nxt, dt, self.get_name()))

    def _undecodable(self, what: str) -> None:
        """Count a message that sail_msgs_py.wire cannot decode (another encapsulation); warn on the first."""
        self.undecodable += 1
        if self.undecodable == 1:
            self.get_logger().warning(f"cannot decode a {what} message (not XCDR1 CDR); it and any like it are "
                                      "skipped and counted")

    def _on_odom(self, odom: msgconv.OdomState) -> float:
        """Sample the emulator on one odometry message; returns its stamp, s."""
        v = self._read_vectors(odom.t_s)
        truth = truth_from_odometry(odom, v["accel"], v["true_wind"], v["current"])
        self.odom_used += 1
        reading = self.emulator.sample(truth)
        if reading is not None:
            for pub, m in zip(self.pubs, self.kind.to_msgs(reading, self.frame_id), strict=True):
                pub.publish(m)
            self.published += 1
        return truth.t_s

    def close(self) -> None:
        print(f"{self.get_name()}: {self.published} readings published; {self.odom_used} odometry messages "
              f"used, {self.odom_skipped} skipped (no reading due), {self.undecodable} undecodable", flush=True)


VECTORS_KEPT = 16
"""Serialized truth vectors kept per topic (the latest stamps): enough for an odometry to find its own."""


def run_kind(key: str, args: list[str] | None = None) -> int:
    """Run the emulator node of sensor ``key`` (one of :data:`KINDS`)."""
    return spin_node(lambda: SensorEmulatorNode(KINDS[key]), args)
