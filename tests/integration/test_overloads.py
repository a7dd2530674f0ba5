"""A block run beyond its efficiency map is named: where the map holds its last value, the run says
so instead of extending it silently."""

from __future__ import annotations

import railwatt


def test_a_block_run_beyond_its_map_is_named():
    # the auxiliary converters (2 x 120 kW, maps to 1.25 x) carry 55 kW plus cooling: 2 x 20 kW is too little
    s = railwatt.simulate(overrides=["train.components.auxiliary_converter.p_max_kw=20"]).summary
    over = {o["id"]: o for o in s["overloads"]}
    assert set(over) == {"auxiliary_converter"}
    assert over["auxiliary_converter"]["steps"] == s["steps"]  # every step: the load never drops
    assert over["auxiliary_converter"]["peak_load_pu"] > 55.0 / 40.0
    assert any(w.startswith("auxiliary_converter ran beyond its efficiency map") for w in s["warnings"])


def test_the_default_run_stays_within_its_maps():
    s = railwatt.run().simulation.summary
    assert s["overloads"] == [] and not any("beyond its efficiency map" in w for w in s["warnings"])
