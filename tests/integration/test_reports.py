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
from railwatt.labels import heading
from railwatt.report import section_table, summary_table, write_outputs
from railwatt.report.tables import on_time_grid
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


def test_workbook_has_sheets_charts_and_inputs(default_outputs):
    import openpyxl

    out, *_ = default_outputs
    wb = openpyxl.load_workbook(out / "results.xlsx", read_only=True)
    assert wb.sheetnames == [
        "Summary",
        "Sections",
        "Energy_Flows",
        "Standard_Output",
        "Additional_Outputs",
        "Inputs_scenario",
        "Inputs_train",
        "Inputs_topology",
        "Inputs_line",
        "Inputs_options",
    ]
    rows = wb["Standard_Output"].iter_rows(max_row=2, values_only=True)
    labels, keys = next(rows), next(rows)
    assert keys[:3] == ("time_s", "position_m", "speed_kmh") and "pantograph_kw" in keys
    assert labels == tuple(heading(k) for k in keys)
    summary = [r for r in wb["Summary"].iter_rows(values_only=True)]
    assert summary[0] == ("Quantity", "Value", "Unit")
    names = [r[0] for r in summary[1:] if r[0] != "Warnings"]
    assert len(names) == len(set(names)), "each figure once"
    train = {r[0]: r[1:] for r in wb["Inputs_train"].iter_rows(values_only=True)}
    assert train["vehicle.mass_t"] == (122.0, "t")
    with zipfile.ZipFile(out / "results.xlsx") as z:
        charts = [z.read(n).decode() for n in z.namelist() if n.startswith("xl/charts/chart")]
    assert len(charts) >= 4
    assert all("Time [s]" in c or "Position [m]" in c for c in charts), "axis titles"


def test_the_workbook_grid_keeps_the_energies_and_the_end(default_outputs):
    out, _, sim, _ = default_outputs
    ts = sim.timeseries
    df = pd.read_excel(out / "results.xlsx", sheet_name="Additional_Outputs", header=1)
    std = pd.read_excel(out / "results.xlsx", sheet_name="Standard_Output", header=1)
    assert (std["time_s"].diff().dropna() <= 1.0 + 1e-12).all() and std["time_s"].iloc[1] == 1.0
    # every interval's mean power times its length: the run's energies, to rounding
    dur = df["duration_s"].to_numpy()
    for col in ("transformer_loss_kw", "motor_loss_kw", "auxiliary_converter_p_out_kw"):
        want = float((ts[col] * ts["duration_s"]).sum())
        assert float((df[col] * dur).sum()) == pytest.approx(want, rel=1e-12), col
    want = float((ts["pantograph_kw"] * ts["duration_s"]).sum())
    assert float((std["pantograph_kw"] * dur).sum()) == pytest.approx(want, rel=1e-12)
    end = ts["position_m"].iloc[-1] + ts["distance_m"].iloc[-1]
    assert std["position_m"].iloc[-1] + df["distance_m"].iloc[-1] == pytest.approx(end, abs=1e-6)
    assert std["time_s"].iloc[-1] + dur[-1] == pytest.approx(ts["time_s"].iloc[-1] + ts["duration_s"].iloc[-1])


def test_the_grid_is_exact_on_a_hand_made_series():
    # two steps: 1.5 s at 10 kW accelerating from rest at 1 m/s2, then 1 s at -4 kW at constant speed
    ts = pd.DataFrame(
        {
            "time_s": [0.0, 1.5],
            "duration_s": [1.5, 1.0],
            "position_m": [0.0, 1.125],
            "distance_m": [1.125, 1.5],
            "speed_start_kmh": [0.0, 5.4],
            "speed_end_kmh": [5.4, 5.4],
            "speed_kmh": [2.7, 5.4],
            "acceleration_mps2": [1.0, 0.0],
            "pantograph_kw": [10.0, -4.0],
            "tunnel": [0.0, 1.0],
        }
    )
    g = on_time_grid(ts, 1.0)
    assert g["time_s"].tolist() == [0.0, 1.0, 2.0]
    assert g["duration_s"].tolist() == [1.0, 1.0, 0.5]
    assert g["position_m"].tolist() == pytest.approx([0.0, 0.5, 1.125 + 0.75])
    assert g["speed_start_kmh"].tolist() == pytest.approx([0.0, 3.6, 5.4])
    # [1, 2]: 0.5 s at 10 kW and 0.5 s at -4 kW
    assert g["pantograph_kw"].tolist() == pytest.approx([10.0, 3.0, -4.0])
    assert g["speed_kmh"].tolist() == pytest.approx([1.8, (0.625 + 0.75) * 3.6, 5.4])
    assert g["tunnel"].tolist() == [0.0, 0.0, 1.0]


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
    # run again and kill it while it writes the workbook (the slowest file: every step, about 1 s)
    again = cmd + ["--format", "csv,xlsx,json", "--xlsx-time-step", "0"]
    p = subprocess.Popen(again, stderr=subprocess.PIPE, text=True)
    for line in p.stderr:
        if "writing xlsx" in line:
            time.sleep(0.1)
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


RAW_KEY = __import__("re").compile(r"^[a-z0-9]+(_[a-z0-9]+)+$")


def known_heads():
    """Every text a report's header may have: the label table's, the page words, and the block
    names of loss columns (the Losses group's columns)."""
    from railwatt import labels

    texts = set(labels.LABELS.values()) | set(labels.PAGE_WORDS)
    texts |= {labels.label(f"loss_{b}_kwh").removeprefix("Loss: ") for b in labels.CHAIN_WORDS}
    return texts


@pytest.mark.parametrize("train", ["regional_emu_15kv", "battery_emu_15kv"])
def test_the_report_fits_the_page_and_speaks_in_labels(train, tmp_path):
    from conftest import layout_in_chromium
    from railwatt import labels

    r = run_scenario(load_scenario(), train=train)
    write_outputs(tmp_path, ("html",), r.simulation, r.plan)
    layout = layout_in_chromium(tmp_path / "report.html", tmp_path)
    assert layout["width"] >= 1300
    assert not layout["wide"], layout["wide"]
    heads = layout["heads"]
    assert len(heads) > 40
    assert not [h for h in heads if RAW_KEY.match(h)], "raw keys in headers"
    blocks = {labels.label(f"loss_{b}_kwh").removeprefix("Loss: ") for b in r.simulation.summary["losses_kwh"]}
    unknown = [h for h in heads if h not in known_heads() | blocks]
    assert not unknown, unknown
