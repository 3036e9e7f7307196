# Paper 2's windward-leeward course (Akiyama et al. 2023, section 4): the First Class 8 beats to an
# upwind mark, then runs to a downwind mark, each validated by 5 consecutive GPS fixes inside 25 m.
# Mean wind from 150 deg (SSE) with gusts, a cross current and 0.3 m / 3.5 s Airy waves. Mark 1 sits
# 15 deg off the wind axis: dead upwind, the SeaLeon rule flips its close-hauled side at every 60 s
# course refresh. Re-timed by issue 13 to a ~1700-1800 s course for the ORC-calibrated FC8 with its
# spinnaker and reef: both marks 40 % further out along their bearings than paper 2's (legs 1680 m and
# 1820 m). Measured (in-process, seeds 1-6): sealeon finishes in 1677-1918 s (mean 1738 s), layline
# (seeds 1-3) in 1578-1626 s. Marks this far out used to make sealeon circle mark 1 (a course held for
# a whole 60 s period carried it past the mark, 30-40 m off, and away again): the guidance stage now
# selects the course at every fix within 3 mark radii and when the boat has passed the mark
# (sail_pilot.overshoot). The run stops at 2200 s (paper 2's ran 1823 s on its shorter course).
name: default
description: windward-leeward course of paper 2 (First Class 8, wind from 150 deg, 25 m marks, 2200 s)
boat: first_class_8
origin: {lat_deg: 48.3600, lon_deg: -4.5500}      # Rade de Brest (the paper's team is in Brest)
start: {east_m: 0.0, north_m: 0.0, heading_deg: 90.0, speed_mps: 1.0}
environment:
  wind:
    from_deg: 150.0
    speed_mps: 5.0
    gusts: {speed_sigma_mps: 0.6, speed_tau_s: 30.0, dir_sigma_deg: 6.0, dir_tau_s: 120.0}
  current: {to_deg: 80.0, speed_mps: 0.2}
  waves: {height_m: 0.3, period_s: 3.5, from_deg: 150.0}
sensors:
  gps: {rate_hz: 1.0, position_sigma_m: 2.5, position_tau_s: 60.0, velocity_sigma_mps: 0.05, latency_s: 0.0}
  wind_vane: {rate_hz: 1.0, angle_sigma_deg: 3.0, speed_sigma_mps: 0.2}
  imu: {rate_hz: 2.0, heading_sigma_deg: 1.0}       # an HMC6343 polled by the MCU every 0.5 s (paper 2)
  water_speed: {rate_hz: 1.0, stall_speed_mps: 0.25}
waypoints:
  radius_m: 25.0
  points:
    - {name: WP1, east_m: 435.0, north_m: -1623.0}     # upwind: 1680 m towards 165 deg (15 deg off the wind)
    - {name: WP2, east_m: -475.0, north_m: -46.0}      # downwind: 1820 m towards 330 deg
pilot:
  strategy: layline
  # Table 1 periods, except the GPS task: it reads every 1 Hz fix so that the waypoint rule's five
  # consecutive fixes take 5 s. At table 1's 10 s the rule needs 50 s inside a 25 m circle, which a
  # boat at 2.5 m/s only manages by stopping head to wind inside the mark.
  periods: {compass_s: 0.5, rudder_s: 1.0, gps_s: 1.0, wind_s: 5.0, course_s: 60.0, log_s: 5.0}
duration_s: 2200.0
success: {rule: all_waypoints}
seed: 1
