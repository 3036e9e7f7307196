"""Full-circle wing coefficients and the wing force convention (sail_sim.wing)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sail_sim.wing import (
    FoilCoefficients,
    cl_cd,
    helmbold_slope_per_rad,
    viterna_cd_max,
    wing_force,
)

AR_E = 4.0
COEFFS = FoilCoefficients(helmbold_slope_per_rad(AR_E), AR_E, 0.01, math.radians(16.0), math.radians(3.0),
                          viterna_cd_max(2.0))


def test_helmbold_slope_limits() -> None:
    a0 = 0.9 * 2 * math.pi
    # large AR tends to the 2-D slope, and to the lifting-line form a0 / (1 + a0 / (pi AR))
    assert helmbold_slope_per_rad(1e6) == pytest.approx(a0, rel=1e-5)
    ll = a0 / (1 + a0 / (math.pi * 20.0))
    assert helmbold_slope_per_rad(20.0) == pytest.approx(ll, rel=0.01)
    # very low AR: slender-wing theory pi AR / 2
    assert helmbold_slope_per_rad(0.2) == pytest.approx(math.pi * 0.2 / 2, rel=0.05)


def test_zero_lift_at_zero_alpha_and_symmetry() -> None:
    al = np.radians(np.linspace(-180, 180, 3601))
    cl, cd = cl_cd(al, COEFFS)
    cl_neg, cd_neg = cl_cd(-al, COEFFS)
    assert cl_cd(0.0, COEFFS)[0] == 0.0
    np.testing.assert_allclose(cl, -cl_neg, atol=1e-12)
    np.testing.assert_allclose(cd, cd_neg, atol=1e-12)
    assert np.all(cd >= COEFFS.cd0 - 1e-12)


def test_attached_slope_and_induced_drag() -> None:
    a = math.radians(4.0)
    cl, cd = cl_cd(a, COEFFS)
    assert cl == pytest.approx(COEFFS.slope_per_rad * a, rel=1e-9)
    assert cd == pytest.approx(COEFFS.cd0 + cl**2 / (math.pi * AR_E), rel=1e-9)


def test_continuous_over_the_full_circle_and_stalls() -> None:
    al = np.radians(np.linspace(-180, 180, 36001))  # 0.01 deg steps
    cl, cd = cl_cd(al, COEFFS)
    assert np.max(np.abs(np.diff(cl))) < 0.01
    assert np.max(np.abs(np.diff(cd))) < 0.01
    # peak lift near the stall angle, then loss of lift
    i_max = int(np.argmax(cl))
    assert 10.0 < math.degrees(al[i_max]) < 20.0
    assert cl_cd(math.radians(30.0), COEFFS)[0] < 0.8 * cl[i_max]
    # flat plate at 90 deg: no lift, maximum drag
    cl90, cd90 = cl_cd(math.pi / 2, COEFFS)
    assert abs(cl90) < 1e-12
    assert cd90 == pytest.approx(COEFFS.cd_max + COEFFS.cd0, rel=1e-12)
    # wraps: 190 deg is -170 deg
    np.testing.assert_allclose(cl_cd(math.radians(190), COEFFS), cl_cd(math.radians(-170), COEFFS), atol=1e-12)


@pytest.mark.parametrize("te_deg", [10.0, -10.0])
def test_lift_side_follows_the_flow(te_deg: float) -> None:
    """A rudder deflected to port (+) in a flow going aft pushes the stern to starboard (Y < 0), and vice versa."""
    args = (1025.0, 0.5, *COEFFS.as_tuple())
    fx, fn, alpha = wing_force(-2.0, 0.0, math.radians(te_deg), *args)
    assert alpha == pytest.approx(math.radians(te_deg), abs=1e-12)
    assert math.copysign(1.0, fn) == -math.copysign(1.0, te_deg)
    assert fx < 0.0  # drag acts along the flow (aft)
    # lift is perpendicular to the flow: the force's component across the flow is C_L q A
    q_a = 0.5 * 1025.0 * 4.0 * 0.5
    cl, cd = cl_cd(math.radians(te_deg), COEFFS)
    assert fn == pytest.approx(-cl * q_a, rel=1e-9)
    assert fx == pytest.approx(-cd * q_a, rel=1e-9)


def test_lift_does_no_work_on_the_flow() -> None:
    """The force minus drag is perpendicular to the relative flow, at any angle."""
    args = (1.225, 10.0, *COEFFS.as_tuple())
    rng = np.random.default_rng(3)
    for _ in range(200):
        wx, wn = rng.normal(size=2) * 5
        te = rng.uniform(-math.pi, math.pi)
        fx, fn, alpha = wing_force(wx, wn, te, *args)
        _cl, cd = cl_cd(alpha, COEFFS)
        sp = math.hypot(wx, wn)
        q_a = 0.5 * 1.225 * sp**2 * 10.0
        assert fx * wx + fn * wn == pytest.approx(cd * q_a * sp, rel=1e-9, abs=1e-9)


def test_cloth_luffing_band() -> None:
    """A cloth sail: no lift and no lift slope at zero angle of attack; full slope past twice the band."""
    luff = math.radians(5.0)
    cloth = FoilCoefficients(COEFFS.slope_per_rad, AR_E, 0.05, math.radians(20.0), math.radians(3.0), 1.2, luff)
    assert cl_cd(0.0, cloth)[0] == 0.0
    small = math.radians(1.0)
    assert abs(cl_cd(small, cloth)[0]) < 0.1 * cl_cd(small, COEFFS)[0]  # luffing: hardly any lift
    a = math.radians(12.0)
    assert cl_cd(a, cloth)[0] == pytest.approx(cloth.slope_per_rad * (a - luff), rel=1e-9)
    al = np.radians(np.linspace(-180, 180, 36001))
    cl, _cd = cl_cd(al, cloth)
    assert np.max(np.abs(np.diff(cl))) < 0.01  # still continuous
    slope = np.diff(cl) / np.diff(al)
    assert np.max(np.abs(np.diff(slope))) < 0.05  # and its slope too (C1 ramp)
    np.testing.assert_allclose(cl, -cl_cd(-al, cloth)[0], atol=1e-12)
