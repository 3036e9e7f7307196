"""sail_drivers: NMEA 0183 and HMC6343 codecs (pure Python), and later the serial bridge and drivers.

The codecs (:mod:`sail_drivers.errors`, :mod:`sail_drivers.nmea`,
:mod:`sail_drivers.hmc6343`) never import rclpy.
"""
