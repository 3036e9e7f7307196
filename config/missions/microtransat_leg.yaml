# A long offshore leg for the 2.4 m MicroTransat robot: from Gran Canaria south-west in the NE
# trade wind, three marks given in lat/lon over about 90 km, 24 hours. Used by bench/mission.py
# for the memory of a 24-hour run (the trajectory is streamed to disk).
name: microtransat_leg
description: 24-hour offshore leg of the 2.4 m MicroTransat robot in the trade wind (three lat/lon marks, ~90 km)
boat: microtransat_2m4
origin: {lat_deg: 27.7000, lon_deg: -15.3500}
start: {east_m: 0.0, north_m: 0.0, heading_deg: 225.0, speed_mps: 0.5}
environment:
  wind:
    from_deg: 40.0
    speed_mps: 6.0
    # gust grid of 1 s (the default 0.1 s keeps ten times more samples over 24 h for no gain at tau 60 s)
    gusts: {speed_sigma_mps: 1.0, speed_tau_s: 60.0, dir_sigma_deg: 8.0, dir_tau_s: 600.0, grid_dt_s: 1.0}
  current: {to_deg: 210.0, speed_mps: 0.25}   # the Canary current
  # 0.8 m / 6 s trade-wind sea: with 1.5 m / 7 s the 2.4 m model broaches and cannot hold a run
  waves: {height_m: 0.8, period_s: 6.0, from_deg: 40.0}
sensors:
  gps: {rate_hz: 1.0, position_sigma_m: 3.0, position_tau_s: 120.0, dropouts: [[20000.0, 20600.0]]}
  wind_vane: {rate_hz: 1.0, angle_sigma_deg: 5.0, speed_sigma_mps: 0.3}
  imu: {rate_hz: 2.0, heading_sigma_deg: 2.0, heading_bias_deg: 1.0}
waypoints:
  radius_m: 50.0
  points:
    - {name: LEG1, lat_deg: 27.5900, lon_deg: -15.4800}
    - {name: LEG2, lat_deg: 27.4000, lon_deg: -15.7000}
    - {name: LEG3, lat_deg: 27.1500, lon_deg: -16.0000}
pilot:
  strategy: layline
  periods: {compass_s: 0.5, rudder_s: 1.0, gps_s: 10.0, wind_s: 5.0, course_s: 60.0, log_s: 5.0}
duration_s: 86400.0
success: {rule: all_waypoints}
seed: 1
