# Extension of paper 2: the three guidance strategies on the same course and seeds.
# sailbot sweep pilots --jobs 2 --out bags/sweeps/pilots
name: pilots
description: >
  Guidance strategy: alves (paper 1's beating band), sealeon (paper 2's MicroTransat pilot) and layline
  (sealeon with paper 2's suggested improvement: turn to the mark as soon as it leaves the dead zone).
  Expected: layline reaches mark 1 no later than sealeon on average.
base_mission: default
grid:
  pilot.strategy: [alves, sealeon, layline]
seeds: {first: 1, count: 10}
labels:
  pilot.strategy: pilot
