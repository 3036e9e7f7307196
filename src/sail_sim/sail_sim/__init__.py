"""sail_sim: sailboat physics and environment core (numpy/numba, no rclpy), plus simulator nodes.

Core modules (importable without rclpy):

- :mod:`sail_sim.errors`      -- SailSimError hierarchy
- :mod:`sail_sim.boat`        -- BoatParams and the validating boat-file loader
- :mod:`sail_sim.wing`        -- full-circle lift/drag coefficients of a finite wing
- :mod:`sail_sim.hull`        -- hull resistance (ITTC-57 + residuary), added mass, cross-flow drag
- :mod:`sail_sim.sail`        -- sheet model (boom weathervanes to leeward up to the sheet limit)
- :mod:`sail_sim.heel`        -- hydrostatic righting moment and roll damping
- :mod:`sail_sim.waves`       -- regular Airy waves (orbital velocity and acceleration)
- :mod:`sail_sim.wind`, :mod:`sail_sim.current`, :mod:`sail_sim.environment` -- seeded fields
- :mod:`sail_sim.model`       -- the 4-DOF (surge, sway, yaw, roll) force model and derivatives (numba)
- :mod:`sail_sim.params`      -- BoatParams -> the kernels' parameter vector (added mass, damping, slopes)
- :mod:`sail_sim.integrator`  -- batch fixed-step RK4 kernel
- :mod:`sail_sim.forces`      -- pure functions for the VPP: body forces and derivatives without integrating
- :mod:`sail_sim.simulator`   -- the Simulator facade used by nodes, the engine and the VPP
- :mod:`sail_sim.kernel_cache` -- keeps numba's on-disk cache consistent across the kernel modules
- :mod:`sail_sim.jit`         -- the kernels' ``njit``: the ahead-of-time build when it serves a call, else numba
- :mod:`sail_sim.aot`         -- that build (``python -m sail_sim.aot.build``, run by ``make setup``)

Sensor emulation lives in :mod:`sail_sim.sensors`, ROS nodes in :mod:`sail_sim.nodes`.
"""
