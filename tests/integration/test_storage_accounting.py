"""Studies with storage that answer truthfully: the storage's change of state is valued at the
pantograph, the default control holds its charge for the stretches without catenary, catenary
charging settles without a limit cycle, and a train without storage gets no traction off the wire."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import railwatt
from conftest import assert_balanced, edited_track
from railwatt.labels import label

BATTERY = "battery_emu_15kv"


def corrected(s: dict) -> float:
    value = s["energy_pantograph_net_corrected_kwh"]
    assert value is not None, s["warnings"]
    return float(value)


@pytest.fixture(scope="module")
def battery_runs() -> dict[str, dict]:
    return {
        "none": railwatt.run(train=BATTERY, storage="none").simulation.summary,
        "sustaining": railwatt.run(train=BATTERY).simulation.summary,
        "split": railwatt.run(train=BATTERY, charge_sustaining=False).simulation.summary,
    }


def test_a_battery_does_not_save_what_it_drains(battery_runs):
    none, sus, split = battery_runs["none"], battery_runs["sustaining"], battery_runs["split"]
    for s in (sus, split):
        assert_balanced(s)
    # the split control empties the battery under the wire: its raw net looks 24 % cheaper
    assert split["soc_end"] < 0.2 and split["energy_pantograph_net_kwh"] < 0.8 * none["energy_pantograph_net_kwh"]
    # with the battery brought back it costs more than no battery (round-trip losses), and says so
    assert corrected(split) > none["energy_pantograph_net_kwh"]
    assert any("went from 0.800 to 0.114" in w and "corrected" in w for w in split["warnings"])
    # the default holds the charge: within 1 % of the train without battery, either way
    assert abs(sus["soc_end"] - 0.8) < 0.03
    assert corrected(sus) == pytest.approx(none["energy_pantograph_net_kwh"], rel=0.01)
    assert corrected(sus) < corrected(split)
    # per-km figures use the corrected energy
    for s in (sus, split):
        assert s["wh_per_km"] == pytest.approx(corrected(s) * 1e3 / s["distance_km"], rel=1e-12)
        assert s["energy_storage_change_kwh"] == pytest.approx(
            s["energy_storage_charged_kwh"] - s["energy_storage_discharged_kwh"] - s["storage_losses_kwh"], abs=1e-9
        )
    assert none["energy_pantograph_net_corrected_kwh"] is None and none["energy_storage_change_kwh"] is None


def test_the_correction_is_what_recharging_at_standstill_costs(battery_runs):
    """Oracle: a separate run of the train standing still under the catenary, charging from the
    end state of the split run back to 0.8 at the storage's mean power, less the same standstill
    with the battery already at 0.8. It goes through the time loop and its ledger, not through the
    restoration code."""
    split = battery_runs["split"]
    unit = split["storage"][0]
    t = np.arange(0.0, 4 * 3600.0 + 1.0)
    standstill = {"time_s": t, "speed_kmh": np.zeros_like(t)}
    control = {
        "charge_sustaining": False,
        "a_split": 0.0,
        "t_split": 0.0,
        "charge_target_soc": 0.8,
        "charge_max_power_kw": unit["mean_power_kw"],
    }

    def stand(soc: float) -> dict:
        sets = [("train.components.battery.soc_initial", soc)]
        return railwatt.simulate(train=BATTERY, profile=standstill, overrides=sets, storage_control=control).summary

    charging, idle = stand(unit["soc_end"]), stand(0.8)
    assert charging["soc_end"] == pytest.approx(0.8, abs=1e-6)
    recharge = charging["energy_pantograph_net_kwh"] - idle["energy_pantograph_net_kwh"]
    assert recharge > -split["energy_storage_change_kwh"]  # more than it stores: the path's losses
    assert corrected(split) - split["energy_pantograph_net_kwh"] == pytest.approx(recharge, rel=1e-6)


def test_a_double_layer_capacitor_is_valued_both_ways():
    sus = railwatt.run(train="tram_dlc_750v", track="tram_line").simulation.summary
    split = railwatt.run(train="tram_dlc_750v", track="tram_line", charge_sustaining=False).simulation.summary
    # ended fuller: the surplus is credited, less than it holds; ended emptier: the refill costs more
    for s in (sus, split):
        assert_balanced(s)
        change = s["energy_storage_change_kwh"]
        correction = corrected(s) - s["energy_pantograph_net_kwh"]
        assert correction * change < 0
        assert abs(correction) < abs(change) if change > 0 else abs(correction) > abs(change)
    assert sus["soc_end"] > 0.8 > split["soc_end"]


def gap_track(tmp_path: Path, start_km: float, end_km: float) -> Path:
    return edited_track(tmp_path, "electrified", lambda r: 0 if start_km <= float(r["distance_km"]) < end_km else 1)


def soc_before(ts, km: float) -> float:
    i = int(np.searchsorted(ts["position_m"].to_numpy(), km * 1e3))
    return float(ts["battery_soc"].to_numpy()[i - 1])


def test_the_default_control_keeps_the_charge_an_unelectrified_stretch_needs(tmp_path):
    track = gap_track(tmp_path, 38.0, 44.0)
    sus = railwatt.run(train=BATTERY, track=track).simulation
    split = railwatt.run(train=BATTERY, track=track, charge_sustaining=False).simulation
    # the split control arrives nearly empty and leaves demand unserved off the wire
    assert soc_before(split.timeseries, 38.0) < 0.3
    assert split.summary["energy_unserved_kwh"] > 10.0
    # charge-sustaining arrives with its charge and does not run empty in the stretch
    assert soc_before(sus.timeseries, 38.0) > 0.79
    assert sus.summary["soc_min"] > 0.3
    assert sus.summary["energy_unserved_kwh"] < 0.1 * split.summary["energy_unserved_kwh"]
    for s in (sus.summary, split.summary):
        assert_balanced(s)
        if s["energy_unserved_kwh"] > 0:
            assert s["energy_unserved_unelectrified_kwh"] == s["energy_unserved_kwh"]
            assert any("unelectrified" in w and "neutral" not in w for w in s["warnings"])


def test_catenary_charging_settles_on_its_target():
    def go(power: float, sustaining: bool) -> railwatt.SimulationResult:
        control = {"charge_sustaining": sustaining, "charge_target_soc": 0.85, "charge_max_power_kw": power}
        return railwatt.run(train=BATTERY, storage_control=control).simulation

    for sustaining in (True, False):
        with_charging, without = go(300.0, sustaining), go(0.0, sustaining)
        # compared at the same end state: charging from the wire costs at most 0.5 %
        assert corrected(with_charging.summary) <= 1.005 * corrected(without.summary)
        # no sawtooth: the battery power does not reverse by more than 50 kW step after step
        d = np.diff(with_charging.timeseries["battery_power_kw"].to_numpy())
        reversals = int(np.sum((d[1:] * d[:-1] < 0) & (np.abs(d[1:]) > 50) & (np.abs(d[:-1]) > 50)))
        assert reversals <= 10, reversals
        assert with_charging.summary["storage"][0]["soc_end"] >= 0.85 - 1e-6


def test_a_train_without_storage_gets_no_traction_off_the_wire(tmp_path):
    # the stretch starts at a station: the train cannot leave it
    with pytest.raises(railwatt.SimulationError, match=r"km 38\.000 \(no catenary here and no traction without it"):
        railwatt.run(train="regional_emu_15kv", track=gap_track(tmp_path, 38.0, 44.0))
    # a stretch entered at speed is coasted: no traction power planned there, nothing unserved but
    # the auxiliaries, named as unelectrified
    track = gap_track(tmp_path, 69.5, 70.0)
    for mode in ("coasting", "energy-optimal"):
        r = railwatt.run(train="regional_emu_15kv", track=track, mode=mode).simulation
        ts = r.timeseries
        off = ts["position_m"].to_numpy() >= 69.5e3
        assert off.any() and np.all(ts["power_wheel_kw"].to_numpy()[off] <= 1e-6), mode
        s = r.summary
        assert 0 < s["energy_unserved_kwh"] == s["energy_unserved_unelectrified_kwh"]
        assert any("on unelectrified stretches" in w for w in s["warnings"])


def test_the_workbook_carries_the_warnings(tmp_path):
    import openpyxl

    from railwatt.report import write_outputs

    r = railwatt.run(train=BATTERY, charge_sustaining=False)
    write_outputs(tmp_path, ("xlsx",), r.simulation, plan=r.plan)
    wb = openpyxl.load_workbook(tmp_path / "results.xlsx", read_only=True)
    rows = [tuple(c.value for c in row) for row in wb["Summary"].iter_rows()]
    warnings = [row[1] for row in rows if row[0] == "Warnings"]
    assert warnings == r.simulation.summary["warnings"] and any("went from 0.800" in w for w in warnings)
    quantities = {row[0] for row in rows}
    assert {label("energy_pantograph_net_corrected_kwh"), label("energy_storage_change_kwh")} <= quantities
