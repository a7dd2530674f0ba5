"""The railwatt command as a user runs it."""

import json
import subprocess
import sys

import pytest

REQUIRED = [
    "distance_km",
    "duration_s",
    "energy_pantograph_consumed_kwh",
    "energy_pantograph_regenerated_kwh",
    "energy_pantograph_net_kwh",
    "energy_wheel_traction_kwh",
    "energy_wheel_braking_kwh",
    "energy_friction_brake_kwh",
    "energy_rheostat_kwh",
    "energy_auxiliary_kwh",
    "losses_kwh",
    "wh_per_km",
    "energy_balance_residual",
    "vehicle_balance_residual",
]


def railwatt(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "railwatt", *args], capture_output=True, text=True, cwd=cwd, timeout=120
    )


def test_simulate_json_has_the_documented_keys():
    r = railwatt("simulate", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    for k in REQUIRED:
        assert k in s, k
    assert isinstance(s["losses_kwh"], dict) and "transformer" in s["losses_kwh"]
    for k, v in s.items():
        if k.startswith("energy_") and k.endswith("_kwh") and k != "energy_pantograph_net_kwh":
            assert v is None or v >= 0, k
    assert s["energy_pantograph_net_kwh"] == pytest.approx(
        s["energy_pantograph_consumed_kwh"] - s["energy_pantograph_regenerated_kwh"]
    )
    assert s["energy_balance_residual"] <= 1e-9 and s["vehicle_balance_residual"] <= 1e-9


def test_simulate_prints_a_readable_summary():
    r = railwatt("simulate")
    assert r.returncode == 0, r.stderr
    assert "Net energy at the pantograph" in r.stdout and "Wh/km" in r.stdout and "transformer" in r.stdout


def test_options_topology_season_train_profile(tmp_path):
    prof = tmp_path / "p.csv"
    prof.write_text(
        "time_s,speed_kmh,gradient_permille,tunnel,neutral_section\n0,0,0,0,0\n10,36,5,1,1\n20,36,5,1,0\n30,0,0,0,0\n"
    )
    r = railwatt(
        "simulate",
        "--topology",
        "T02",
        "--season",
        "winter",
        "--train",
        "regional_emu_15kv",
        "--profile",
        str(prof),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["topology"] == "T02" and s["season"] == "winter" and s["steps"] == 3
    assert s["energy_unserved_kwh"] > 0  # the neutral section step


def test_time_series_output_is_written(tmp_path):
    out = tmp_path / "ts.csv"
    r = railwatt("simulate", "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    head = out.read_text().splitlines()[0]
    assert head.startswith("time_s,") and "pantograph_kw" in head
    assert not list(tmp_path.glob("*.part*"))


def _bad_train(tmp_path, mutate):
    import yaml

    from railwatt.library import resolve

    t = yaml.safe_load(resolve("trains", "regional_emu_15kv").read_text())
    mutate(t)
    f = tmp_path / "bad_train.yaml"
    f.write_text(yaml.safe_dump(t))
    return f


BAD_TRAINS = {
    "missing field": (lambda t: t["vehicle"].pop("mass_t"), "vehicle.mass_t: required field 'mass_t' is missing"),
    "wrong type": (lambda t: t["vehicle"].__setitem__("mass_t", "heavy"), "vehicle.mass_t"),
    "efficiency above 1": (
        lambda t: t["components"]["motor"]["efficiency"]["values"][3].__setitem__(2, 1.7),
        "components.motor.efficiency.values[3][2]: efficiency 1.7 is outside (0, 1]",
    ),
    "axis not increasing": (
        lambda t: t["components"]["transformer"]["efficiency"]["power_pu"].__setitem__(3, 0.0),
        "components.transformer.efficiency.power_pu[3]",
    ),
    "negative mass": (lambda t: t["vehicle"].__setitem__("mass_t", -3.0), "vehicle.mass_t: -3 must be greater than 0"),
    "NaN": (
        lambda t: t["vehicle"].__setitem__("length_m", float("nan")),
        "vehicle.length_m: nan is not a finite number",
    ),
    "unknown kind": (lambda t: t["components"]["motor"].__setitem__("kind", "steam"), "components.motor.kind"),
    "unknown supply": (lambda t: t["infrastructure"].__setitem__("supply", "ac_11kv"), "infrastructure.supply"),
}


@pytest.mark.parametrize("case", sorted(BAD_TRAINS))
def test_invalid_train_gives_one_line_naming_file_and_field(tmp_path, case):
    mutate, expected = BAD_TRAINS[case]
    f = _bad_train(tmp_path, mutate)
    r = railwatt("simulate", "--train", str(f))
    assert r.returncode == 2, (r.stdout, r.stderr)
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("railwatt: error:")]
    assert lines, r.stderr
    assert any(str(f) in ln and expected in ln for ln in lines), r.stderr
    assert "Traceback" not in r.stderr


def _write(tmp_path, name, text):
    f = tmp_path / name
    f.write_text(text)
    return str(f)


def test_invalid_topology_and_profile(tmp_path):
    cyc = _write(
        tmp_path,
        "cyc.yaml",
        """name: bad
blocks:
  - {id: gearbox, kind: gearbox, feeds: motor}
  - {id: motor, kind: motor, feeds: motor_inverter}
  - {id: motor_inverter, kind: motor_inverter, feeds: dc_link}
  - {id: dc_link, kind: dc_link, feeds: transformer}
  - {id: transformer, kind: transformer, feeds: dc_link}
  - {id: pantograph, kind: pantograph}
""",
    )
    r = railwatt("simulate", "--topology", cyc)
    assert r.returncode == 2 and "cycle" in r.stderr and cyc in r.stderr, r.stderr
    back = _write(tmp_path, "back.csv", "time_s,speed_kmh\n0,0\n5,10\n3,20\n")
    r = railwatt("simulate", "--profile", back)
    assert r.returncode == 2 and "time_s[2] (row 4)" in r.stderr and "backwards" in r.stderr, r.stderr
    text = _write(tmp_path, "text.csv", "time_s,speed_kmh\n0,0\n1,fast\n")
    r = railwatt("simulate", "--profile", text)
    assert r.returncode == 2 and "speed_kmh[row 3]" in r.stderr, r.stderr
    nospeed = _write(tmp_path, "nospeed.csv", "time_s,velocity\n0,0\n")
    r = railwatt("simulate", "--profile", nospeed)
    assert r.returncode == 2 and "velocity" in r.stderr, r.stderr
    r = railwatt("simulate", "--train", "no_such_train")
    assert r.returncode == 2 and "no library train" in r.stderr, r.stderr
    yaml_err = _write(tmp_path, "broken.yaml", "name: [unclosed\n")
    r = railwatt("simulate", "--train", yaml_err)
    assert r.returncode == 2 and "not valid YAML" in r.stderr and "line" in r.stderr, r.stderr
