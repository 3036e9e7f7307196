"""A bag written by a second, independent path: ``mcap`` + ``mcap_ros2``, no rosbags, no metadata.yaml.

This is how Foxglove-style tools write ROS 2 MCAP: a ``ros2`` profile, ``ros2msg``
schemas with the definition text typed by hand (below), messages CDR-encoded by
mcap_ros2's encoder, zstd chunks, by default no ``offered_qos_profiles`` and no
``metadata.yaml``. The messages follow
``bag_procs.expected`` so the same subscriber checks can run on them.
"""

from __future__ import annotations

from pathlib import Path

from bag_procs import expected
from mcap.writer import CompressionType, Writer
from mcap_ros2._dynamic import serialize_dynamic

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
                       t0_ns: int = 1_700_000_000_000_000_000, topic: str = "/gps/fix",
                       channel_metadata: dict[str, dict[str, str]] | None = None) -> Path:
    """Write ``count`` NavSatFix (plus a std_msgs/Float64 every 10th) at ``rate_hz`` into ``path`` (.mcap).

    ``channel_metadata`` (per topic) is stored on the MCAP channels, as rosbag2's MCAP plugin stores
    ``offered_qos_profiles``; messages are CDR-encoded by mcap_ros2's own encoder.
    """
    meta = channel_metadata or {}
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as fh:
        w = Writer(fh, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="sailbot-test-handmade")
        encoders, channels = {}, {}
        for name, datatype, text in ((topic, "sensor_msgs/msg/NavSatFix", NAVSATFIX_MSGDEF),
                                     ("/cmd/rudder", "std_msgs/msg/Float64", FLOAT64_MSGDEF)):
            sid = w.register_schema(datatype, "ros2msg", text.encode())
            encoders[name] = serialize_dynamic(datatype, text)[datatype]
            channels[name] = w.register_channel(name, "cdr", sid, metadata=meta.get(name, {}))

        def put(name: str, msg: dict, t_ns: int, seq: int) -> None:
            w.add_message(channels[name], log_time=t_ns, data=encoders[name](msg), publish_time=t_ns, sequence=seq)

        for i in range(count):
            e = expected(i)
            t_ns = t0_ns + int(i * 1e9 / rate_hz)
            put(topic, {
                "header": {"stamp": {"sec": i, "nanosec": 0}, "frame_id": "gps"},
                "status": {"status": 0, "service": 1},
                "latitude": e["latitude"], "longitude": e["longitude"], "altitude": e["altitude"],
                "position_covariance": [e["cov0"]] + [0.0] * 8, "position_covariance_type": 0,
            }, t_ns, i)
            if i % 10 == 0:
                put("/cmd/rudder", {"data": float(i)}, t_ns, i)
        w.finish()
    return path
