# Paper 2, section 4: apparent against true wind as the pilot's wind input.
# sailbot sweep wind_input --jobs 2 --out bags/sweeps/wind_input
name: wind_input
description: >
  The wind the pilot steers by: the true wind (estimated from the vane, the GPS velocity and the compass)
  or the raw apparent wind, with the SeaLeon pilot of paper 2. Expected: apparent-wind input is slower and
  misses mark 2 before the run stops.
base_mission: default
set:
  pilot.strategy: sealeon
grid:
  pilot.wind.source: ["true", "apparent"]
seeds: {first: 1, count: 10}
labels:
  pilot.wind.source: pilot wind input
