"""sail_pilot: the pilot core (pure Python, no rclpy) and, later, its ROS nodes.

The core is a set of small components that a host composes or runs one by one:

- :mod:`sail_pilot.waypoints`: the ordered mark list and the validation rule;
- :mod:`sail_pilot.wind_estimator`: true wind from apparent wind, heading and GPS velocity;
- :mod:`sail_pilot.guidance`: the guidance strategies (``alves``, ``sealeon``, ``layline``) by name;
- :mod:`sail_pilot.polar`: the polar reader and its interpolation;
- :mod:`sail_pilot.sail_controller` and :mod:`sail_pilot.heading_controller`;
- :mod:`sail_pilot.scheduler`: the periodic task scheduler with its watchdog;
- :mod:`sail_pilot.pilot`: everything composed behind sensor and actuator ports.

The core owns no clock and does no I/O: the host (the in-process engine, a ROS
node, the virtual microcontroller) feeds it time and readings.
"""
