"""sail_pilot: the pilot core (pure Python, no rclpy) and its ROS nodes (``sail_pilot.nodes``).

The core is a set of small components that a host composes or runs one by one:

- :mod:`sail_pilot.config`: validated config dataclasses (units, ranges; ``PilotConfig.from_dict``);
- :mod:`sail_pilot.waypoints`: ``Origin``, ``Mark`` and the ``WaypointManager`` (N fixes inside, line crossing);
- :mod:`sail_pilot.wind_estimator`: true wind from apparent wind, heading and GPS velocity, filtered;
- :mod:`sail_pilot.guidance`: the strategies (``alves``, ``sealeon``, ``layline``) by name,
  ``get_strategy(name, params, polar)`` / ``available_strategies()``;
- :mod:`sail_pilot.polar`: ``Polar.load`` (polar.csv / polar.json), bilinear lookups, best-VMG angles;
- :mod:`sail_pilot.sail_controller` and :mod:`sail_pilot.heading_controller`;
- :mod:`sail_pilot.holding`: staying inside a mark's circle until it is validated;
- :mod:`sail_pilot.scheduler`: the periodic task scheduler and its watchdog;
- :mod:`sail_pilot.events`: the timestamped events (waypoint, tack/jibe, mode, watchdog, done);
- :mod:`sail_pilot.pilot`: everything composed behind ``SensorPort`` / ``ActuatorPort``.

The core owns no clock and does no I/O: the host (the in-process engine, a ROS
node, the virtual microcontroller) feeds it time and readings.
"""
