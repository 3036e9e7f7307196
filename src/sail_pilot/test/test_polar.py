"""The polar reader and its interpolation, on small hand-written polars."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sail_pilot.errors import PolarError
from sail_pilot.polar import Polar, interp1

CSV = """tws_mps,30,45,90,150,180
2,,1.0,2.0,1.5,1.0
4,,2.0,3.0,2.5,2.0
"""


def _json_doc() -> dict:
    return {
        "format": "sailbot-polar/1", "boat": "tiny", "method": "hand", "model_version": "0",
        "tws_mps": [2.0, 4.0], "twa_deg": [30, 45, 90, 150, 180],
        "boat_speed_mps": [[None, 1.0, 2.0, 1.5, 1.0], [None, 2.0, 3.0, 2.5, 2.0]],
        "sheet_rad": [[None, 0.2, 0.6, 1.2, 1.5], [None, 0.1, 0.5, 1.1, 1.5]],
        "heel_rad": [[0, 0.1, 0.1, 0, 0], [0, 0.2, 0.2, 0, 0]],
        "leeway_rad": [[0, 0.05, 0.03, 0, 0], [0, 0.05, 0.03, 0, 0]],
        "rudder_rad": [[0, 0, 0, 0, 0], [0, 0, 0, 0, 0]],
        "converged": [[False, True, True, True, True], [False, True, True, True, True]],
        "vmg": [
            {"tws_mps": 2.0, "upwind_twa_deg": 50.0, "upwind_vmg_mps": 0.9,
             "downwind_twa_deg": 150.0, "downwind_vmg_mps": 1.3},
            {"tws_mps": 4.0, "upwind_twa_deg": 40.0, "upwind_vmg_mps": 1.6,
             "downwind_twa_deg": 170.0, "downwind_vmg_mps": 2.1},
        ],
    }


@pytest.fixture
def polar_dir(tmp_path):
    (tmp_path / "polar.csv").write_text(CSV)
    (tmp_path / "polar.json").write_text(json.dumps(_json_doc()))
    return tmp_path


def test_csv_bilinear_interpolation_and_clamping(polar_dir) -> None:
    p = Polar.load(polar_dir / "polar.csv")
    assert p.boat_speed_mps(2.0, math.radians(90)) == pytest.approx(2.0)
    assert p.boat_speed_mps(3.0, math.radians(90)) == pytest.approx(2.5)  # halfway in TWS
    # halfway in TWS and a third of the way from 90 to 150 deg: (2.5 * 2/3 + 2.0 * 1/3)
    assert p.boat_speed_mps(3.0, math.radians(110)) == pytest.approx(2.5 * 2 / 3 + 2.0 / 3)
    assert p.boat_speed_mps(3.0, math.radians(-110)) == p.boat_speed_mps(3.0, math.radians(110))  # symmetric
    assert p.boat_speed_mps(10.0, math.radians(90)) == pytest.approx(3.0)  # clamped at the top TWS
    assert p.boat_speed_mps(0.5, math.radians(90)) == pytest.approx(2.0)  # clamped at the bottom TWS
    assert p.sheet_rad(3.0, 1.0) != p.sheet_rad(3.0, 1.0)  # NaN: the CSV has no trim
    assert not p.has_sheet


def test_not_converged_cells_are_left_out(polar_dir) -> None:
    p = Polar.load(polar_dir / "polar.csv")
    assert math.isnan(p.boat_speed_mps(2.0, math.radians(30)))  # on a not-converged cell
    assert math.isnan(p.boat_speed_mps(2.0, math.radians(10)))  # clamped onto it
    # between 30 (empty) and 45 deg only the 45 deg corner counts
    assert p.boat_speed_mps(2.0, math.radians(40)) == pytest.approx(1.0)


def test_json_sheet_and_vmg_angles_interpolated_in_tws(polar_dir) -> None:
    p = Polar.load(polar_dir)  # the folder: JSON preferred
    assert p.boat == "tiny" and p.has_sheet
    assert p.sheet_rad(3.0, math.radians(90)) == pytest.approx(0.55)
    assert p.sheet_rad(2.0, math.radians(120)) == pytest.approx(0.9)
    assert math.degrees(p.best_upwind_twa_rad(3.0)) == pytest.approx(45.0)
    assert math.degrees(p.best_downwind_twa_rad(3.5)) == pytest.approx(165.0)
    assert math.degrees(p.best_upwind_twa_rad(9.0)) == pytest.approx(40.0)  # clamped
    assert p.best_upwind_vmg_mps(2.0) == pytest.approx(0.9)
    assert p.extra["heel_rad"][1, 2] == pytest.approx(0.2)


def test_vmg_angles_computed_from_the_grid_without_a_table(polar_dir) -> None:
    p = Polar.load(polar_dir / "polar.csv")
    # upwind: 45 deg (1.0 * cos 45 = 0.71) beats 90 deg (0); downwind: 180 deg (1.0) vs 150 (1.30)
    assert math.degrees(p.best_upwind_twa_rad(2.0)) == pytest.approx(45.0)
    assert p.best_upwind_vmg_mps(2.0) == pytest.approx(1.0 * math.cos(math.radians(45)))
    assert math.degrees(p.best_downwind_twa_rad(2.0)) == pytest.approx(150.0)
    assert p.best_downwind_vmg_mps(4.0) == pytest.approx(2.5 * math.cos(math.radians(30)))


def test_save_round_trips(polar_dir, tmp_path) -> None:
    p = Polar.load(polar_dir)
    csv_path, json_path = p.save(tmp_path / "out")
    q = Polar.load(json_path)
    r = Polar.load(csv_path)
    for pol in (q, r):
        assert pol.boat_speed_mps(3.3, 1.7) == pytest.approx(p.boat_speed_mps(3.3, 1.7))
    assert q.sheet_rad(3.3, 1.7) == pytest.approx(p.sheet_rad(3.3, 1.7))
    assert q.best_downwind_twa_rad(3.0) == pytest.approx(p.best_downwind_twa_rad(3.0))
    assert csv_path.read_text().splitlines()[1] == "2,,1,2,1.5,1"


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("tws,30\n2,1\n", "header must start with 'tws_mps'"),
        ("tws_mps,30,45\n2,1\n", "line 2 has 2 cells, expected 3"),
        ("tws_mps,30,45\n2,1,x\n", "line 2"),
        ("tws_mps,30,45\n4,1,1\n2,1,1\n", "strictly increasing"),
        ("tws_mps,30,200\n2,1,1\n", r"\[0, 180\] deg"),
        ("tws_mps,30,45\n2,,\n", "no converged cell"),
    ],
)
def test_bad_csv_names_the_problem(tmp_path, text, match) -> None:
    f = tmp_path / "polar.csv"
    f.write_text(text)
    with pytest.raises(PolarError, match=match) as e:
        Polar.load(f)
    assert str(f) in str(e.value)


def test_bad_json_and_paths(tmp_path) -> None:
    doc = _json_doc()
    doc["format"] = "other/2"
    (tmp_path / "polar.json").write_text(json.dumps(doc))
    with pytest.raises(PolarError, match="format = 'other/2'"):
        Polar.load(tmp_path)
    doc = _json_doc()
    doc["sheet_rad"] = [[0.1, 0.2]]
    (tmp_path / "polar.json").write_text(json.dumps(doc))
    with pytest.raises(PolarError, match=r"sheet_rad has shape \(1, 2\), expected \(2, 5\)"):
        Polar.load(tmp_path)
    (tmp_path / "empty").mkdir()
    with pytest.raises(PolarError, match=r"no polar\.json or polar\.csv"):
        Polar.load(tmp_path / "empty")
    with pytest.raises(PolarError, match="does not exist"):
        Polar.load(tmp_path / "nope.csv")


def _bits(x: float) -> str:
    return float(x).hex()


_val = st.floats(-1e3, 1e3) | st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0])


@given(st.lists(st.floats(-50.0, 50.0), min_size=1, max_size=8, unique=True), st.data())
def test_interp1_gives_numpys_bits(xs: list[float], data: st.DataObject) -> None:
    """The polar's one-point interpolation against numpy.interp: inside, at the grid points, beyond the
    ends, NaN and infinite abscissae, non-finite ordinates, a single point."""
    xs = sorted(xs)
    ys = data.draw(st.lists(_val, min_size=len(xs), max_size=len(xs)))
    x = data.draw(st.sampled_from(xs) | st.floats(-60.0, 60.0) | st.sampled_from([math.nan, math.inf, -math.inf]))
    assert _bits(interp1(x, xs, ys)) == _bits(float(np.interp(x, np.array(xs), np.array(ys))))


@given(st.floats(0.0, 30.0) | st.sampled_from([0.0, 2.0, 6.0, 12.0]), st.floats(-7.0, 7.0))
def test_bilinear_lookup_matches_a_numpy_searchsorted_bracket(tws: float, twa_rad: float) -> None:
    """Polar lookups bracket the grid with bisect on lists: the same cells and weights as numpy's
    searchsorted on the arrays (the code before), so the same bits."""
    twa = np.radians([30.0, 45.0, 60.0, 90.0, 120.0, 150.0, 180.0])
    p = Polar([2.0, 4.0, 6.0, 8.0, 12.0], twa, np.outer([1.0, 2.0, 3.0, 3.5, 4.0], np.ones(twa.size)))

    def bracket(grid: np.ndarray, x: float) -> tuple[int, int, float]:
        if grid.size == 1 or x <= grid[0]:
            return 0, 0, 0.0
        if x >= grid[-1]:
            return grid.size - 1, grid.size - 1, 0.0
        hi = int(np.searchsorted(grid, x, side="right"))
        return hi - 1, hi, float((x - grid[hi - 1]) / (grid[hi] - grid[hi - 1]))

    a = abs(math.remainder(twa_rad, 2.0 * math.pi))
    assert p._bracket(p._tws_list, tws) == bracket(p.tws_mps, tws)
    assert p._bracket(p._twa_list, a) == bracket(p.twa_rad, a)


@given(st.floats(0.0, 30.0) | st.sampled_from([2.0, 6.0, 12.0]), st.floats(-7.0, 7.0), st.data())
def test_lookups_on_lists_give_the_bits_of_numpy_scalars(tws: float, twa_rad: float, data: st.DataObject) -> None:
    """Speed, sheet and reef lookups read lists of the grids: the bits of the same bilinear weights on the
    arrays' numpy scalars (the code before), empty cells skipped alike."""
    twa = np.radians([30.0, 45.0, 60.0, 90.0, 120.0, 150.0, 180.0])
    cell = st.floats(0.0, 1.0) | st.just(math.nan)
    grids = [np.array(data.draw(st.lists(st.lists(cell, min_size=7, max_size=7), min_size=5, max_size=5)))
             for _ in range(3)]
    grids[0][0, 0] = 1.0  # a polar needs one converged cell
    p = Polar([2.0, 4.0, 6.0, 8.0, 12.0], twa, grids[0], sheet_rad=grids[1], reef=grids[2])

    def old(arr: np.ndarray) -> float:
        i0, i1, fi = p._bracket(p._tws_list, tws)
        j0, j1, fj = p._bracket(p._twa_list, abs(math.remainder(twa_rad, 2.0 * math.pi)))
        num = den = 0.0
        for i, wi in ((i0, 1.0 - fi), (i1, fi)):
            for j, wj in ((j0, 1.0 - fj), (j1, fj)):
                v, w = arr[i, j], wi * wj
                if w > 0.0 and math.isfinite(v):
                    num += w * v
                    den += w
        return float(num / den) if den > 1e-12 else math.nan

    got = (p.boat_speed_mps(tws, twa_rad), p.sheet_rad(tws, twa_rad), p.reef_fraction(tws, twa_rad))
    assert [_bits(g) for g in got] == [_bits(old(a)) for a in grids]
    assert all(type(g) is float for g in got)
    assert not (p.speed_mps.flags.writeable or p.reef.flags.writeable)  # the lists cannot go stale
