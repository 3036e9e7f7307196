"""The pty under serial_bridge_node is closed and reopened 5 times: it reconnects and commands flow again.

Each time the MCU side of every port vanishes (the pty is closed, its name points nowhere) and
comes back as a new pty behind the same name 0.3 s later. The test measures, from the moment
the device is back, how long until an RSA written to it comes out as /cmd/rudder: at most 2 s.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest

from sail_drivers.bridge.ptylink import PtyEnd
from sail_drivers.nmea import Rsa, emit


@pytest.mark.ros
def test_bridge_node_reconnects_five_times_within_two_seconds(node_procs, tmp_path: Path) -> None:
    from sail_msgs_py import topics
    from sail_msgs_py.rosutil import Probe, ros_session

    ends = {p: PtyEnd(tmp_path / p) for p in ("gps", "wind", "compass")}
    args = ["--ros-args", *[x for p, e in ends.items() for x in ("-p", f"{p}_port:={e.path}")],
            "-p", "reconnect_max_s:=0.5", "-p", "command_timeout_s:=30.0"]
    proc = node_procs.start_python("serial_bridge_node", "sail_drivers.bridge.node", args)
    delays: list[float] = []
    with ros_session([]):
        probe = Probe("reconnect_probe")
        rudder = probe.collect(topics.CMD_RUDDER)
        proc.wait_for_log(r"node ready", 60)
        probe.spin_for(1.0)

        def flows(angle_deg: float) -> float:
            """Write RSA every 50 ms until /cmd/rudder shows its (negated) value; return the delay."""
            want = -math.radians(angle_deg)
            t0 = time.monotonic()
            line = emit(Rsa(math.radians(angle_deg)), talker="AG").encode()
            while time.monotonic() - t0 < 5.0:
                ends["gps"].write(line)
                if probe.spin_until(lambda: any(abs(m.data - want) < 1e-3 for m in rudder), 0.05):
                    return time.monotonic() - t0
            return math.inf

        assert flows(1.0) < 5.0
        for k in range(5):
            for e in ends.values():
                e.close()
            probe.spin_for(0.3)
            for e in ends.values():
                e.reopen()
            delays.append(flows(2.0 + k))
        probe.close()
    print("reconnect delays (s):", [f"{d:.3f}" for d in delays])
    assert all(d <= 2.0 for d in delays), delays
    assert proc.alive
    log = proc.log_text()
    assert log.count("gps port") and log.count("reconnected") >= 5 * 3 - 1  # every port, every time
    for e in ends.values():
        e.remove()
