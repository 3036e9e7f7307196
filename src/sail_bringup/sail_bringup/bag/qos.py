"""QoS profiles <-> rosbag2 ``offered_qos_profiles`` (metadata version 9), without rclpy.

A bag stores, per topic, the QoS profiles that the recorded publishers offered
(rosbags' :class:`rosbags.interfaces.Qos`). The recorder picks its subscription
QoS from the live publishers the way ``ros2 bag record`` does: best effort if
any publisher is best effort, transient local only if every publisher is. The
player picks its publisher QoS from the recorded profiles the same way, so a
latched topic stays latched and a best-effort sensor topic stays best effort.

Durations are nanoseconds in, ``{sec, nsec}`` out (rosbag2 writes rmw's
"infinite" as sec 9223372036, nsec 854775807).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from io import StringIO

from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag2.errors import ReaderError
from rosbags.rosbag2.metadata import dump_qos_v9
from rosbags.rosbag2.metadata import parse_qos as _parse_qos
from ruamel.yaml import YAML

from sail_bringup.bag.errors import CorruptBagError
from sail_msgs_py.topics import QosSpec

INFINITE_NS = 2**63 - 1
"""rmw's infinite duration (RMW_DURATION_INFINITE), ns."""
DEFAULT_DEPTH = 10
"""Depth used when a profile reports none (remote endpoints report depth 0)."""


def _time(ns: int) -> QosTime:
    sec, nsec = divmod(max(0, int(ns)), 1_000_000_000)
    return QosTime(sec, nsec)


def _enum(enum: type, name: str, what: str):
    try:
        return enum.__members__[name.upper()]
    except KeyError:
        allowed = ", ".join(m.lower() for m in enum.__members__)
        raise CorruptBagError(f"QoS {what} {name!r} is unknown; allowed: {allowed}") from None


def make_qos(
    reliability: str,
    durability: str,
    depth: int = DEFAULT_DEPTH,
    history: str = "keep_last",
    deadline_ns: int = INFINITE_NS,
    lifespan_ns: int = INFINITE_NS,
    liveliness: str = "automatic",
    liveliness_lease_ns: int = INFINITE_NS,
) -> Qos:
    """A rosbags :class:`Qos` from policy names (``reliable``/``best_effort``, ``volatile``/``transient_local``)."""
    return Qos(
        _enum(QosHistory, history, "history"),
        int(depth),
        _enum(QosReliability, reliability, "reliability"),
        _enum(QosDurability, durability, "durability"),
        _time(deadline_ns),
        _time(lifespan_ns),
        _enum(QosLiveliness, liveliness, "liveliness"),
        _time(liveliness_lease_ns),
        False,
    )


def qos_from_spec(spec: QosSpec) -> Qos:
    """The rosbags :class:`Qos` of a contract profile (:mod:`sail_msgs_py.topics`)."""
    return make_qos(spec.reliability, spec.durability, spec.depth)


def qos_to_dicts(profiles: Sequence[Qos]) -> list[dict]:
    """The metadata v9 form: a list of plain dicts with lower-case policy names."""
    return [dict(d) for d in dump_qos_v9(list(profiles))]


def qos_to_yaml(profiles: Sequence[Qos]) -> str:
    """The YAML text stored in an MCAP channel's ``offered_qos_profiles`` metadata entry."""
    if not profiles:
        return ""
    yaml = YAML(typ="safe")
    yaml.default_flow_style = False
    out = StringIO()
    yaml.dump(qos_to_dicts(profiles), out)
    return out.getvalue().strip()


def parse_qos(value: str | list | None, where: str = "offered_qos_profiles") -> list[Qos]:
    """Parse v9 (names) or v4-v8 (integers, YAML text) profiles; ``where`` names the source in errors."""
    if not value:
        return []
    try:
        return _parse_qos(value)
    except (ReaderError, KeyError, TypeError, ValueError) as exc:
        raise CorruptBagError(f"{where}: cannot parse QoS profiles ({type(exc).__name__}: {exc})") from None


def recording_choice(profiles: Iterable[Qos], depth: int) -> QosSpec:
    """Subscription QoS that matches every offered profile (``ros2 bag record``'s adaptation).

    Best effort if any publisher is best effort, else reliable; transient local only if
    all publishers are transient local, else volatile. ``depth`` is the recorder's queue.
    """
    profs = list(profiles)
    best_effort = any(p.reliability == QosReliability.BEST_EFFORT for p in profs)
    latched = bool(profs) and all(p.durability == QosDurability.TRANSIENT_LOCAL for p in profs)
    return QosSpec(
        "recorded", "best_effort" if best_effort else "reliable",
        "transient_local" if latched else "volatile", int(depth),
    )


def playback_choice(profiles: Iterable[Qos], min_depth: int = DEFAULT_DEPTH) -> QosSpec:
    """Publisher QoS for replay from the recorded offered profiles.

    If every recorded publisher was best effort, replay best effort; otherwise reliable
    (a reliable publisher also serves best-effort subscribers). Transient local if every
    recorded publisher was. Depth: the largest recorded depth, at least ``min_depth``.
    Without profiles (bags from tools that store none): reliable, volatile.
    """
    profs = list(profiles)
    best_effort = bool(profs) and all(p.reliability == QosReliability.BEST_EFFORT for p in profs)
    latched = bool(profs) and all(p.durability == QosDurability.TRANSIENT_LOCAL for p in profs)
    depth = max([min_depth, *(p.depth for p in profs)])
    return QosSpec(
        "replayed", "best_effort" if best_effort else "reliable",
        "transient_local" if latched else "volatile", depth,
    )


def describe(profiles: Sequence[Qos]) -> str:
    """A one-line human summary, e.g. ``reliable/transient_local depth 1`` (``-`` when none)."""
    if not profiles:
        return "-"
    parts = sorted({
        f"{p.reliability.name.lower()}/{p.durability.name.lower()} depth {p.depth}" for p in profiles
    })
    return "; ".join(parts)
