"""The virtual microcontroller: the pilot core on paper 2's task scheduler, over serial only.

- :mod:`~sail_drivers.mcu.core`: ``VirtualMcu``, ``McuPorts``, ``McuOptions``, ``READY_PATTERN``;
- :mod:`~sail_drivers.mcu.ports`: ``SerialSensors`` / ``SerialActuators`` (the pilot's ports);
- :mod:`~sail_drivers.mcu.clock`: ``McuClock`` (``--time-scale``);
- :mod:`~sail_drivers.mcu.csvlog`: ``CsvLog`` (a row per pilot log record, every 5 s);
- :mod:`~sail_drivers.mcu.watchdog`: ``Watchdog``.

Started by ``sailbot mcu`` (``sail_bringup.cli.mcu``), which reads the mission file.
"""
