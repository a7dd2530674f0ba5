"""Outputs people read: tables, workbook, HTML report in a real browser, plots, atomic writing."""

import json
import signal
import subprocess
import sys
import time
import zipfile

import pandas as pd
import pytest

from conftest import render_in_chromium
from railwatt.report import energy_flows, section_table, summary_table, write_outputs
from railwatt.scenario import load_scenario, run_scenario

ENERGIES = [
    "energy_pantograph_consumed_kwh",
    "energy_pantograph_regenerated_kwh",
    "energy_pantograph_net_kwh",
    "energy_wheel_traction_kwh",
    "energy_wheel_braking_kwh",
    "energy_electrodynamic_brake_kwh",
    "energy_friction_brake_kwh",
    "energy_rheostat_kwh",
    "energy_auxiliary_kwh",
    "energy_unserved_kwh",
]


@pytest.fixture(scope="module")
def default_outputs(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    scen = load_scenario()
    res = run_scenario(scen)
    plan, sim = res.plan, res.simulation
    files = write_outputs(out, ["xlsx", "html", "csv", "parquet", "json", "png"], sim, plan, scen)
    return out, plan, sim, files


def test_section_rows_add_up_to_the_summary_and_the_json(default_outputs):
    out, plan, sim, _ = default_outputs
    sec = section_table(sim, plan)
    assert len(sec) == 14 and sec["from"].iloc[0] == "Station A" and sec["to"].iloc[-1] == "Station O"
    doc = json.loads((out / "summary.json").read_text())
    for k in ENERGIES:
        assert sec[k].sum() == pytest.approx(sim.summary[k], rel=1e-9, abs=1e-9), k
        assert doc[k] == pytest.approx(sim.summary[k], rel=1e-12, abs=1e-12), k
    assert sec["losses_kwh"].sum() == pytest.approx(sim.summary["losses_total_kwh"], rel=1e-9)
    assert sec["distance_km"].sum() == pytest.approx(sim.summary["distance_km"], rel=1e-9)
    assert sec["duration_s"].sum() == pytest.approx(sim.summary["duration_s"], rel=1e-9)
    assert len(doc["sections"]) == 14
    table = summary_table(sim, plan)
    assert "EN 50591 comfort functions (base auxiliary load, at the loads)" in set(table["quantity"])


def test_sankey_flows_add_up_to_the_pantograph_energy(default_outputs):
    _, _, sim, _ = default_outputs
    flows = energy_flows(sim.summary)
    into = sum(v for a, b, v in flows if b == "traction chain")
    out = sum(v for a, b, v in flows if a == "traction chain")
    assert into == pytest.approx(out, rel=1e-9)
    cat = dict(((a, b), v) for a, b, v in flows)
    net = cat[("catenary", "traction chain")] - cat.get(("traction chain", "back to the catenary"), 0.0)
    assert net == pytest.approx(sim.summary["energy_pantograph_net_kwh"], rel=1e-12)


def test_workbook_has_sheets_charts_and_inputs(default_outputs):
    import openpyxl

    out, *_ = default_outputs
    wb = openpyxl.load_workbook(out / "results.xlsx", read_only=True)
    assert wb.sheetnames == ["Summary", "Sections", "Standard_Output", "Additional_Outputs", "Inputs"]
    std_header = [c.value for c in next(wb["Standard_Output"].iter_rows(max_row=1))]
    assert std_header[:3] == ["time_s", "position_m", "speed_kmh"] and "pantograph_kw" in std_header
    inputs = [r[0] for r in wb["Inputs"].iter_rows(max_row=5, values_only=True)]
    assert inputs[0] == "railwatt version"
    with zipfile.ZipFile(out / "results.xlsx") as z:
        charts = [n for n in z.namelist() if n.startswith("xl/charts/chart")]
    assert len(charts) >= 4


def test_timeseries_files_round_trip(default_outputs):
    out, _, sim, _ = default_outputs
    csv = pd.read_csv(out / "timeseries.csv")
    pq = pd.read_parquet(out / "timeseries.parquet")
    assert len(csv) == len(pq) == sim.summary["steps"]
    assert (pq["pantograph_kw"].to_numpy() == sim.timeseries["pantograph_kw"].to_numpy()).all()
    for png in ("speed_over_position.png", "power_over_time.png", "energy_flows.png"):
        data = (out / png).read_bytes()
        assert data[:4] == b"\x89PNG"
        # for papers: 300 dpi, so a 10-inch figure is 3000 pixels wide (PNG header, IHDR width)
        assert int.from_bytes(data[16:20], "big") == 3000, png
    assert not (out / "state_of_charge.png").exists(), "no storage, no state of charge"


def test_a_train_with_storage_gets_its_state_of_charge_plotted(tmp_path):
    from railwatt.report.plots import write_pngs

    r = run_scenario(load_scenario(), train="battery_emu_15kv")
    names = [name for name, _ in write_pngs(r.simulation, r.plan)]
    assert "state_of_charge.png" in names


def test_html_report_renders_in_headless_chromium(default_outputs, tmp_path):
    out, *_ = default_outputs
    render_in_chromium(out / "report.html", tmp_path / "report.png")


def test_an_interrupted_run_leaves_no_corrupt_output(tmp_path):
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "railwatt", "run", "--out", str(out), "--format", "json,csv,xlsx,parquet"]
    assert subprocess.run(cmd, capture_output=True, timeout=300).returncode == 0
    before = json.loads((out / "summary.json").read_text())
    # run again and kill it while it writes the workbook (the slowest file)
    p = subprocess.Popen(cmd + ["--format", "csv,xlsx,json"], stderr=subprocess.PIPE, text=True)
    for line in p.stderr:
        if "writing xlsx" in line:
            time.sleep(0.5)
            p.send_signal(signal.SIGKILL)
            break
    p.wait(timeout=60)
    assert p.returncode == -signal.SIGKILL
    visible = sorted(f.name for f in out.iterdir() if not f.name.startswith("."))
    assert visible == [
        "manifest.json",
        "results.xlsx",
        "sections.csv",
        "summary.json",
        "timeseries.csv",
        "timeseries.parquet",
    ]
    # every visible file is complete and readable
    import openpyxl

    openpyxl.load_workbook(out / "results.xlsx", read_only=True).close()
    assert len(pd.read_csv(out / "timeseries.csv")) == before["steps"]
    assert json.loads((out / "summary.json").read_text())["steps"] == before["steps"]
    pd.read_parquet(out / "timeseries.parquet")
    # what is left of the interrupted run is hidden and says it is partial; the next run removes it
    assert all(".part" in f.name for f in out.iterdir() if f.name.startswith("."))
    assert subprocess.run(cmd, capture_output=True, timeout=300).returncode == 0
    assert not [f for f in out.iterdir() if f.name.startswith(".")]


def test_run_with_a_scenario_file_and_errors(tmp_path):
    scen = tmp_path / "s.yaml"
    scen.write_text(
        "general_inputs: {track: regional_140, trajectory_mode: all-out, season: winter}\n"
        "output_specification: {formats: [json]}\n"
    )
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "run", str(scen), "--out", str(tmp_path / "o"), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["season"] == "winter"
    assert (tmp_path / "o" / "summary.json").exists()
    bad = tmp_path / "bad.yaml"
    bad.write_text("general_inputs: {trajectory: fast}\n")
    r = subprocess.run([sys.executable, "-m", "railwatt", "run", str(bad)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "general_inputs.trajectory: unknown field" in r.stderr, r.stderr
