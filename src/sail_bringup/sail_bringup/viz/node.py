"""``viz_node``: the scene (:mod:`sail_bringup.viz.scene`) as ``visualization_msgs/MarkerArray`` on ``/viz/scene``.

:class:`SceneAdapter` attaches to any rclpy node (``foxglove_node`` hosts one
by default; ``viz_node`` is one on its own, for RViz2 without the live view).
It keeps the latest ground truth as serialized bytes (``/sim/odom``,
``/sim/joint_states``, ``/sim/true_wind``, ``/sim/current``), the marks
(``/mission/waypoints``), the active mark (guidance's ``/pilot/status``) and
the desired heading, and every ``scene_period_s`` of wall time (5 Hz by
default, at any real-time factor) it deserializes the latest state and
publishes the scene in frame ``map``, stamped with the odometry's stamp (the
hull marker's pose is the ``/sim/odom`` pose of that stamp), and the figures
the layout plots: ``/viz/sog``, ``/viz/vmg`` (to the active mark) and
``/viz/heading`` (ground truth). The track is sampled every
``track_period_s`` of simulated time.
"""

from __future__ import annotations

import math
import sys
from typing import Any

from sail_bringup.engine.plots import Decimator
from sail_bringup.viz.markers import marker_array
from sail_bringup.viz.scene import BoatShape, SceneState, build_scene
from sail_msgs_py import msgconv, topics
from sail_msgs_py.cdr import header_stamp_s
from sail_msgs_py.errors import CdrError
from sail_msgs_py.params import ParamSpec

VIZ_SCENE = topics.VIZ_SCENE
RAW_TOPICS = (topics.SIM_ODOM, topics.SIM_JOINT_STATES, topics.SIM_TRUE_WIND, topics.SIM_CURRENT,
              topics.PILOT_DESIRED_HEADING)
"""What the scene keeps as serialized bytes (the latest message of each, decoded when a scene is drawn)."""
SCENE_TOPICS = (*RAW_TOPICS, topics.MISSION_WAYPOINTS, topics.PILOT_STATUS)
"""Every topic the scene reads; the marks and guidance's status are decoded as they come (several nodes
publish a status: the latest one is not always guidance's)."""
SCENE_SPECS = [
    ParamSpec("scene_period_s", 0.2, "wall time between /viz/scene arrays (5 Hz at any real-time factor)", "s",
              0.02, 60.0),
    ParamSpec("track_period_s", 1.0, "simulated time between two points of the drawn track", "s", 0.01, 3600.0),
    ParamSpec("track_max_points", 5000, "most track points kept (older ones are thinned out)", "", 10, 1000000),
    ParamSpec("boat", "", "boat preset or file whose dimensions the hull is drawn with (empty: a 7.8 m boat)"),
    ParamSpec("waypoint_radii_m", [25.0], "radius of each mark drawn (one value applies to all)", "m", 0.1, 1e5),
    ParamSpec("beat_twa_rad", math.radians(45.0), "beat angle of the drawn upwind laylines", "rad", 0.1, 1.5),
    ParamSpec("run_twa_rad", math.radians(165.0), "run angle of the drawn downwind laylines", "rad", 1.6, 3.1),
]


def boat_shape(boat: str) -> BoatShape:
    """The picture's dimensions of a boat preset or file ("" = the default shape)."""
    if not boat:
        return BoatShape()
    from sail_sim.boat import load_boat

    b = load_boat(boat)
    mast_h = max(1.0, 3.0 * b.sail.arm_m)  # a triangle's centre of effort sits at a third of its height
    return BoatShape(length_m=b.hull.loa_m, beam_m=b.hull.beam_m, mast_x_m=b.sail.x_m + 0.1 * b.hull.loa_m,
                     mast_height_m=mast_h, boom_length_m=max(0.2, 2.0 * b.sail.area_m2 / mast_h),
                     rudder_x_m=b.rudder.x_m,
                     rudder_length_m=max(0.05, math.sqrt(b.rudder.area_m2 / max(b.rudder.aspect_ratio, 0.1))))


class SceneAdapter:
    """See the module docstring; ``values`` are the node's :data:`SCENE_SPECS` values."""

    def __init__(self, node: Any, values: dict[str, Any], subscribe: bool = True) -> None:
        """``subscribe`` False: the host node subscribes to :data:`SCENE_TOPICS` (raw) itself and passes
        each message to :meth:`feed` (``foxglove_node`` does, so each message crosses DDS once)."""
        from rclpy.clock import Clock, ClockType

        self.node = node
        self.shape = boat_shape(str(values["boat"]))
        self.radii = [float(r) for r in values["waypoint_radii_m"]]
        self.track_period_s = float(values["track_period_s"])
        self.beat, self.run = float(values["beat_twa_rad"]), float(values["run_twa_rad"])
        self.track = Decimator(("east_m", "north_m"), int(values["track_max_points"]))
        self._next_track_s = -math.inf
        self.latest: dict[str, bytes] = {}
        self.marks: list[tuple[float, float]] = []
        self.active_index: int | None = None
        self.published = 0
        self._decoded: dict[str, tuple[topics.Topic, Any]] = {
            topics.MISSION_WAYPOINTS.name: (topics.MISSION_WAYPOINTS, self._on_marks),
            topics.PILOT_STATUS.name: (topics.PILOT_STATUS, self._on_status)}
        self.pub = node.create_publisher(VIZ_SCENE.msg_class(), VIZ_SCENE.relative, VIZ_SCENE.qos.to_rclpy())
        self.pub_figures = {t.name: node.create_publisher(t.msg_class(), t.relative, t.qos.to_rclpy())
                            for t in (topics.VIZ_SOG, topics.VIZ_VMG, topics.VIZ_HEADING)}

        if subscribe:
            for t in SCENE_TOPICS:
                node.create_subscription(t.msg_class(), t.relative, lambda d, n=t.name: self.feed(n, d),
                                         t.qos.to_rclpy(), raw=True)
        node.create_timer(float(values["scene_period_s"]), self.publish,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))

    def feed(self, topic: str, data: bytes) -> None:
        """One serialized message of a :data:`SCENE_TOPICS` topic (by its contract name)."""
        if topic == topics.SIM_ODOM.name:
            self._on_odom(data)
        elif topic in self._decoded:
            from rclpy.serialization import deserialize_message

            t, handle = self._decoded[topic]
            handle(deserialize_message(data, t.msg_class()))
        else:
            self.latest[topic] = data

    def _on_odom(self, data: bytes) -> None:
        self.latest[topics.SIM_ODOM.name] = data
        try:
            if header_stamp_s(data) < self._next_track_s:
                return
        except CdrError:
            pass
        from rclpy.serialization import deserialize_message

        m = deserialize_message(data, topics.SIM_ODOM.msg_class())
        self._next_track_s = msgconv.stamp_to_s(m.header.stamp) + self.track_period_s
        self.track.add(float(m.pose.pose.position.x), float(m.pose.pose.position.y))

    def _on_marks(self, msg: Any) -> None:
        self.marks = msgconv.marks_from_path(msg)

    def _on_status(self, msg: Any) -> None:
        for st in msg.status:
            if st.name == "guidance":
                kv = {v.key: v.value for v in st.values}
                try:
                    self.active_index = int(kv["active_index"])
                except (KeyError, ValueError):
                    self.active_index = None

    def state(self) -> SceneState | None:
        """The latest state (None before the first odometry)."""
        from rclpy.serialization import deserialize_message

        def latest(t: topics.Topic) -> Any:
            data = self.latest.get(t.name)
            return None if data is None else deserialize_message(data, t.msg_class())

        odom = latest(topics.SIM_ODOM)
        if odom is None:
            return None
        p, q, tw = odom.pose.pose.position, odom.pose.pose.orientation, odom.twist.twist
        pose = (p.x, p.y, p.z, q.x, q.y, q.z, q.w)
        state = SceneState(stamp_s=msgconv.stamp_to_s(odom.header.stamp), pose=pose)
        yaw = state.yaw_enu_rad
        vel = (math.cos(yaw) * tw.linear.x - math.sin(yaw) * tw.linear.y,
               math.sin(yaw) * tw.linear.x + math.cos(yaw) * tw.linear.y)
        desired = latest(topics.PILOT_DESIRED_HEADING)
        joints = latest(topics.SIM_JOINT_STATES)
        ang = dict(zip(joints.name, joints.position, strict=False)) if joints is not None else {}
        wind, cur = latest(topics.SIM_TRUE_WIND), latest(topics.SIM_CURRENT)
        r = self.radii * len(self.marks) if len(self.radii) == 1 else self.radii
        r = r if len(r) == len(self.marks) else [self.radii[0]] * len(self.marks)
        return SceneState(
            stamp_s=state.stamp_s, pose=pose, velocity_enu_mps=vel,
            sail_rad=ang.get(topics.JOINT_SAIL), rudder_rad=ang.get(topics.JOINT_RUDDER),
            true_wind_enu_mps=(wind.vector.x, wind.vector.y) if wind is not None else None,
            current_enu_mps=(cur.vector.x, cur.vector.y) if cur is not None else None,
            marks=[(e, n, r[i]) for i, (e, n) in enumerate(self.marks)], active_index=self.active_index,
            desired_yaw_enu_rad=float(desired.data) if desired is not None else None,
            track=list(zip(self.track.data["east_m"], self.track.data["north_m"], strict=True)),
            beat_twa_rad=self.beat, run_twa_rad=self.run,
        )

    def publish(self) -> None:
        state = self.state()
        if state is None:
            return
        from std_msgs.msg import Float64

        self.pub.publish(marker_array(build_scene(state, self.shape), state.stamp_s))
        for topic, value in ((topics.VIZ_SOG, state.sog_mps), (topics.VIZ_VMG, state.vmg_mps),
                             (topics.VIZ_HEADING, state.yaw_enu_rad)):
            if value is not None:
                self.pub_figures[topic.name].publish(Float64(data=float(value)))
        self.published += 1


def main(args: list[str] | None = None) -> None:
    from rclpy.node import Node

    from sail_msgs_py.params import declare_params
    from sail_msgs_py.rosutil import spin_node

    class VizNode(Node):
        def __init__(self) -> None:
            super().__init__("viz_node")
            self.scene = SceneAdapter(self, declare_params(self, SCENE_SPECS))

    sys.exit(spin_node(VizNode, args))


if __name__ == "__main__":
    main()
