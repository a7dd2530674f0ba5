"""A train as the original tool's folder of component workbooks (C00_vehicle.xlsx ... C30):
written, read back to the same document (types included) and the same results to the bit; read
from workbooks made by hand in the manual's layout; every problem named by file and cell."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import openpyxl
import pytest

import railwatt
from railwatt.io.inputs import load_train


def typed(x: Any) -> Any:
    """A document with every leaf's type beside it, so that 122 and 122.0 differ."""
    if isinstance(x, dict):
        return {k: typed(v) for k, v in x.items()}
    if isinstance(x, list):
        return [typed(v) for v in x]
    return (type(x).__name__, x)


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "railwatt", *args], capture_output=True, text=True)


@pytest.mark.parametrize("name", ["regional_emu_15kv", "battery_emu_15kv", "freight_traxx_15kv"])
def test_round_trip_gives_the_same_document_and_the_same_bits(tmp_path: Path, name: str) -> None:
    folder = tmp_path / name
    out = cli("export", "opeus", name, "--out", str(folder))
    assert out.returncode == 0, out.stderr
    assert (folder / "C00_vehicle.xlsx").is_file() and (folder / "C30_infrastructure.xlsx").is_file()
    back = tmp_path / f"{name}.yaml"
    out = cli("import", "opeus", str(folder), "--out", str(back))
    assert out.returncode == 0, out.stderr
    original = load_train(name).doc
    again = load_train(back).doc
    assert typed(again) == typed(original)
    a = railwatt.simulate(train=original)
    b = railwatt.simulate(train=again)
    assert a.summary == b.summary
    assert list(a.timeseries.columns) == list(b.timeseries.columns)
    for col in a.timeseries.columns:
        assert np.array_equal(a.timeseries[col].to_numpy(), b.timeseries[col].to_numpy(), equal_nan=True), col


def test_the_ids_of_table_1_name_the_files(tmp_path: Path) -> None:
    files = railwatt.export_opeus(load_train("tram_dlc_750v").doc, tmp_path / "t")
    names = {f.name for f in files}
    # motor C05 (induction), inverter C07 (Si), DLC C20 and its converter C19, line inductor C15
    assert {"C05_motor.xlsx", "C07_motor_inverter.xlsx", "C20_dlc.xlsx", "C19_dlc_converter.xlsx"} <= names
    assert "C15_line_inductor.xlsx" in names
    ws = openpyxl.load_workbook(tmp_path / "t" / "C05_motor.xlsx")["parameters"]
    rows = {r[0]: r[1:] for r in ws.iter_rows(values_only=True)}
    assert rows["p_max_kw"][1] == "kW" and rows["speed_max_rpm"][1] == "rpm"
    assert rows["efficiency"] == ("efficiencymap", "per_unit")


def _manual_folder(tmp_path: Path) -> Path:
    """A train's folder as a user of the original tool makes it: by hand, maps in per cent, no
    efficiency row (the sheet alone), a 1-D curve for the transformer."""
    src = tmp_path / "src"
    railwatt.export_opeus(load_train("regional_emu_15kv").doc, src)
    folder = tmp_path / "hand"
    folder.mkdir()
    for f in src.iterdir():
        wb = openpyxl.load_workbook(f)
        new = openpyxl.Workbook()
        new.remove(new.active)
        for ws in wb.worksheets:
            out = new.create_sheet(ws.title)
            for row in ws.iter_rows(values_only=True):
                out.append(row)
        params = new["parameters"]
        for row in list(params.iter_rows()):
            if row[0].value == "efficiency" and isinstance(row[1].value, str):
                params.delete_rows(row[0].row)
        if "efficiencymap" in new.sheetnames:
            for row in new["efficiencymap"].iter_rows(min_row=2, min_col=2):
                for c in row:
                    c.value = c.value * 100.0
        new.save(folder / f.name)
    return folder


def test_workbooks_made_by_hand_in_the_manual_layout_are_read(tmp_path: Path) -> None:
    folder = _manual_folder(tmp_path)
    train = railwatt.import_opeus(folder)
    original = load_train("regional_emu_15kv").doc
    motor = train["components"]["motor"]["efficiency"]
    assert motor["speed_pu"] == original["components"]["motor"]["efficiency"]["speed_pu"]
    np.testing.assert_allclose(motor["values"], original["components"]["motor"]["efficiency"]["values"], rtol=1e-15)
    curve = train["components"]["transformer"]["efficiency"]
    assert curve == original["components"]["transformer"]["efficiency"]  # per unit, found so from its values
    a = railwatt.simulate(train=original).summary["energy_pantograph_net_kwh"]
    b = railwatt.simulate(train=train).summary["energy_pantograph_net_kwh"]
    assert b == pytest.approx(a, rel=1e-12)


def test_a_train_file_reads_a_1d_curve_from_a_workbook(tmp_path: Path) -> None:
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "efficiencycurve"
    ws.append(("power (%)", "efficiency (%)"))
    original = load_train("regional_emu_15kv").doc
    curve = original["components"]["line_converter"]["efficiency"]
    for p, v in zip(curve["power_pu"], curve["values"]):
        ws.append((p * 100.0, v * 100.0))
    wb.save(tmp_path / "lc.xlsx")
    train = load_train("regional_emu_15kv").doc
    train["components"]["line_converter"]["efficiency"] = {"file": "lc.xlsx", "sheet": "efficiencycurve"}
    path = tmp_path / "train.yaml"
    import yaml

    path.write_text(yaml.safe_dump(train), encoding="utf-8")
    read = load_train(path).doc["components"]["line_converter"]["efficiency"]
    np.testing.assert_allclose(read["power_pu"], curve["power_pu"], rtol=1e-14)
    np.testing.assert_allclose(read["values"], curve["values"], rtol=1e-14)


def _edit(path: Path, sheet: str, cell: str, value: Any) -> None:
    wb = openpyxl.load_workbook(path)
    wb[sheet][cell] = value
    wb.save(path)


def _row_of(path: Path, field: str) -> int:
    ws = openpyxl.load_workbook(path)["parameters"]
    return next(r[0].row for r in ws.iter_rows() if r[0].value == field)


def test_every_problem_is_named_by_file_and_cell(tmp_path: Path) -> None:
    folder = tmp_path / "bad"
    railwatt.export_opeus(load_train("regional_emu_15kv").doc, folder)
    tr = folder / "C13_transformer.xlsx"
    _edit(tr, "efficiencycurve", "B4", "high")
    mo = folder / "C05_motor.xlsx"
    _edit(mo, "parameters", f"C{_row_of(mo, 'p_max_kw')}", "W")
    gb = folder / "C04_gearbox.xlsx"
    _edit(gb, "parameters", f"B{_row_of(gb, 'kind')}", "transformer")
    shutil.copy(folder / "C10_rheostat.xlsx", folder / "C18_mystery.xlsx")
    out = cli("import", "opeus", str(folder), "--out", str(tmp_path / "t.yaml"))
    assert out.returncode == 2
    err = out.stderr
    assert "C13_transformer.xlsx: efficiencycurve!B4: 'high' is not a number" in err
    assert f"C05_motor.xlsx: parameters!C{_row_of(mo, 'p_max_kw')}: p_max_kw: the unit is kW" in err
    assert "C04_gearbox.xlsx" in err and "'transformer' contradicts the file's id C04" in err
    assert "C18_mystery.xlsx: C18 is not a component of Table 1" in err
    assert not (tmp_path / "t.yaml").exists()


def test_the_core_s_checks_are_named_by_the_cell_the_value_came_from(tmp_path: Path) -> None:
    folder = tmp_path / "neg"
    railwatt.export_opeus(load_train("regional_emu_15kv").doc, folder)
    lc = folder / "C12_line_converter.xlsx"
    row = _row_of(lc, "p_max_kw")
    _edit(lc, "parameters", f"B{row}", -5.0)
    with pytest.raises(railwatt.SpecError) as e:
        railwatt.import_opeus(folder)
    (file, where, message), *_ = e.value.issues
    assert Path(file).name == "C12_line_converter.xlsx"
    assert where.startswith(f"parameters!B{row}") and "components.line_converter.p_max_kw" in where
    assert "-5" in message


def test_export_refuses_a_folder_that_is_not_empty(tmp_path: Path) -> None:
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "keep.txt").write_text("mine")
    out = cli("export", "opeus", "regional_emu_15kv", "--out", str(tmp_path / "x"))
    assert out.returncode == 2 and "not empty" in out.stderr
    assert (tmp_path / "x" / "keep.txt").read_text() == "mine"
