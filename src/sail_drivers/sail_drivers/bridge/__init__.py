"""The serial bridge between the ROS graph and a microcontroller (real or virtual), and pty cables.

- :mod:`~sail_drivers.bridge.link`: ``SerialLink`` (open by path or URL, reconnect with backoff)
  and ``LinkReader`` (a reading thread);
- :mod:`~sail_drivers.bridge.protocol`: ``BridgeProtocol`` (readings -> sentences, MCU bytes ->
  commands, command timeout), pure;
- :mod:`~sail_drivers.bridge.bridge`: ``SerialBridge`` (three links + protocol + status), no rclpy;
- :mod:`~sail_drivers.bridge.ptylink`: ``PtyEnd`` and ``PtyCable`` (virtual serial cables);
- :mod:`~sail_drivers.bridge.node`: ``serial_bridge_node`` (the thin rclpy adapter).
"""
