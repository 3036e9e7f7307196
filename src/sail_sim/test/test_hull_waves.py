"""Hull resistance, added mass, heel hydrostatics and Airy waves."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sail_sim.heel import righting_moment_nm
from sail_sim.hull import G_MPS2, crossflow_yn, hull_speed_mps, ittc57_cf, lamb_k_factors, resistance_curve_n
from sail_sim.waves import AiryWave, wavenumber

FC8 = dict(rho=1025.0, lwl_m=7.1, wetted_m2=13.8, form_factor=0.1, vol_m3=1.395, cr_max=0.15, fn_half=0.5,
           cr_exp=7.0)


def test_ittc57_line() -> None:
    assert ittc57_cf(1e7) == pytest.approx(0.003, rel=1e-12)
    assert ittc57_cf(1e9) == pytest.approx(0.075 / 49.0, rel=1e-12)
    assert ittc57_cf(10.0) == ittc57_cf(1e5)  # floored, never singular


def test_hull_speed_of_first_class_8() -> None:
    assert hull_speed_mps(7.10) == pytest.approx(3.33, abs=0.01)  # BOATS.md


def test_resistance_rises_steeply_towards_hull_speed() -> None:
    vh = hull_speed_mps(7.1)
    u = np.linspace(0.0, 1.3 * vh, 400)
    r = resistance_curve_n(u, **FC8)
    assert r[0] == 0.0
    assert np.all(np.diff(r) > 0.0)
    # the resistance-speed exponent n = dlnR/dlnU grows from ~2 (friction) to > 4 near hull speed
    def exponent(x: float) -> float:
        r1, r2 = resistance_curve_n(np.array([x, 1.01 * x]), **FC8)
        return math.log(r2 / r1) / math.log(1.01)
    assert 1.7 < exponent(0.3 * vh) < 2.3
    assert exponent(1.0 * vh) > 4.0
    # at hull speed the wave-making part dominates the friction
    rf = 0.5 * 1025 * 13.8 * 1.1 * ittc57_cf(vh * 7.1 / 1.19e-6) * vh**2
    assert r[np.searchsorted(u, vh)] > 2.0 * rf


def test_lamb_k_factors_limits() -> None:
    # a (semi-)sphere: k1 = k2 = 1/2, k' = 0
    k1, k2, kp = lamb_k_factors(2.0, 2.0 / 3.0 * math.pi * 0.9999)
    assert k1 == pytest.approx(0.5, abs=1e-3)
    assert k2 == pytest.approx(0.5, abs=1e-3)
    assert kp == pytest.approx(0.0, abs=1e-3)
    # slender: L/D = 10 (Newman, Marine Hydrodynamics, table 4.2: 0.0207, 0.960, 0.883)
    k1, k2, kp = lamb_k_factors(10.0, 2.0 / 3.0 * math.pi * 5.0 * 0.25)
    assert (k1, k2, kp) == pytest.approx((0.0207, 0.960, 0.883), abs=2e-3)


def test_crossflow_opposes_sway_and_yaw() -> None:
    y, n = crossflow_yn(0.5, 0.0, 1025.0, 0.8, 0.3, 7.0)
    assert y == pytest.approx(-0.5 * 1025 * 0.8 * 0.3 * 7.0 * 0.25, rel=1e-9)
    assert abs(n) < 1e-9
    y, n = crossflow_yn(0.0, 0.1, 1025.0, 0.8, 0.3, 7.0)
    assert abs(y) < 1e-9 and n < 0.0


def test_righting_moment() -> None:
    assert righting_moment_nm(0.0, 1430.0, 1.3) == 0.0
    k = righting_moment_nm(math.radians(10.0), 1430.0, 1.3)
    assert k == pytest.approx(-1430 * G_MPS2 * 1.3 * math.sin(math.radians(10)), rel=1e-12)
    assert righting_moment_nm(-0.2, 1.0, 1.0) == -righting_moment_nm(0.2, 1.0, 1.0)


def test_wave_dispersion() -> None:
    w = 2 * math.pi / 3.5
    assert 2 * math.pi / wavenumber(w, None) == pytest.approx(G_MPS2 * 3.5**2 / (2 * math.pi), rel=1e-12)
    # finite depth: satisfies w^2 = g k tanh(k h); shallow limit c = sqrt(g h)
    k = wavenumber(w, 3.0)
    assert w * w == pytest.approx(G_MPS2 * k * math.tanh(3.0 * k), rel=1e-10)
    k = wavenumber(2 * math.pi / 60.0, 2.0)
    assert (2 * math.pi / 60.0) / k == pytest.approx(math.sqrt(G_MPS2 * 2.0), rel=1e-3)


def test_airy_orbital_velocity_and_elevation() -> None:
    wave = AiryWave(height_m=0.3, period_s=3.5, to_enu_rad=math.radians(30.0))
    a, w, k = 0.15, 2 * math.pi / 3.5, wave.k_radpm
    ts = np.linspace(0.0, 3.5, 200)
    vel = np.array([wave.orbital(t, 0.0, 0.0, 0.0)[:2] for t in ts])
    speed = np.hypot(vel[:, 0], vel[:, 1])
    assert speed.max() == pytest.approx(a * w, rel=1e-3)
    # along the travel direction; in phase with the crest
    ang = np.arctan2(vel[:, 1], vel[:, 0])
    along = np.abs(np.cos(ang - math.radians(30.0)))
    assert np.all(along[speed > 1e-6] > 1 - 1e-9)
    assert wave.elevation_m(0.0, np.array([0.0]), np.array([0.0]))[0] == pytest.approx(a)
    # decays as e^{kz} with depth; acceleration is the time derivative of the velocity
    assert wave.orbital(0.0, 0.0, 0.0, -1.0)[0] / wave.orbital(0.0, 0.0, 0.0, 0.0)[0] == pytest.approx(math.exp(-k))
    dt = 1e-5
    num = (wave.orbital(0.7 + dt, 1.0, 2.0)[0] - wave.orbital(0.7 - dt, 1.0, 2.0)[0]) / (2 * dt)
    assert wave.orbital(0.7, 1.0, 2.0)[2] == pytest.approx(num, rel=1e-6)
