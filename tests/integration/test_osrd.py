"""OSRD RailJSON rolling stock imported as railwatt trains: the imported train's effort and
resistance, evaluated by the core in a simulation, equal the RailJSON curves; every file with an
electric mode imports and plans; odd files are refused or flagged with the field named.

The test inputs are OSRD's (LGPL-3.0, ../shared/data/reference/osrd/rolling_stocks/ with their
notice)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import railwatt
from railwatt.errors import SpecError
from railwatt.io.osrd import import_osrd

FILES = Path(__file__).resolve().parents[3] / "shared" / "data" / "reference" / "osrd" / "rolling_stocks"
if not FILES.is_dir():
    # the project's shared data sits beside the checkout (in CI too); a lone clone has none
    if os.environ.get("CI"):
        raise RuntimeError(f"the OSRD test rolling stocks are not at {FILES}")
    pytest.skip(f"no OSRD test rolling stocks at {FILES}", allow_module_level=True)
ELECTRIC = {
    "dual-mode_rolling_stock.json": "25000V",
    "electric_rolling_stock.json": "25000V",
    "example_rolling_stock_1.json": "25000V",  # its default mode is thermal
    "example_rolling_stock_2_energy_sources.json": "25000V",
}
THERMAL_ONLY = [
    "fast_rolling_stock.json",
    "fast_rolling_stock_high_gamma.json",
    "short_fast_rolling_stock.json",
    "short_slow_rolling_stock.json",
    "slow_rolling_stock.json",
]


def railjson(name):
    return json.loads((FILES / name).read_text())


def core_forces(train, v_mps):
    """Resistance and largest traction force, kN, as the core computes them for a train running
    at ``v_mps`` on the level."""
    s = railwatt.simulate(train=train, profile={"time_s": [0, 1, 2], "speed_kmh": [v_mps * 3.6] * 3})
    row = s.timeseries.iloc[0]
    return row["force_resistance_kn"], row["force_traction_max_kn"]


def test_every_test_file_is_known():
    assert sorted(p.name for p in FILES.glob("*.json")) == sorted(
        [*ELECTRIC, *THERMAL_ONLY, "example_rolling_stock_3.json"]
    )


@pytest.mark.parametrize("name", sorted(ELECTRIC))
def test_an_electric_rolling_stock_keeps_its_effort_and_resistance(name):
    rs = railjson(name)
    imp = import_osrd(FILES / name)
    assert imp.mode == ELECTRIC[name]
    curve = rs["effort_curves"]["modes"][imp.mode]["default_curve"]
    davis = rs["rolling_resistance"]
    for v in (0.0, 10.0, 20.0, 40.0):
        # standing, a train has no running resistance: its Davis A is what it has as it starts
        moving = max(v, 1e-6)
        resistance, _ = core_forces(imp.train, moving)
        expected = davis["A"] + davis["B"] * moving + davis["C"] * moving**2
        assert resistance * 1e3 == pytest.approx(expected, rel=1e-9), (v, resistance)
        _, effort = core_forces(imp.train, v)
        # RailJSON efforts are linear between their points and level past the last
        assert effort * 1e3 == pytest.approx(np.interp(v, curve["speeds"], curve["max_efforts"]), rel=1e-9), v
    v = imp.train["vehicle"]
    assert v["mass_t"] * 1e3 == rs["mass"] and v["length_m"] == rs["length"]
    assert v["max_speed_kmh"] == pytest.approx(rs["max_speed"] * 3.6, rel=1e-12)
    assert v["rotating_mass_factor"] == pytest.approx(rs["inertia_coefficient"] - 1, abs=1e-12)
    assert v["comfort"] == {
        "max_acceleration_mps2": rs["comfort_acceleration"],
        "max_deceleration_mps2": rs["gamma"]["value"],
    }


@pytest.mark.parametrize("name", sorted(ELECTRIC))
def test_an_imported_train_plans_and_runs(name):
    imp = import_osrd(FILES / name)
    r = railwatt.run(train=imp.train)
    s = r.simulation.summary
    assert s["energy_balance_residual"] <= 1e-9 and s["energy_pantograph_net_kwh"] > 0
    assert r.simulation.timeseries["speed_kmh"].max() <= imp.train["vehicle"]["max_speed_kmh"] + 1e-6


def test_a_mode_can_be_chosen_and_brings_its_chain():
    imp = import_osrd(FILES / "electric_rolling_stock.json", mode="1500V")
    assert imp.mode == "1500V" and imp.train["infrastructure"]["supply"] == "dc_1500v"
    assert "intercity_1500v" in imp.train["source"]
    with pytest.raises(SpecError, match=r"no mode '3000V' \(its modes: 1500V, 25000V\)"):
        import_osrd(FILES / "electric_rolling_stock.json", mode="3000V")


@pytest.mark.parametrize("name", THERMAL_ONLY)
def test_a_thermal_rolling_stock_is_refused_unless_asked_for(name):
    with pytest.raises(SpecError, match="effort_curves.modes: has no electric mode"):
        import_osrd(FILES / name)
    imp = import_osrd(FILES / name, mode="thermal", chain="regional_emu_15kv")
    assert any("thermal mode" in w for w in imp.warnings)
    railwatt.run(train=imp.train)


def test_a_thermal_mode_is_the_envelope_of_its_curves():
    rs = railjson("dual-mode_rolling_stock.json")
    mode = rs["effort_curves"]["modes"]["thermal"]
    curves = [mode["default_curve"], *(c["curve"] for c in mode["curves"])]
    imp = import_osrd(FILES / "dual-mode_rolling_stock.json", mode="thermal", chain="regional_emu_15kv")
    for v in (0.0, 5.0, 10.0, 20.0, 30.0):
        _, effort = core_forces(imp.train, v)
        best = max(np.interp(v, c["speeds"], c["max_efforts"]) for c in curves)
        assert effort * 1e3 == pytest.approx(best, rel=1e-9), v


def test_odd_rolling_stock_is_flagged_or_refused_with_the_field_named():
    imp = import_osrd(FILES / "example_rolling_stock_2_energy_sources.json")
    assert any("rolling_resistance.C: implausible" in w for w in imp.warnings), imp.warnings
    # no efforts at all: nothing to import
    with pytest.raises(SpecError, match=r"default_curve.max_efforts: 0 efforts for 17 speeds"):
        import_osrd(FILES / "example_rolling_stock_3.json")
    # coefficients per kg, as newer RailJSON files give them
    rs = railjson("electric_rolling_stock.json")
    rs["rolling_resistance"] = {"type": "davis", "A": 0.006, "B": 0.00022, "C": 0.0000133}
    with pytest.raises(SpecError, match=r"rolling_resistance.A: 0.006 N is implausible .* per kg"):
        import_osrd(rs)
    rs = railjson("electric_rolling_stock.json")
    rs["mass"] = -5
    with pytest.raises(SpecError, match=r"mass: -5 kg is outside"):
        import_osrd(rs)


def test_the_import_command_writes_a_train_of_ones_own(tmp_path):
    out = tmp_path / "train.yaml"
    cmd = [sys.executable, "-m", "railwatt", "import", "osrd", str(FILES / "electric_rolling_stock.json")]
    r = subprocess.run([*cmd, "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert out.read_text().startswith("# Imported by railwatt") and "yours to edit" in out.read_text()
    r = subprocess.run([*cmd, "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "exists already (use --force to overwrite)" in r.stderr
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "validate", str(out)], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0 and "a valid train" in r.stdout, r.stdout + r.stderr
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "import", "osrd", str(FILES / "slow_rolling_stock.json"), "--out", "x"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2 and "slow_rolling_stock.json: effort_curves.modes: has no electric mode" in r.stderr
