"""Regular (Airy, linear) waves: elevation, orbital velocity and acceleration, world ENU, SI.

A wave train of height ``H`` (peak to trough, m), period ``T`` (s), travelling
towards the ENU direction ``to_enu_rad`` (CCW from east), in deep water unless a
depth is given (then the finite-depth dispersion ``w^2 = g k tanh(k h)`` is solved):

    zeta(t, x)  = a cos(k d.x - w t + phase),              a = H / 2
    u_h(t,x,z)  = a w f(z) cos(k d.x - w t + phase) d       (horizontal orbital velocity)
    du_h/dt     = a w^2 f(z) sin(k d.x - w t + phase) d

with ``f(z) = cosh(k (z + h)) / sinh(k h)`` (``e^{k z}`` in deep water), ``z <= 0``
below the mean surface. :mod:`sail_sim.model` uses the orbital velocity in the
relative water velocity of hull, keel and rudder, and the acceleration for the
first-order Froude-Krylov force ``rho A(x) du_h/dt`` integrated along the hull.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sail_sim import kernel_cache
from sail_sim.hull import G_MPS2
from sail_sim.jit import njit

kernel_cache.ensure_fresh()

WAVE_VECTOR_LEN = 7
"""Length of :meth:`AiryWave.as_vector`: [a, w, k, d_e, d_n, phase, depth (0 = deep)]."""


def wavenumber(omega_radps: float, depth_m: float | None) -> float:
    """Wave number k (rad/m) from the dispersion relation; deep water when ``depth_m`` is None."""
    k0 = omega_radps * omega_radps / G_MPS2
    if depth_m is None:
        return k0
    k = max(k0, omega_radps / math.sqrt(G_MPS2 * depth_m))
    for _ in range(50):
        t = math.tanh(k * depth_m)
        f = G_MPS2 * k * t - omega_radps * omega_radps
        df = G_MPS2 * (t + k * depth_m * (1.0 - t * t))
        step = f / df
        k -= step
        if abs(step) < 1e-12 * k:
            break
    return k


@dataclass(frozen=True, slots=True)
class AiryWave:
    """One regular wave train (SI; direction where the waves travel TO, ENU yaw, rad)."""

    height_m: float = 0.0
    period_s: float = 1.0
    to_enu_rad: float = 0.0
    phase_rad: float = 0.0
    depth_m: float | None = None

    @property
    def amplitude_m(self) -> float:
        return 0.5 * self.height_m

    @property
    def omega_radps(self) -> float:
        return 2.0 * math.pi / self.period_s

    @property
    def k_radpm(self) -> float:
        return wavenumber(self.omega_radps, self.depth_m)

    @property
    def wavelength_m(self) -> float:
        return 2.0 * math.pi / self.k_radpm

    def as_vector(self) -> np.ndarray:
        """The kernel's wave vector; all zeros (no wave) when the height is 0."""
        if self.height_m <= 0.0:
            return np.zeros(WAVE_VECTOR_LEN)
        return np.array([
            self.amplitude_m, self.omega_radps, self.k_radpm,
            math.cos(self.to_enu_rad), math.sin(self.to_enu_rad), self.phase_rad, self.depth_m or 0.0,
        ])

    def elevation_m(self, t_s: float, east_m: np.ndarray, north_m: np.ndarray) -> np.ndarray:
        """Surface elevation (m) at ENU positions."""
        w = self.as_vector()
        ph = w[2] * (w[3] * np.asarray(east_m) + w[4] * np.asarray(north_m)) - w[1] * t_s + w[5]
        eta_m: np.ndarray = w[0] * np.cos(ph)
        return eta_m

    def orbital(self, t_s: float, east_m: float, north_m: float, z_m: float = 0.0
                ) -> tuple[float, float, float, float]:
        """Horizontal orbital velocity and acceleration ``(u_e, u_n, a_e, a_n)`` (m/s, m/s^2) at one point."""
        return orbital_enu(self.as_vector(), t_s, east_m, north_m, z_m)


@njit(cache=True, inline="always")
def orbital_enu(wave: np.ndarray, t_s: float, east_m: float, north_m: float, z_m: float
                ) -> tuple[float, float, float, float]:
    """Kernel form of :meth:`AiryWave.orbital`; ``wave`` is :meth:`AiryWave.as_vector`, ``z_m <= 0``."""
    a = wave[0]
    if a == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    w = wave[1]
    k = wave[2]
    h = wave[6]
    if h > 0.0:
        f = math.cosh(k * (z_m + h)) / math.sinh(k * h)
    else:
        f = math.exp(k * min(z_m, 0.0))
    ph = k * (wave[3] * east_m + wave[4] * north_m) - w * t_s + wave[5]
    vel = a * w * f * math.cos(ph)
    acc = a * w * w * f * math.sin(ph)
    return vel * wave[3], vel * wave[4], acc * wave[3], acc * wave[4]
