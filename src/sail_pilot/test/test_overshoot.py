"""A fresh course selection once the boat has passed the active mark unvalidated (sail_pilot.overshoot)."""

from __future__ import annotations

from sail_pilot.config import OvershootConfig
from sail_pilot.overshoot import OvershootWatch

R = 25.0  # mark radius, m


def _feed(w: OvershootWatch, distances_m: list[float]) -> list[bool]:
    return [w.update(d, R) for d in distances_m]


def test_passing_the_mark_outside_its_circle_asks_for_a_new_course_once_past_the_margin() -> None:
    w = OvershootWatch(OvershootConfig(homing_radii=0.0))
    # approach from 300 m, closest 85 m (inside 4 radii), then away: fires once 10 m (0.4 radii) past it
    got = _feed(w, [300.0, 200.0, 120.0, 85.0, 90.0, 94.0, 96.0])
    assert got == [False, False, False, False, False, False, True]


def test_far_passes_and_a_boat_that_never_approached_do_not_fire() -> None:
    w = OvershootWatch(OvershootConfig(homing_radii=0.0))
    assert not any(_feed(w, [400.0, 250.0, 120.0, 160.0, 300.0]))  # closest 120 m: not near the mark
    w.reset()  # a course selected while sailing away (e.g. just after a trigger): no approach yet
    assert not any(_feed(w, [60.0, 70.0, 80.0, 95.0]))


def test_homing_inside_a_few_radii_selects_the_course_at_every_fix() -> None:
    w = OvershootWatch()
    assert _feed(w, [200.0, 90.0, 74.0, 40.0]) == [False, False, True, True]  # 3 radii = 75 m


def test_disabled_never_fires() -> None:
    w = OvershootWatch(OvershootConfig(enabled=False))
    assert not any(_feed(w, [300.0, 50.0, 30.0, 60.0, 90.0]))
