"""VPP grid parsing and validation: ranges, lists, units, and clear errors for bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sail_sim.vpp.errors import VppInputError
from sail_sim.vpp.grid import VppGrid, parse_values


def test_range_includes_its_end_and_lists_merge_sorted_unique() -> None:
    assert parse_values("30:180:5", "twa")[:3] == [30.0, 35.0, 40.0]
    assert parse_values("30:180:5", "twa")[-1] == 180.0
    assert len(parse_values("30:180:5", "twa")) == 31
    assert parse_values("10, 6,8,6", "tws") == [6.0, 8.0, 10.0]
    assert parse_values("0:10:4", "x") == [0.0, 4.0, 8.0]  # 10 is off the step grid
    assert parse_values("1:2:0.5,5", "x") == [1.0, 1.5, 2.0, 5.0]


def test_knots_are_converted_and_degrees_become_radians() -> None:
    g = VppGrid.from_specs(tws_kn="6,12", twa_deg="45,90")
    np.testing.assert_allclose(g.tws_mps, [6 * 1852 / 3600, 12 * 1852 / 3600])
    np.testing.assert_allclose(g.twa_rad, [math.pi / 4, math.pi / 2])
    assert g.shape == (2, 2)
    tws, twa = g.cells()
    assert tws.tolist() == pytest.approx([g.tws_mps[0]] * 2 + [g.tws_mps[1]] * 2)
    assert twa.tolist() == pytest.approx([math.pi / 4, math.pi / 2] * 2)
    g2 = VppGrid.from_specs(tws_mps="3:5:1")
    np.testing.assert_allclose(g2.tws_mps, [3.0, 4.0, 5.0])
    assert VppGrid.from_specs().shape == (7, 31)  # the default grid


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"tws_kn": ""}, r"--tws-kn: the grid is empty"),
    ({"tws_kn": "   "}, r"--tws-kn: the grid is empty"),
    ({"twa_deg": ""}, r"--twa-deg: the grid is empty"),
    ({"tws_kn": "0,6"}, r"--tws-kn: 0 kn is not allowed; allowed: > 0"),
    ({"tws_mps": "-2"}, r"--tws-mps: -2 m/s is not allowed; allowed: > 0"),
    ({"twa_deg": "30:190:10"}, r"--twa-deg: 190 deg is outside \[0, 180\]"),
    ({"twa_deg": "-5,30"}, r"--twa-deg: -5 deg is outside \[0, 180\]"),
    ({"tws_kn": "6,,8"}, r"empty item between commas"),
    ({"tws_kn": "six"}, r"'six' is not a number or a range"),
    ({"twa_deg": "30:10:5"}, r"needs step > 0 and stop >= start"),
    ({"twa_deg": "30:60:0"}, r"needs step > 0"),
    ({"twa_deg": "1:2:3:4"}, r"neither a number nor a range"),
    ({"tws_kn": "nan"}, r"not finite"),
    ({"twa_deg": "0:180:0.001"}, r"points; allowed: <= 10000"),
    ({"tws_kn": "6", "tws_mps": "3"}, r"not both"),
])
def test_bad_grids_get_clear_errors(kwargs: dict, match: str) -> None:
    with pytest.raises(VppInputError, match=match):
        VppGrid.from_specs(**kwargs)


def test_grid_object_validates_too() -> None:
    with pytest.raises(VppInputError, match="tws: the grid is empty"):
        VppGrid(np.array([]), np.array([1.0]))
    with pytest.raises(VppInputError, match=r"tws: 0 m/s is not allowed"):
        VppGrid(np.array([0.0, 1.0]), np.array([1.0]))
    with pytest.raises(VppInputError, match=r"twa: 200 deg is not allowed"):
        VppGrid(np.array([1.0]), np.radians([200.0]))
