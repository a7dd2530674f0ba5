"""The energy flows along the chain, from the diagram's own data: every inner node balances, and
the diagram's terminals equal the ledger's totals, which the core sums apart (the net pantograph
energy, the wheel's traction and electrodynamic braking, each block's loss, the auxiliaries, the
rheostat, unserved demand)."""

from __future__ import annotations

import pytest

import railwatt
from railwatt.report.flows import CATENARY, PHASES, UNSERVED, WHEEL, chain_flows, node_balance

GAP = {"track": "regional_140", "overrides": ["track.rows[5].electrified=false", "track.rows[6].electrified=false"]}
CASES = {
    "regional": {"train": "regional_emu_15kv"},
    "battery": {"train": "battery_emu_15kv"},
    "tram with DLC": {"train": "tram_dlc_750v", "track": "tram_line"},
    "metro": {"train": "metro_750v", "track": "yizhuang_metro"},
    "battery, catenary gap": {"train": "battery_emu_15kv", **GAP},
}


@pytest.fixture(scope="module", params=list(CASES))
def run(request):
    return railwatt.run(**CASES[request.param]).simulation


def total(flows, source=None, target=None):
    return sum(v for a, b, v in flows if (source is None or a == source) and (target is None or b == target))


def test_every_inner_node_balances(run):
    flows = chain_flows(run.timeseries, run.summary["chain"])
    assert flows["traction"] and flows["braking"]
    for phase in PHASES:
        through = total(flows[phase])
        for node, imbalance in node_balance(flows[phase]).items():
            assert abs(imbalance) <= 1e-9 * through, (phase, node, imbalance)


def test_the_terminals_equal_the_ledger(run):
    s = run.summary
    flows = chain_flows(run.timeseries, s["chain"])
    both = flows["traction"] + flows["braking"]
    tol = {"rel": 1e-9, "abs": 1e-9}
    net = total(both, source=CATENARY) - total(both, target=CATENARY)
    assert net == pytest.approx(s["energy_pantograph_net_kwh"], **tol)
    assert total(flows["traction"], target=WHEEL) - total(flows["traction"], source=WHEEL) == pytest.approx(
        s["energy_wheel_traction_kwh"], **tol
    )
    assert total(flows["braking"], source=WHEEL) == pytest.approx(s["energy_electrodynamic_brake_kwh"], **tol)
    for block, kwh in s["losses_kwh"].items():
        assert total(both, target=f"loss:{block}") == pytest.approx(kwh, **tol), block
    loads = [n["id"] for n in s["chain"] if n["kind"] in ("auxiliary_load", "onboard_battery_load")]
    into_loads = sum(total(both, target=i) for i in loads)
    assert into_loads == pytest.approx(s["energy_auxiliary_kwh"], **tol)
    rheostat = [n["id"] for n in s["chain"] if n["kind"] == "rheostat"]
    assert sum(total(both, target=i) for i in rheostat) == pytest.approx(s["energy_rheostat_kwh"], **tol)
    assert total(both, source=UNSERVED) == pytest.approx(s["energy_unserved_kwh"], **tol)


def test_the_gap_case_leaves_demand_unserved():
    s = railwatt.run(**CASES["battery, catenary gap"]).simulation.summary
    assert s["energy_unserved_kwh"] > 0.1 and s["energy_storage_discharged_kwh"] > 1.0
