"""Fuzzing the serial bridge over real ptys: the plain SerialBridge in-process and the node process.

Bad sentences of every kind between good RSA / XDR SAIL commands, random bytes on the compass
link: every bad sentence counted and skipped, every good command used (in order, with the sign
flip), every 0x50 answered as a fresh responder answers the same bytes, and nothing dies.
"""

from __future__ import annotations

import math
import random
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

from hil_fuzz import Good, fuzz_stream  # noqa: E402

from sail_drivers.bridge.bridge import PortSpec, SerialBridge  # noqa: E402
from sail_drivers.bridge.protocol import BridgeProtocol, RudderCommand, SheetCommand  # noqa: E402
from sail_drivers.hmc6343 import Hmc6343Responder  # noqa: E402
from sail_drivers.nmea import Rsa, Transducer, Xdr, emit  # noqa: E402
from sail_msgs_py.readings import ImuReading  # noqa: E402

COMMANDS = [Good(emit(Rsa(math.radians(a)), talker="AG"), 0, droppable=False) for a in (-30.0, -5.5, 0.0, 12.0, 35.0)]
COMMANDS += [Good(emit(Xdr((Transducer("A", math.radians(a), "D", "SAIL"),)), talker="AG"), 1, droppable=False)
             for a in (0.0, 22.5, 60.0, 90.0)]


def expected(lines: list[str]) -> list:
    return BridgeProtocol().nmea_in("gps", "".join(lines).encode(), 0.0)


def wait_for(pred, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while not pred():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


@pytest.mark.parametrize("seed", range(6))
def test_serial_bridge_uses_every_good_command_between_bad_ones(ptys, seed: int) -> None:
    rng = random.Random(seed)
    got: list = []
    bridge = SerialBridge({p: PortSpec(e.path) for p, e in ptys.items()}, on_command=got.append).start()
    try:
        assert wait_for(lambda: all(link.connected for link in bridge.links.values()), 2.0)
        want: list = []
        n_bad_total = 0
        for _ in range(10):
            data, good_lines, n_bad = fuzz_stream(rng, COMMANDS, 12)
            want += expected(good_lines)
            n_bad_total += n_bad
            for k in range(0, len(data), 37):  # the MCU's bytes arrive in pieces
                ptys["gps"].write(data[k:k + 37])
        assert wait_for(lambda: len(got) >= len(want), 10.0), (len(got), len(want))
        time.sleep(0.1)
        assert got == want
        assert all(isinstance(c, RudderCommand | SheetCommand) for c in got)
        counts = bridge.protocol.port_counts("gps")
        assert counts["good"] == len(want) and counts["bad"] >= n_bad_total
        status = {s.name: s for s in bridge.status()}
        assert status["serial_bridge: gps_port"].values["good"] == str(len(want))
    finally:
        bridge.stop()


def test_compass_link_answers_random_bytes_exactly_as_the_responder(ptys) -> None:
    rng = random.Random(3)
    bridge = SerialBridge({p: PortSpec(e.path) for p, e in ptys.items()}, on_command=lambda c: None).start()
    try:
        assert wait_for(lambda: bridge.links["compass"].connected, 2.0)
        bridge.on_imu(ImuReading(0.0, math.radians(33.0), roll_rad=math.radians(4.0)))
        noise = bytes(rng.choice([0x50, 0x50, 0x55, 0x65, 0xE1, 0xF1, 0x00, 0xFF, rng.randint(0, 255)])
                      for _ in range(400))
        ref = Hmc6343Responder(bridge.protocol.compass.attitude)
        want, _ = ref.feed(noise)
        for k in range(0, len(noise), 16):
            ptys["compass"].write(noise[k:k + 16])
        answer = b""
        deadline = time.monotonic() + 3.0
        while len(answer) < len(want) and time.monotonic() < deadline:
            answer += ptys["compass"].read(0.05)
        assert answer == want and len(want) > 6 * 50
        assert bridge.protocol.port_counts("compass")["bad"] == ref.rejected > 0
    finally:
        bridge.stop()


@pytest.mark.ros
def test_bridge_node_survives_fuzz_and_publishes_every_good_command(node_procs, ptys) -> None:
    from diagnostic_msgs.msg import DiagnosticArray

    from sail_msgs_py import topics
    from sail_msgs_py.rosutil import Probe, ros_session

    rng = random.Random(11)
    args = ["--ros-args", "-p", f"gps_port:={ptys['gps'].path}", "-p", f"wind_port:={ptys['wind'].path}",
            "-p", f"compass_port:={ptys['compass'].path}", "-p", "status_period_s:=0.2",
            "-p", "command_timeout_s:=60.0"]
    proc = node_procs.start_python("serial_bridge_node", "sail_drivers.bridge.node", args)
    with ros_session([]):
        probe = Probe("bridge_fuzz_probe")
        rudder = probe.collect(topics.CMD_RUDDER)
        sail = probe.collect(topics.CMD_SAIL)
        status: list[DiagnosticArray] = probe.collect(topics.PILOT_STATUS)
        proc.wait_for_log(r"node ready", 60)
        assert probe.spin_until(lambda: len(status) > 0, 10.0)
        probe.spin_for(0.5)
        rudder.clear()  # the neutral rudder of "no command yet"
        want: list = []
        n_bad_total = 0
        for _ in range(40):  # small batches: /cmd/* keep 10 samples (reliable QoS)
            data, good_lines, n_bad = fuzz_stream(rng, COMMANDS, 6)
            want += expected(good_lines)
            n_bad_total += n_bad
            ptys["gps"].write(data)
            probe.spin_for(0.05)
        want_rudder = [c.rudder_rad for c in want if isinstance(c, RudderCommand)]
        want_sail = [c.sheet_rad for c in want if isinstance(c, SheetCommand)]
        assert probe.spin_until(lambda: len(rudder) >= len(want_rudder) and len(sail) >= len(want_sail), 10.0)
        probe.spin_for(0.5)
        probe.close()
    assert [m.data for m in rudder] == pytest.approx(want_rudder, abs=1e-9)
    assert [m.data for m in sail] == pytest.approx(want_sail, abs=1e-9)
    assert any(r > 0 for r in want_rudder) and any(r < 0 for r in want_rudder)
    last = {s.name: {kv.key: kv.value for kv in s.values} for s in status[-1].status}
    gps = last["serial_bridge: gps_port"]
    assert int(gps["good"]) == len(want) and int(gps["bad"]) >= n_bad_total
    assert last["serial_bridge: commands"]["timed_out"] == "False"
    assert proc.alive
