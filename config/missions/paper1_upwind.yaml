# Paper 1's upwind scenario (Alves et al., section 7; SEED_NOTES section 3) on the 1.8 m robot:
# wind from 0 deg (north), desired trajectory psi_traj = 0 deg (due north, dead upwind), the boat
# starting at rest with heading -70 deg. A mark 100 m up the trajectory ends the beat; the alves
# beating band is +-20 m around it.
# Wind speed: paper 1 runs this at Vw = 1 m/s. In our robot_1m8 model that gives 0.06 m/s close
# hauled, too little way to complete a tack (alves and sealeon stall head to wind), so the shipped
# scenario uses paper 1's other polar wind, 2 m/s. `--set environment.wind.speed_mps=1.0` gives the
# literal case.
name: paper1_upwind
description: paper 1 upwind scenario (1.8 m robot, 2 m/s wind from north, trajectory north, start at rest heading -70 deg)
boat: robot_1m8
origin: {lat_deg: 38.6900, lon_deg: -9.3000}      # off Lisbon (IST-ISR)
start: {east_m: 0.0, north_m: 0.0, heading_deg: -70.0, speed_mps: 0.0}
environment:
  wind: {from_deg: 0.0, speed_mps: 2.0}
sensors:
  gps: {rate_hz: 1.0, position_sigma_m: 0.5, position_tau_s: 30.0, velocity_sigma_mps: 0.02}
  wind_vane: {rate_hz: 2.0, angle_sigma_deg: 2.0, speed_sigma_mps: 0.05}
  imu: {rate_hz: 10.0, heading_sigma_deg: 1.0}
waypoints:
  radius_m: 5.0
  points:
    - {name: UP, east_m: 0.0, north_m: 100.0}
pilot:
  strategy: alves
  strategies:                     # per-strategy tuning, kept when --pilot switches strategy
    alves: {band_half_width_m: 20.0, anticipation_s: 20.0}
  periods: {compass_s: 0.5, rudder_s: 0.5, gps_s: 1.0, wind_s: 1.0, course_s: 10.0, log_s: 5.0}
duration_s: 3600.0
success: {rule: all_waypoints}
seed: 1
