"""sail_sim.aot: the physics kernels compiled ahead of time (numba.pycc), so a command starts without numba.

- :mod:`~sail_sim.aot.loader`   -- finds a fresh build and routes kernel calls to it, guarded by argument type
- :mod:`~sail_sim.aot.workload` -- the calls whose argument types the build exports
- :mod:`~sail_sim.aot.build`    -- ``python -m sail_sim.aot.build``: records those types, compiles the module

See :mod:`sail_sim.jit` for how a kernel chooses between the build and numba's JIT.
"""
