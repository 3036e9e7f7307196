"""The stored ORC sail curves (data/orc_curves.json) are exactly what PCHIP gives on today's tables."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from sail_sim import sailplan


def test_stored_curves_equal_pchip_bit_for_bit() -> None:
    stored = json.loads(sailplan.CURVES_PATH.read_text())
    assert set(stored) == set(sailplan.ORC_TABLES)
    for kind in sailplan.ORC_TABLES:
        lift, drag = sailplan.pchip_curve(kind)
        got_l, got_d = sailplan.sail_curve(kind)
        assert got_l.tobytes() == lift.tobytes() and got_d.tobytes() == drag.tobytes(), (
            f"{kind}: data/orc_curves.json is stale; run: python -c 'from sail_sim.sailplan import write_curves; "
            "write_curves()'")
        assert np.count_nonzero(lift) > 100


def test_a_table_that_differs_from_the_stored_one_is_resampled(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    main = sailplan.ORC_TABLES["main"]
    changed = (main[0], tuple(v * 1.1 for v in main[1]), main[2])
    monkeypatch.setitem(sailplan.ORC_TABLES, "main", changed)
    sailplan._stored_curves.cache_clear()
    try:
        lift, _ = sailplan.sail_curve("main")
        assert lift.tobytes() == sailplan.pchip_curve("main")[0].tobytes()
        assert np.max(lift) > 1.1 * 1.4
    finally:
        sailplan._stored_curves.cache_clear()


def test_building_a_simulator_imports_no_scipy_interpolate() -> None:
    code = ("import sys; from sail_sim.boat import load_boat; from sail_sim.simulator import Simulator; "
            "s = Simulator(load_boat('first_class_8')); s.advance(2, 0.0, 0.5); s.outputs(); "
            "print('scipy.interpolate' in sys.modules, 'matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]
