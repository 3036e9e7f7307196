"""nmea_driver_node: publishes a real boat's NMEA 0183 instruments on the contract topics.

It reads a serial port (``port``, ``baud``; reconnecting with backoff when the device goes
away) or replays a capture file (``replay_file`` at ``replay_rate`` times its own timing, or
at ``replay_lines_per_s``). The logic is :class:`~sail_drivers.driver.core.NmeaDriver`; this
node only runs the reader thread and publishes. Bad input is counted (logged every
``stats_period_s``) and skipped; it never stops the node.
"""

from __future__ import annotations

import sys
import threading

from rclpy.node import Node

from sail_drivers.bridge.link import LinkReader, SerialLink
from sail_drivers.driver.core import NmeaDriver, Output
from sail_drivers.driver.messages import PUBLISHED_TOPICS, Frames, to_messages
from sail_drivers.driver.params import driver_config, driver_specs
from sail_drivers.driver.replay import Replayer, load_capture
from sail_drivers.errors import SailDriversError
from sail_msgs_py.params import ParameterError, declare_params
from sail_msgs_py.rosutil import spin_node


class NmeaDriverNode(Node):
    """See the module docstring."""

    def __init__(self) -> None:
        super().__init__("nmea_driver_node")
        where = self.get_fully_qualified_name()
        v = declare_params(self, driver_specs())
        self.driver = NmeaDriver(driver_config(v))
        self.frames = Frames(str(v["gps_frame_id"]), str(v["frame_id"]))
        self.stamp_capture = v["stamp_source"] == "capture"
        self.pubs = {t.name: self.create_publisher(t.msg_class(), t.relative, t.qos.to_rclpy())
                     for t in PUBLISHED_TOPICS}
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self.reader: LinkReader | None = None
        self.replay_thread: threading.Thread | None = None
        if v["replay_file"]:
            try:
                lines = load_capture(str(v["replay_file"]))
            except SailDriversError as err:
                raise ParameterError(f"{where}: parameter 'replay_file': {err}") from None
            self.replayer = Replayer(lines, rate=float(v["replay_rate"]), lines_per_s=float(v["replay_lines_per_s"]),
                                     loop=bool(v["replay_loop"]), sleep=self._stop.wait)
            self.replay_delay_s = float(v["replay_delay_s"])
            self.replay_exit = bool(v["replay_exit_at_end"])
            self.replay_thread = threading.Thread(target=self._replay, name="replay", daemon=True)
            self.replay_thread.start()
            self.get_logger().info(f"replaying {v['replay_file']} ({len(lines)} lines)")
        else:
            if self.stamp_capture:
                raise ParameterError(f"{where}: parameter 'stamp_source' = 'capture' needs 'replay_file'")
            try:
                link = SerialLink("instruments", str(v["port"]), int(v["baud"]), on_event=self.get_logger().info)
            except SailDriversError as err:
                raise ParameterError(f"{where}: {err}") from None
            self.reader = LinkReader(link, self._on_bytes,
                                     lambda e: self.get_logger().error(f"handler error: {e}")).start()
            self.get_logger().info(f"reading {v['port']} at {v['baud']} baud")
        if float(v["stats_period_s"]) > 0.0:
            self.create_timer(float(v["stats_period_s"]), self._log_stats)

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_bytes(self, data: bytes, stamp_s: float | None = None) -> None:
        with self._lock:
            outs = self.driver.feed(data, self._now_s() if stamp_s is None else stamp_s)
        self._publish(outs)

    def _publish(self, outs: list[Output]) -> None:
        for o in outs:
            for topic, msg in to_messages(o, self.frames):
                self.pubs[topic.name].publish(msg)

    def _replay(self) -> None:
        if self._stop.wait(self.replay_delay_s):
            return
        for line in self.replayer:
            if self._stop.is_set():
                return
            self._on_bytes(line.text.encode("latin-1") + b"\r\n", line.t_s if self.stamp_capture else None)
        with self._lock:
            self.driver.stream.flush()
        self.get_logger().info(f"replay finished: {self._stats_text()}")
        if self.replay_exit:
            import rclpy

            rclpy.try_shutdown()  # spin_node then returns 0

    def _stats_text(self) -> str:
        with self._lock:
            st = self.driver.stats()
        return ", ".join(f"{k}={v}" for k, v in st.items())

    def _log_stats(self) -> None:
        self.get_logger().info(f"sentences: {self._stats_text()}")

    def close(self) -> None:
        self._stop.set()
        if self.reader is not None:
            self.reader.stop()
        if self.replay_thread is not None:
            self.replay_thread.join(2.0)


def main(args: list[str] | None = None) -> None:
    sys.exit(spin_node(NmeaDriverNode, args))


if __name__ == "__main__":
    main()

