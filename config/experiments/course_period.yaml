# Paper 2, table 3: waypoint validation times against the course-selection period.
# sailbot sweep course_period --jobs 2 --out bags/sweeps/course_period
name: course_period
description: >
  Course-selection (guidance) period of the pilot, 15 to 155 s, on the windward-leeward course with the
  SeaLeon pilot of paper 2 (table 3). Expected: a trade-off; a long period overshoots the layline, a
  short one tacks more often.
base_mission: default
set:
  pilot.strategy: sealeon
grid:
  pilot.periods.course_s: [15.0, 30.0, 60.0, 155.0]
seeds: {first: 1, count: 10}
labels:
  pilot.periods.course_s: course period (s)
