"""A bag written by a second, independent path: ``mcap`` + ``mcap_ros2``, no rosbags, no metadata.yaml.

This is how Foxglove-style tools write ROS 2 MCAP: a ``ros2`` profile, ``ros2msg``
schemas with the definition text typed by hand (below), zstd chunks, no
``offered_qos_profiles`` and no ``metadata.yaml``. The messages follow
``bag_procs.expected`` so the same subscriber checks can run on them.
"""

from __future__ import annotations

from pathlib import Path

from bag_procs import expected
from mcap_ros2.writer import Writer

NAVSATFIX_MSGDEF = """\
uint8 COVARIANCE_TYPE_UNKNOWN=0
uint8 COVARIANCE_TYPE_APPROXIMATED=1
uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN=2
uint8 COVARIANCE_TYPE_KNOWN=3
std_msgs/Header header
NavSatStatus status
float64 latitude
float64 longitude
float64 altitude
float64[9] position_covariance
uint8 position_covariance_type
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: sensor_msgs/NavSatStatus
int8 status
uint16 service
"""

FLOAT64_MSGDEF = "float64 data\n"


def make_handmade_mcap(path: Path, count: int = 200, rate_hz: float = 100.0,
                       t0_ns: int = 1_700_000_000_000_000_000, topic: str = "/gps/fix") -> Path:
    """Write ``count`` NavSatFix (plus a std_msgs/Float64 every 10th) at ``rate_hz`` into ``path`` (.mcap)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as fh:
        w = Writer(fh)
        fix_schema = w.register_msgdef("sensor_msgs/msg/NavSatFix", NAVSATFIX_MSGDEF)
        f64_schema = w.register_msgdef("std_msgs/msg/Float64", FLOAT64_MSGDEF)
        for i in range(count):
            e = expected(i)
            t_ns = t0_ns + int(i * 1e9 / rate_hz)
            w.write_message(topic, fix_schema, {
                "header": {"stamp": {"sec": i, "nanosec": 0}, "frame_id": "gps"},
                "status": {"status": 0, "service": 1},
                "latitude": e["latitude"], "longitude": e["longitude"], "altitude": e["altitude"],
                "position_covariance": [e["cov0"]] + [0.0] * 8, "position_covariance_type": 0,
            }, log_time=t_ns, publish_time=t_ns, sequence=i)
            if i % 10 == 0:
                w.write_message("/cmd/rudder", f64_schema, {"data": float(i)}, log_time=t_ns, publish_time=t_ns)
        w.finish()
    return path
