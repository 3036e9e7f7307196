"""sail_sim.vpp: velocity prediction, two ways that check each other (no rclpy).

- :mod:`~sail_sim.vpp.grid`         -- the (TWS, TWA) grid: ``30:180:5`` ranges, lists, knots/m/s, validation
- :mod:`~sail_sim.vpp.balance`      -- the steady force/moment balance of the model (the residual)
- :mod:`~sail_sim.vpp.newton`       -- batched damped Newton on that balance (every cell at once)
- :mod:`~sail_sim.vpp.equilibrium`  -- equilibrium method: balance + sheet search, final solve by scipy.optimize.root
- :mod:`~sail_sim.vpp.simulation`   -- the paper's simulate-and-optimise method, batched (one boat per cell and sheet)
- :mod:`~sail_sim.vpp.sheet_search` -- coarse scan + golden-section maximisation of speed over the sheet
- :mod:`~sail_sim.vpp.result`       -- :class:`PolarResult` and the VMG table
- :mod:`~sail_sim.vpp.compare`      -- cross-check of two polars
- :mod:`~sail_sim.vpp.output`       -- polar.csv / polar.json (format ``sailbot-polar/1``)
- :mod:`~sail_sim.vpp.plot`         -- polar.png (half polar, VMG-optimal points)
"""
