"""ROS 2 nodes of sail_sim: thin adapters over the physics and sensor-emulation cores."""
