"""sailbot interface contract in code.

Modules:
    topics  -- topic names, message types and QoS profiles (DESIGN section 4)
    frames  -- REP-103 frame conversions, angle wrapping, wind conventions, units
    geo     -- latitude/longitude <-> local ENU (WGS-84 tangent plane, or sphere)
    procs   -- start and stop node processes with DDS isolation (used by the CLI and tests)

None of these modules imports rclpy at import time, so the pure cores may use them.
"""

__version__ = "0.1.0"
