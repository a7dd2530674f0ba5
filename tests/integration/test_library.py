"""The library commands, train overrides, validation, and Excel inputs in the original layouts."""

import json
import subprocess
import sys

import pytest
import yaml

import railwatt
from railwatt.errors import SpecError
from railwatt.io.workbooks import read_efficiency_map, read_scenario_workbook


def cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "railwatt", *args], capture_output=True, text=True, timeout=120, cwd=cwd
    )


def test_export_change_run_round_trip(tmp_path):
    r = cli("library", "export", "regional_emu_15kv", str(tmp_path))
    assert r.returncode == 0, r.stderr
    f = tmp_path / "regional_emu_15kv.yaml"
    base = json.loads(cli("run", "--train", str(f), "--json").stdout)["energy_pantograph_net_kwh"]
    t = yaml.safe_load(f.read_text())
    t["vehicle"]["mass_t"] = 160.0
    f.write_text(yaml.safe_dump(t))
    heavier = json.loads(cli("run", "--train", str(f), "--json").stdout)["energy_pantograph_net_kwh"]
    assert heavier > base
    # --set does the same without a file
    via_set = json.loads(cli("run", "--set", "vehicle.mass_t=160", "--json").stdout)["energy_pantograph_net_kwh"]
    assert via_set == pytest.approx(heavier, rel=1e-12)
    r = cli("library", "export", "regional_emu_15kv", str(tmp_path))
    assert r.returncode == 2 and "exists already" in r.stderr
    r = cli("run", "--set", "vehicle.mass_tonnes=1")
    assert r.returncode == 2 and "vehicle.mass_tonnes" in r.stderr


def test_library_list_and_show():
    r = cli("library", "list")
    assert r.returncode == 0 and "regional_emu_15kv" in r.stdout and "regional_140" in r.stdout
    r = cli("library", "show", "T01")
    assert r.returncode == 0 and "blocks:" in r.stdout


def test_validate_lists_every_problem(tmp_path):
    t = railwatt.load_train()
    t["vehicle"]["mass_t"] = -1
    t["components"]["gearbox"]["efficiency"] = 1.3
    t["components"]["motor"]["efficiency"]["values"][2][1] = 2.0
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(t))
    r = cli("validate", str(f))
    assert r.returncode == 2
    for field in ("vehicle.mass_t", "components.gearbox.efficiency", "components.motor.efficiency.values[2][1]"):
        assert f"{f}: {field}:" in r.stdout, r.stdout
    assert "3 problems" in r.stderr
    ok = cli("validate", "python/railwatt/library/tracks/regional_140.csv", cwd=".")
    assert ok.returncode == 0 and "a valid track" in ok.stdout


def _map_workbook(path, corrupt=False):
    import openpyxl

    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "efficiencymap"
    ws["A1"] = "motor efficiency map (speed in %, power in %)"
    speeds = [0, 25, 50, 75, 100]
    for j, s in enumerate(speeds):
        ws.cell(row=3, column=2 + j, value=s)
    for i, p in enumerate([0, 50, 100]):
        ws.cell(row=4 + i, column=1, value=p)
        for j in range(len(speeds)):
            ws.cell(row=4 + i, column=2 + j, value=80 + 5 * i + j)
    if corrupt:
        ws["C5"] = "n/a"
    wb.save(path)


def test_efficiency_map_workbook_imports_and_a_bad_cell_is_named(tmp_path):
    good = tmp_path / "motor.xlsx"
    _map_workbook(good)
    m = read_efficiency_map(good)
    assert m["speed_pu"] == [0.0, 0.25, 0.5, 0.75, 1.0] and m["power_pu"] == [0.0, 0.5, 1.0]
    assert m["values"][1][2] == pytest.approx(0.87)
    # a train referring to it runs
    t = railwatt.load_train()
    t["components"]["motor"]["efficiency"] = {"file": "motor.xlsx"}
    f = tmp_path / "train.yaml"
    f.write_text(yaml.safe_dump(t))
    r = railwatt.run(train=str(f))
    assert r.simulation.summary["energy_balance_residual"] <= 1e-9
    bad = tmp_path / "bad.xlsx"
    _map_workbook(bad, corrupt=True)
    with pytest.raises(SpecError) as e:
        read_efficiency_map(bad)
    assert "efficiencymap!C5" in str(e.value) and str(bad) in str(e.value)


def test_scenario_workbook_imports_and_errors_name_the_sheet(tmp_path):
    import openpyxl

    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "General_Inputs"
    for row in (
        ("field", "value"),
        ("train", "regional_emu_15kv"),
        ("topology", "T02"),
        ("track", "regional_140"),
        ("trajectory_mode", "reduced-speed"),
        ("season", "summer"),
        ("partial_switch_off", "ON"),
    ):
        ws.append(row)
    ts = wb.create_sheet("Topology_Specification")
    ts.append(("storage", "none"))
    ts.append(("auxiliary_connection", "transformer"))
    os_ = wb.create_sheet("Output_Specification")
    os_.append(("standard_output", "time_s, speed_kmh, pantograph_kw"))
    f = tmp_path / "scenario.xlsx"
    wb.save(f)
    doc = read_scenario_workbook(f)
    assert doc["general_inputs"]["partial_switch_off"] is True
    assert doc["output_specification"]["standard_output"] == ["time_s", "speed_kmh", "pantograph_kw"]
    r = cli("run", str(f), "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["topology"] == "T02" and s["season"] == "summer" and s["plan"]["mode"] == "reduced-speed"
    wb2 = openpyxl.Workbook()
    wb2.active.title = "Inputs"
    bad = tmp_path / "bad.xlsx"
    wb2.save(bad)
    r = cli("run", str(bad))
    assert r.returncode == 2 and "General_Inputs" in r.stderr


def test_plugin_libraries_are_found_by_name(tmp_path, monkeypatch):
    from railwatt import library

    (tmp_path / "trains").mkdir()
    t = railwatt.load_train()
    t["name"] = "plugin_train"
    (tmp_path / "trains" / "plugin_train.yaml").write_text(yaml.safe_dump(t))

    class EP:
        def load(self):
            return lambda: str(tmp_path)

    monkeypatch.setattr(
        "importlib.metadata.entry_points", lambda group: [EP()] if group == library.ENTRY_POINT_GROUP else []
    )
    library._plugin_roots.cache_clear()
    assert "plugin_train" in library.names("trains")
    assert railwatt.load_train("plugin_train")["name"] == "plugin_train"
    library._plugin_roots.cache_clear()
