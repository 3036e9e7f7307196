# Paper 2, table 2: waypoint validation times against the compass refresh period.
# sailbot sweep compass_period --jobs 2 --out bags/sweeps/compass_period
name: compass_period
description: >
  Compass (heading) refresh period of the pilot, 0.5 to 5 s, on the windward-leeward course with the
  SeaLeon pilot of paper 2 (table 2). Expected trend: the time to mark 1 grows with the period and the
  longest periods miss mark 2 before the run stops (paper 2: 4-5 s).
base_mission: default
set:
  pilot.strategy: sealeon
grid:
  pilot.periods.compass_s: [0.5, 1.0, 2.0, 4.0, 5.0]
seeds: {first: 1, count: 10}
labels:
  pilot.periods.compass_s: compass period (s)
