"""nmea_driver_node for a real boat's instruments: serial or capture replay -> contract topics.

- :mod:`~sail_drivers.driver.core`: ``NmeaDriver`` (bytes/sentences -> readings), pure;
- :mod:`~sail_drivers.driver.replay`: ``capture_times``, ``load_capture``, ``Replayer`` (paced replay);
- :mod:`~sail_drivers.driver.messages`: outputs -> (topic, ROS message);
- :mod:`~sail_drivers.driver.node`: the rclpy adapter.
"""
