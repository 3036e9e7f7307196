# A close reach in a breeze for the reef test: the First Class 8 in 9 m/s (17.5 kn) from 0 deg (north), one
# mark 800 m away towards 060 deg (60 deg TWA, starboard tack). No gusts, current, waves or sensor noise.
name: close_reach_reef
description: one 800 m close reach in 9 m/s (First Class 8, no noise), for the reef test
boat: first_class_8
origin: {lat_deg: 48.3600, lon_deg: -4.5500}
start: {east_m: 0.0, north_m: 0.0, heading_deg: 60.0, speed_mps: 3.0}
environment:
  wind: {from_deg: 0.0, speed_mps: 9.0}
sensors:
  gps: {rate_hz: 1.0, position_sigma_m: 0.0, velocity_sigma_mps: 0.0}
  wind_vane: {rate_hz: 1.0, angle_sigma_deg: 0.0, speed_sigma_mps: 0.0}
  imu: {rate_hz: 10.0, heading_sigma_deg: 0.0, attitude_sigma_deg: 0.0, gyro_sigma_radps: 0.0, accel_sigma_mps2: 0.0}
  water_speed: {rate_hz: 1.0, speed_sigma_mps: 0.0}
waypoints:
  radius_m: 25.0
  points:
    - {name: WP1, east_m: 692.8, north_m: 400.0}
pilot:
  strategy: layline
  periods: {compass_s: 0.5, rudder_s: 1.0, gps_s: 1.0, wind_s: 5.0, course_s: 60.0, log_s: 5.0}
duration_s: 900.0
success: {rule: all_waypoints}
seed: 1
