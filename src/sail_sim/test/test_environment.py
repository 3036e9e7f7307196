"""Wind, gust, current and wave fields built from plain dicts (sail_sim.environment)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sail_msgs_py.frames import wind_from_deg_to_enu
from sail_sim.environment import environment_from_config
from sail_sim.errors import EnvironmentConfigError, SailbotError
from sail_sim.wind import GaussMarkovGusts


def test_calm_by_default() -> None:
    s = environment_from_config({}, seed=0).sample(10.0, [0.0, 5.0], [1.0, 2.0])
    assert s.wind_enu_mps.shape == (2, 2) and not s.wind_enu_mps.any()
    assert not s.current_enu_mps.any() and s.wave.height_m == 0.0


def test_constant_wind_and_current_directions() -> None:
    env = environment_from_config({"wind": {"from_deg": 0, "speed_mps": 5},
                                   "current": {"to_deg": 90, "speed_mps": 0.4}}, seed=0)
    s = env.sample(0.0, 0.0, 0.0)
    np.testing.assert_allclose(s.wind_enu_mps[0], [0.0, -5.0], atol=1e-12)  # from north blows south
    np.testing.assert_allclose(s.current_enu_mps[0], [0.4, 0.0], atol=1e-12)  # to east


def _gusts(seed: int = 7) -> GaussMarkovGusts:
    return GaussMarkovGusts(speed_sigma_mps=1.0, speed_tau_s=10.0, dir_sigma_rad=0.2, dir_tau_s=30.0, seed=seed)


def test_gusts_are_seeded_and_independent_of_sampling() -> None:
    a, b, c = _gusts(), _gusts(), _gusts(8)
    dense = [a.at(t) for t in np.arange(0.0, 900.0, 0.05)]
    assert len(dense) > 100
    assert b.at(873.21) == pytest.approx(a.at(873.21), abs=0.0)  # b sampled once, far ahead
    assert b.at(3.3) == a.at(3.3)
    assert c.at(873.21) != a.at(873.21)


def test_gust_statistics() -> None:
    g = _gusts(11)
    t = np.arange(0.0, 20000.0, 1.0)
    s = np.array([g.at(x)[0] for x in t])
    d = np.array([g.at(x)[1] for x in t])
    assert np.std(s) == pytest.approx(1.0, rel=0.15)
    assert np.std(d) == pytest.approx(0.2, rel=0.2)
    assert abs(np.mean(s)) < 0.15
    # first-order Gauss-Markov: autocorrelation exp(-lag/tau)
    lag = 10
    rho = np.corrcoef(s[:-lag], s[lag:])[0, 1]
    assert rho == pytest.approx(math.exp(-1.0), abs=0.08)


def test_gusts_change_speed_and_direction_of_the_wind() -> None:
    env = environment_from_config({"wind": {"from_deg": 90, "speed_mps": 6,
                                            "gusts": {"speed_sigma_mps": 1.0, "dir_sigma_deg": 10}}}, seed=3)
    w = np.array([env.sample(t, 0.0, 0.0).wind_enu_mps[0] for t in np.arange(0, 600, 1.0)])
    sp = np.hypot(w[:, 0], w[:, 1])
    ang = np.degrees(np.arctan2(w[:, 1], w[:, 0]))  # base: towards west, 180 deg
    assert 0.5 < np.std(sp) < 1.6 and abs(np.mean(sp) - 6.0) < 0.6
    assert 3.0 < np.std(np.mod(ang, 360.0) - 180.0) < 20.0


def _write_stations(path: Path) -> Path:
    rows = ["t_s,station,east_m,north_m,speed_mps,from_deg"]
    for t, (s_a, s_b) in zip((0.0, 100.0), ((4.0, 8.0), (6.0, 8.0)), strict=True):
        rows.append(f"{t},A,0,0,{s_a},0")
        rows.append(f"{t},B,1000,0,{s_b},90")
    path.write_text("\n".join(rows) + "\n")
    return path


def test_station_wind_interpolates_in_time_and_space(tmp_path: Path) -> None:
    _write_stations(tmp_path / "w.csv")
    env = environment_from_config({"wind": {"stations_csv": "w.csv"}}, seed=0, base_dir=tmp_path)
    s = env.sample(50.0, [0.0, 1000.0, 500.0], [0.0, 0.0, 0.0])
    np.testing.assert_allclose(s.wind_enu_mps[0], wind_from_deg_to_enu(0.0, 5.0), atol=1e-9)  # midway in time
    np.testing.assert_allclose(s.wind_enu_mps[1], wind_from_deg_to_enu(90.0, 8.0), atol=1e-9)
    # half way between: equal weights, vector average
    want = 0.5 * (np.array(wind_from_deg_to_enu(0.0, 5.0)) + np.array(wind_from_deg_to_enu(90.0, 8.0)))
    np.testing.assert_allclose(s.wind_enu_mps[2], want, atol=1e-9)
    # held constant after the last record
    np.testing.assert_allclose(env.sample(1e4, 0.0, 0.0).wind_enu_mps[0], wind_from_deg_to_enu(0.0, 6.0), atol=1e-9)


def test_station_csv_errors_name_the_file(tmp_path: Path) -> None:
    p = tmp_path / "bad.csv"
    p.write_text("t_s,station,east_m,north_m,speed_mps\n0,A,0,0,3\n")
    with pytest.raises(EnvironmentConfigError, match="from_deg"):
        environment_from_config({"wind": {"stations_csv": str(p)}})
    p.write_text("t_s,station,east_m,north_m,speed_mps,from_deg\n0,A,0,0,fast,3\n")
    with pytest.raises(EnvironmentConfigError, match="line 2"):
        environment_from_config({"wind": {"stations_csv": str(p)}})


def test_current_stations_weighted_by_the_two_nearest() -> None:
    cfg = {"current": {"stations": [
        {"east_m": 0, "north_m": 0, "to_deg": 90, "speed_mps": 1.0},
        {"east_m": 100, "north_m": 0, "to_deg": 90, "speed_mps": 0.0},
        {"east_m": 5000, "north_m": 0, "to_deg": 0, "speed_mps": 2.0},
    ]}}
    env = environment_from_config(cfg)
    c = env.sample(0.0, [25.0, 0.0], [0.0, 0.0]).current_enu_mps
    # 25 m from A, 75 m from B: weights 1/25^2 : 1/75^2 = 9 : 1; the far station is ignored
    assert c[0, 0] == pytest.approx(0.9, abs=1e-9) and c[0, 1] == pytest.approx(0.0, abs=1e-9)
    assert c[1, 0] == pytest.approx(1.0, abs=1e-6)


def test_waves_config() -> None:
    env = environment_from_config({"waves": {"height_m": 0.3, "period_s": 3.5, "from_deg": 180}})
    assert env.wave.amplitude_m == 0.15
    assert env.wave.to_enu_rad == pytest.approx(math.pi / 2)  # from south travels north
    assert env.wave_vector[0] == 0.15


@pytest.mark.parametrize(("cfg", "message"), [
    ({"wind": {"from_deg": 0, "speed_kn": 200}}, "m.yaml: environment.wind.speed_kn: 200: a number in [0, 116.631] kn"),
    ({"wind": {"from_deg": 0, "speed_mps": -1}}, "m.yaml: environment.wind.speed_mps: -1: a number in [0, 60] m/s"),
    ({"wind": {"speed_mps": 3}}, "m.yaml: environment.wind.from_deg: (missing): a number in [-360, 360] deg"),
    ({"wind": {"from_deg": 0, "speed_mps": 3, "gusts": {"speed_tau_s": 0}}},
     "m.yaml: environment.wind.gusts.speed_tau_s: 0: a number in (0, 3600] s"),
    ({"current": {"to_deg": 0, "speed_mps": 1, "from_deg": 3}},
     "m.yaml: environment.current.from_deg: 3: an unknown key; allowed: to_deg, speed_mps"),
    ({"waves": {"height_m": 1, "period_s": 3}},
     "m.yaml: environment.waves.to_deg: None: exactly one of to_deg (where they travel) or from_deg"),
    ({"waves": {"height_m": 5, "period_s": 2, "to_deg": 0}},
     "m.yaml: environment.waves.height_m: 5.0: at most 1/7 of the wavelength 6.24 m (the breaking limit)"),
    ({"tide": {}}, "m.yaml: environment.tide: {}: an unknown key; allowed: wind, current, waves"),
    # plausible ranges: what the physics can honour (issue 17)
    ({"wind": {"from_deg": 0, "speed_mps": 1e6}},
     "m.yaml: environment.wind.speed_mps: 1000000.0: a number in [0, 60] m/s"),
    ({"current": {"to_deg": 0, "speed_mps": 1e4}},
     "m.yaml: environment.current.speed_mps: 10000.0: a number in [0, 5] m/s"),
    ({"current": {"stations": [{"east_m": 0, "north_m": 0, "to_deg": 0, "speed_mps": 6}]}},
     "m.yaml: environment.current.stations[0].speed_mps: 6: a number in [0, 5] m/s"),
    ({"waves": {"height_m": 31, "period_s": 20, "to_deg": 0}},
     "m.yaml: environment.waves.height_m: 31: a number in [0, 30] m"),
])
def test_bad_config_names_the_file_field_value_and_range(cfg: dict, message: str) -> None:
    with pytest.raises(EnvironmentConfigError) as ei:
        environment_from_config(cfg, source="m.yaml", path="environment")
    assert str(ei.value).startswith(message)
    assert isinstance(ei.value, SailbotError)


def test_the_plausible_limits_themselves_are_accepted() -> None:
    env = environment_from_config({"wind": {"from_deg": 0, "speed_mps": 60}, "current": {"to_deg": 0, "speed_kn": 9.7},
                                   "waves": {"height_m": 30, "period_s": 30, "from_deg": 0}})
    assert env.wave.height_m == 30.0 and math.hypot(*env.wind.base.velocity(0.0, np.zeros(1), np.zeros(1))[0]) == 60.0


def test_station_csv_speeds_are_held_to_the_plausible_range(tmp_path: Path) -> None:
    p = tmp_path / "gale.csv"
    p.write_text("t_s,station,east_m,north_m,speed_mps,from_deg\n0,A,0,0,61,3\n")
    with pytest.raises(EnvironmentConfigError, match=r"gale\.csv: line 2\.speed_mps: 61\.0: a number in \[0, 60\] m/s"):
        environment_from_config({"wind": {"stations_csv": str(p)}})


def test_gust_grid_and_lookup_are_the_numpy_scalar_arithmetic() -> None:
    """The gust process drawn in Python floats and looked up in its lists gives the bits of the same
    operations on numpy scalars (what the grid's arrays hold and the compiled loops interpolate)."""
    from sail_sim.wind import CHUNK

    g = GaussMarkovGusts(0.6, 30.0, math.radians(6.0), 120.0, seed=5)
    ts = [0.0, 0.05, 12.345, 409.55, 409.6, 409.65, 1234.5678, 2 * CHUNK * 0.1 + 0.03]
    got = [g.at(t) for t in ts]
    speed, direction = g.grid_until(max(ts))
    assert speed.size == direction.size > 2 * CHUNK
    # the reference: the process on numpy scalars, from the same seed and draws
    rng = np.random.default_rng([5, 0x6A57])
    first = rng.standard_normal(2)
    ref = [[0.6 * first[0]], [math.radians(6.0) * first[1]]]
    while len(ref[0]) < speed.size:
        xi = rng.standard_normal((2, CHUNK))
        for j, (tau, sigma) in enumerate(((30.0, 0.6), (120.0, math.radians(6.0)))):
            a = math.exp(-0.1 / tau)
            b = sigma * math.sqrt(1.0 - a * a)
            x = ref[j][-1]
            for e in xi[j]:
                x = a * x + b * e
                ref[j].append(x)
    np.testing.assert_array_equal(speed, np.array(ref[0]))
    np.testing.assert_array_equal(direction, np.array(ref[1]))
    for t, (gs, gd) in zip(ts, got, strict=True):
        x = t / 0.1
        k = int(x)
        f = x - k
        want = (speed[k] * (1.0 - f) + speed[k + 1] * f, direction[k] * (1.0 - f) + direction[k + 1] * f)
        assert type(gs) is float and (gs.hex(), gd.hex()) == (float(want[0]).hex(), float(want[1]).hex())


def test_gust_grid_arrays_grow_by_doubling_and_hold_the_lists_values() -> None:
    """Each extension copies the new points only (buffers that double): the arrays handed to the compiled
    loops are views whose earlier values never change, and they always equal the grid's lists."""
    from sail_sim.wind import CHUNK

    g = GaussMarkovGusts(0.6, 30.0, math.radians(6.0), 120.0, seed=9)
    views = []
    for chunk in range(1, 12):
        speed, direction = g.grid_until(chunk * CHUNK * 0.1)
        views.append((speed, speed.copy(), direction, direction.copy()))
        np.testing.assert_array_equal(speed, np.array(g._speed))
        np.testing.assert_array_equal(direction, np.array(g._dir))
        capacity = g._buf_s.size
        assert speed.size <= capacity < 2 * speed.size + 1 and g._buf_d.size == capacity
        assert speed.base is not None and direction.base is not None  # views, not a copy of the grid
    for speed, speed0, direction, direction0 in views:  # later growth left every earlier view alone
        np.testing.assert_array_equal(speed, speed0)
        np.testing.assert_array_equal(direction, direction0)
