"""Storage from Python and the command line."""

import json
import subprocess
import sys

import railwatt
from conftest import assert_balanced

SUMMARY_KEYS = (
    "energy_storage_charged_kwh",
    "energy_storage_discharged_kwh",
    "storage_losses_kwh",
    "soc_start",
    "soc_end",
    "soc_min",
    "energy_unserved_kwh",
)


def test_battery_train_run_reports_storage():
    r = railwatt.run(train="battery_emu_15kv")
    s = r.simulation.summary
    assert_balanced(s)
    for k in SUMMARY_KEYS:
        assert k in s
    assert s["soc_start"] == 0.8 and 0.1 - 1e-9 <= s["soc_min"] <= s["soc_end"]
    ts = r.simulation.timeseries
    for c in (
        "battery_power_kw",
        "battery_voltage_v",
        "battery_current_a",
        "battery_soc",
        "battery_soc_by_energy",
        "battery_limit",
        "battery_internal_loss_kw",
        "battery_converter_loss_kw",
    ):
        assert c in ts.columns, c
    # no storage asked for: none simulated
    none = railwatt.run(train="battery_emu_15kv", storage="none").simulation.summary
    assert none["soc_start"] is None and none["energy_storage_charged_kwh"] == 0


def test_catenary_charging_toward_a_target():
    r = railwatt.run(
        train="battery_emu_15kv",
        storage_control={"a_split": 0, "t_split": 0, "charge_target_soc": 0.85, "charge_max_power_kw": 200},
    )
    s = r.simulation.summary
    assert_balanced(s)
    assert s["soc_end"] > s["soc_start"]  # regeneration may charge beyond the target, up to soc_max
    assert s["soc_min"] >= s["soc_start"] - 0.05


def test_cli_storage_and_errors():
    cmd = [sys.executable, "-m", "railwatt", "run", "--train", "battery_emu_15kv"]
    r = subprocess.run(
        cmd + ["--charge-target-soc", "0.9", "--charge-power-kw", "150", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["soc_end"] > 0.8
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "run", "--storage", "battery"], capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 2 and "storage" in r.stderr and "no battery component" in r.stderr, r.stderr
