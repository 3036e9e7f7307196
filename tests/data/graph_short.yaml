# A short two-mark course for the graph tests: noise and gusts off, so that the ROS graph and the
# in-process engine sail the same boat in the same wind and must validate the marks at the same times.
name: graph_short
description: short reach-and-beat course for engine agreement tests (no noise, no gusts; the reach to WP1 is 70 deg off the wind, well clear of any tack decision, so that DDS timing cannot flip one)
boat: first_class_8
origin: {lat_deg: 48.3600, lon_deg: -4.5500}
start: {east_m: 0.0, north_m: 0.0, heading_deg: 90.0, speed_mps: 1.5}
environment:
  wind: {from_deg: 150.0, speed_mps: 5.0}
  current: {to_deg: 80.0, speed_mps: 0.2}
sensors:
  gps: {rate_hz: 1.0, position_sigma_m: 0.0, velocity_sigma_mps: 0.0}
  wind_vane: {rate_hz: 1.0, angle_sigma_deg: 0.0, speed_sigma_mps: 0.0}
  imu: {rate_hz: 10.0, heading_sigma_deg: 0.0, attitude_sigma_deg: 0.0, gyro_sigma_radps: 0.0, accel_sigma_mps2: 0.0}
  water_speed: {rate_hz: 1.0, speed_sigma_mps: 0.0}
waypoints:
  radius_m: 25.0
  points:
    - {name: WP1, east_m: 350.0, north_m: 60.0}
    - {name: WP2, east_m: 430.0, north_m: -260.0}
pilot:
  strategy: layline
  periods: {compass_s: 0.5, rudder_s: 1.0, gps_s: 1.0, wind_s: 5.0, course_s: 60.0, log_s: 5.0}
duration_s: 600.0
success: {rule: all_waypoints}
seed: 3
