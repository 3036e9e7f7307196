"""The sensor nodes' parameter specs agree with the emulator cores' own defaults and ranges."""

from __future__ import annotations

import dataclasses

import pytest

from sail_sim.nodes.sensor_params import NOT_CONFIG, SENSOR_SPECS, core_config_dict
from sail_sim.sensors.errors import SensorConfigError
from sail_sim.sensors.suite import SensorSuiteConfig

FIELDS = {
    "gps": "gps", "wind_vane": "wind_vane", "imu": "imu", "water_speed": "water_speed",
}


def build(kind: str, **values: object) -> object:
    specs = SENSOR_SPECS[kind]
    full = {s.name: s.default for s in specs} | values
    return getattr(SensorSuiteConfig.from_dict({kind: core_config_dict(kind, full)}), FIELDS[kind])


@pytest.mark.parametrize("kind", sorted(SENSOR_SPECS))
def test_defaults_match_the_core(kind: str) -> None:
    cfg = build(kind)
    core_default = getattr(SensorSuiteConfig(), FIELDS[kind])
    assert cfg == core_default
    names = {f.name for f in dataclasses.fields(core_default)}
    assert {s.name for s in SENSOR_SPECS[kind]} - NOT_CONFIG == names, "every core field is a parameter"


@pytest.mark.parametrize(("kind", "spec"), [(k, s) for k in SENSOR_SPECS for s in SENSOR_SPECS[k]
                                            if s.name not in NOT_CONFIG and isinstance(s.default, float)
                                            and s.min is not None and s.max is not None],
                         ids=lambda x: getattr(x, "name", x))
def test_ranges_match_the_core(kind: str, spec) -> None:
    build(kind, **{spec.name: spec.max})
    if spec.min > 0 or spec.name != "rate_hz":
        build(kind, **{spec.name: spec.min})
    span = spec.max - spec.min
    with pytest.raises(SensorConfigError, match=spec.name):
        build(kind, **{spec.name: spec.max + 0.01 * span + 1e-6})
    if spec.name not in ("restart_speed_mps",):  # 0 means "same as the stall speed"
        with pytest.raises(SensorConfigError, match=spec.name):
            build(kind, **{spec.name: spec.min - 0.01 * span - 1e-6})


def test_dropouts_flat_list() -> None:
    cfg = build("gps", dropouts=[10.0, 20.0, 30.0, 35.0])
    assert cfg.dropouts == ((10.0, 20.0), (30.0, 35.0))
    assert build("gps").dropouts == ()
