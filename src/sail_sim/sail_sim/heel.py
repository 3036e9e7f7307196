"""Roll (heel) hydrostatics and damping, body FLU: positive heel is starboard side down.

- Righting moment: ``K_h = -m g GM sin(phi)`` (a ballasted, self-righting hull:
  the GZ curve ``GM sin(phi)`` keeps positive stability to 180 deg, so a knock-down
  recovers). ``phi`` in rad, ``GM`` the transverse metacentric height in m.
- Roll damping at rest: a fraction ``zeta`` of critical, ``K_p = -2 zeta sqrt(C44 I44) p``
  with ``C44 = m g GM``. Keel, rudder and sail add their own, speed-dependent,
  roll damping through the roll-rate term in their local flow (:mod:`sail_sim.model`).
- Heel-dependent forces: the sail, keel and rudder see only the flow normal to
  their heeled plane (``cos(phi)`` of the horizontal cross-flow) and their normal
  force has a horizontal component ``cos(phi)``; the roll lever is the span
  position of the centre of effort.
"""

from __future__ import annotations

import math

from sail_sim import kernel_cache
from sail_sim.hull import G_MPS2
from sail_sim.jit import njit

kernel_cache.ensure_fresh()


@njit(cache=True, inline="always")
def righting_moment_nm(heel_rad: float, mass_kg: float, gm_m: float) -> float:
    """Hydrostatic righting moment about the body x axis (N m): ``-m g GM sin(phi)``."""
    return -mass_kg * G_MPS2 * gm_m * math.sin(heel_rad)


def roll_damping_nms(mass_kg: float, gm_m: float, roll_inertia_total_kgm2: float, zeta: float) -> float:
    """Linear roll damping coefficient (N m s/rad, >= 0) for a fraction ``zeta`` of critical damping."""
    return 2.0 * zeta * math.sqrt(mass_kg * G_MPS2 * gm_m * roll_inertia_total_kgm2)


def roll_potential_energy_j(heel_rad: float, mass_kg: float, gm_m: float) -> float:
    """Potential energy stored in a heel (J): ``m g GM (1 - cos(phi))`` (zero upright)."""
    return mass_kg * G_MPS2 * gm_m * (1.0 - math.cos(heel_rad))
