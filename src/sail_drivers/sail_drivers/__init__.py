"""sail_drivers: NMEA 0183 and HMC6343 codecs (pure Python), and the serial bridge and drivers built on them.

Codec map (no rclpy anywhere in it):

- :mod:`sail_drivers.errors`: ``SailDriversError`` and the typed NMEA / HMC6343 errors,
  each with a ``kind`` used as a counter key.
- :mod:`sail_drivers.nmea`: ``NmeaSplitter`` (bytes -> checked sentences or errors),
  ``NmeaStream`` (splitter + parse + counters, one per serial port), ``parse(line)``,
  ``emit(sentence, talker)``, the sentence dataclasses ``Rmc Gga Mwv Hdg Hdt Hdm Vhw Rsa
  Xdr Wpl`` (SI units and radians), ``read_capture_lines(path)`` for capture files.
- :mod:`sail_drivers.nmea.convert`: sentences <-> :mod:`sail_msgs_py.readings`
  (GPS, wind, IMU, water speed) and the MCU commands (RSA rudder, XDR SAIL sheet),
  with the DESIGN section 3/5 sign conventions.
- :mod:`sail_drivers.hmc6343`: command bytes, 6-byte answers, ``Hmc6343Responder``
  (the compass side of the link) and conversions to and from ``ImuReading``.

A bridge port, for example::

    stream = NmeaStream()                          # one per port; stream.stats() for /pilot/status
    for s in stream.feed(port.read(port.in_waiting or 1)):
        if isinstance(s, Rsa):
            rudder_cmd_rad = convert.rudder_cmd_from_rsa(s)
    port.write(emit(convert.mwv_from_wind_reading(wind)).encode())
"""
