"""The Python API on the embedded library: DataFrames, summaries, balances."""

import numpy as np
import pandas as pd
import pytest

import railwatt
from conftest import assert_balanced


def test_default_run_returns_dataframe_and_summary(default_result):
    r = default_result
    assert isinstance(r.timeseries, pd.DataFrame)
    assert len(r.timeseries) == r.summary["steps"] > 4000
    for col in (
        "time_s",
        "speed_kmh",
        "force_wheel_kn",
        "pantograph_kw",
        "transformer_loss_kw",
        "dc_link_in_kw",
        "rheostat_kw",
        "force_friction_kn",
        "adhesion_utilisation",
        "auxiliary_kw",
        "cooling_kw",
    ):
        assert col in r.timeseries.columns, col
    assert_balanced(r.summary)
    assert abs(r.summary["distance_km"] - 70.0) < 0.05


def test_a_run_without_time_series_has_the_same_summary(default_result):
    # what `railwatt simulate --json` does without --out, so that a long trace fits in memory
    lean = railwatt.simulate(timeseries=False)
    assert lean.timeseries.empty
    assert lean.summary == default_result.summary
    planned = railwatt.run(timeseries=False)
    assert planned.simulation.timeseries.empty and planned.plan is not None
    assert planned.simulation.summary == railwatt.run().simulation.summary


def test_summary_totals_match_the_time_series(default_result):
    ts, s = default_result.timeseries, default_result.summary
    dt = ts["duration_s"].to_numpy()
    p = ts["pantograph_kw"].to_numpy()
    consumed = float(np.sum(np.where(p > 0, p, 0.0) * dt)) / 3600
    assert consumed == pytest.approx(s["energy_pantograph_consumed_kwh"], rel=1e-12)
    loss = float(np.sum(ts["motor_loss_kw"] * dt)) / 3600
    assert loss == pytest.approx(s["losses_kwh"]["motor"], rel=1e-12)
    # the pantograph balance, recomputed here from the columns
    ed = float(np.sum(ts["power_electrodynamic_kw"] * dt)) / 3600
    losses = sum(s["losses_kwh"].values())
    rhs = ed + losses + s["energy_auxiliary_kwh"] + s["energy_rheostat_kwh"] - s["energy_unserved_kwh"]
    assert s["energy_pantograph_net_kwh"] == pytest.approx(rhs, rel=1e-9)


@pytest.mark.parametrize("topology", ["T01", "T02"])
@pytest.mark.parametrize("season", ["summer", "winter", "autumn-spring"])
def test_library_configurations_balance(topology, season):
    r = railwatt.simulate(topology=topology, season=season)
    assert_balanced(r.summary)
    assert r.summary["topology"] == topology
    assert all(v >= 0 for v in r.summary["losses_kwh"].values())


def test_profile_from_a_dataframe_and_speed_in_mps():
    t = np.arange(0, 121, 1.0)
    v = np.minimum(t * 0.5, 20.0)
    v[-20:] = np.linspace(20.0, 0.0, 20)
    r = railwatt.simulate(profile=pd.DataFrame({"time_s": t, "speed_mps": v}))
    assert_balanced(r.summary)
    assert r.summary["steps"] == 120


def test_noisy_measured_trace_is_smoothed_and_reported():
    rng = np.random.default_rng(7)
    t = np.arange(0, 601, 1.0)
    clean = np.clip(np.minimum(t * 0.6, 30.0), 0, None) * np.clip((600 - t) / 60, 0, 1)
    noisy = np.clip(clean + rng.normal(0, 0.3, t.size), 0, None) * 3.6
    noisy[0] = noisy[-1] = 0.0
    r = railwatt.simulate(profile=pd.DataFrame({"time_s": t, "speed_kmh": noisy}))
    sm = r.summary["smoothing"]
    assert sm["applied"] and sm["window_s"] > 0
    assert 0.3 < sm["noise_estimate_kmh"] < 2.0  # 0.3 m/s = 1.08 km/h
    assert sm["rms_change_kmh"] > 0
    assert_balanced(r.summary)
    # the planned example needs no smoothing
    clean_run = railwatt.simulate()
    assert not clean_run.summary["smoothing"]["applied"]
    # and smoothing can be turned off
    off = railwatt.simulate(profile=pd.DataFrame({"time_s": t, "speed_kmh": noisy}), smoothing="none")
    assert not off.summary["smoothing"]["applied"]


def test_train_given_as_a_dict_with_an_override():
    train = railwatt.load_train("regional_emu_15kv")
    base = railwatt.simulate(train=train).summary["energy_wheel_traction_kwh"]
    train["vehicle"]["mass_t"] = 150.0
    heavier = railwatt.simulate(train=train).summary["energy_wheel_traction_kwh"]
    assert heavier > base


def test_results_are_bit_identical_between_runs():
    a = railwatt.simulate(season="winter").timeseries
    b = railwatt.simulate(season="winter").timeseries
    assert a.equals(b)
