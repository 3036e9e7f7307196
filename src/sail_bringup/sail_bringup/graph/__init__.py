"""The ROS graph: which nodes exist, their parameters, and running a mission through them."""
