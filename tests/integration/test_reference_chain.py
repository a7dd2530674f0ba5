"""The core's chain against a chain written apart (``reference_chain.py``), step by step, for the
topologies T01, T02 and T03 on a hand-made trip: accelerating, cruising up 10 per mille, coasting,
braking down 10 per mille, standing. Every block's supply-side power, the auxiliary loads, the
cooling demand and the pantograph must agree to the core's cooling-loop tolerance."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from reference_chain import ReferenceChain

import railwatt


def trip() -> dict[str, list[float]]:
    t = np.arange(0.0, 331.0, 1.0)
    v = np.interp(t, [0, 60, 200, 260, 300, 331], [0, 80, 80, 70, 0, 0])
    g = np.where(t < 200, 10.0, -10.0)
    g[t < 60] = 0.0
    return {"time_s": t.tolist(), "speed_kmh": v.tolist(), "gradient_permille": g.tolist()}


CASES = [("regional_emu_15kv", "T01"), ("regional_emu_15kv_etransformer", "T02"), ("metro_750v", "T03")]


def reference_run(name: str, topology: str, season: str, wrong_season: str | None = None):
    train = copy.deepcopy(railwatt.load_train(name))
    train.get("infrastructure", {}).pop("receptivity_kw", None)  # the catenary takes everything
    assert train.get("topology", topology) == topology
    ts = railwatt.simulate(train=train, profile=trip(), season=season).timeseries
    ref = ReferenceChain(train, railwatt.load_topology(topology), wrong_season or season)
    return train, ts, ref


@pytest.mark.parametrize("name,topology", CASES)
def test_the_chain_equals_a_chain_written_apart(name: str, topology: str) -> None:
    train, ts, ref = reference_run(name, topology, "winter")
    assert (ts["gearbox_p_in_kw"] > 100).any() and (ts["gearbox_p_in_kw"] < -100).any()
    assert (ts["speed_kmh"] == 0).any()
    blocks = [b["id"] for b in railwatt.load_topology(topology)["blocks"]]
    checked = set()
    for k in range(len(ts)):
        p_ed = ts["gearbox_p_in_kw"].iat[k] * 1e3
        # the step's speed as the core evaluates it: the mean of its start and end
        v = ts["speed_kmh"].iat[k] / 3.6
        out, cooling = ref.step(p_ed, v)
        through = abs(p_ed) + abs(out["pantograph"]) + 1e3
        tol = 1e-9 * through + 1e-3
        assert ts["cooling_kw"].iat[k] * 1e3 == pytest.approx(cooling, abs=tol), (k, "cooling")
        assert ts["pantograph_kw"].iat[k] * 1e3 == pytest.approx(out["pantograph"], abs=tol), (k, "pantograph")
        for b in blocks:
            col = next((c for c in (f"{b}_p_out_kw", f"{b}_kw", f"{b}_out_kw") if c in ts), None)
            if col is None or b == "pantograph":
                continue
            assert ts[col].iat[k] * 1e3 == pytest.approx(out[b], abs=tol), (k, col)
            checked.add(col)
    assert {"motor_p_out_kw", "motor_inverter_p_out_kw", "auxiliary_load_kw", "dc_link_out_kw"} <= checked
    assert len(checked) >= 9


def test_the_reference_sees_a_wrong_season() -> None:
    _, ts, ref = reference_run("regional_emu_15kv", "T01", "winter", wrong_season="summer")
    out, _ = ref.step(ts["gearbox_p_in_kw"].iat[100] * 1e3, ts["speed_kmh"].iat[100] / 3.6)
    assert abs(ts["pantograph_kw"].iat[100] * 1e3 - out["pantograph"]) > 1e3
