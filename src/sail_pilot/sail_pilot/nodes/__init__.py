"""ROS 2 nodes of sail_pilot: thin adapters over the pilot core."""
