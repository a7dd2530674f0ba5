"""The examples in `examples/` run as their headers and the README say, so that none of them can rot."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "railwatt", *args], capture_output=True, text=True, timeout=300, cwd=cwd
    )


@pytest.mark.parametrize("name,kind", [("my_train.yaml", "train"), ("my_line.csv", "track"), ("study.yaml", None)])
def test_every_example_file_is_valid(name, kind):
    if kind is None:
        from railwatt.sweep import expand, load_sweep

        doc, src = load_sweep(EXAMPLES / name)
        names, combos = expand(doc, src)
        assert len(combos) == 3 * 2 * 2 and len(names) == 3
        return
    r = cli("validate", str(EXAMPLES / name), cwd=EXAMPLES)
    assert r.returncode == 0 and f"a valid {kind}" in r.stdout, r.stdout + r.stderr


def test_the_own_train_runs_on_the_own_line_and_the_measured_trace(tmp_path):
    r = cli("run", "--train", "my_train.yaml", "--track", "my_line.csv", "--json", cwd=EXAMPLES)
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["energy_balance_residual"] <= 1e-9 and abs(s["distance_km"] - 12.4) < 1e-6
    assert [x["mode"] for x in s["plan"]["sections"]] == ["coasting"] * 3
    out = tmp_path / "timeseries.csv"
    r = cli(
        "simulate", "--train", "my_train.yaml", "--profile", "measured.csv", "--out", str(out), "--json", cwd=EXAMPLES
    )
    assert r.returncode == 0, r.stderr
    m = json.loads(r.stdout)
    # the trace is the plan at 1 s without the track's gradients: the same distance, rounding aside
    assert abs(m["distance_km"] - 12.4) < 0.01 and m["smoothing"]["applied"] and out.stat().st_size > 0


def test_the_network_study_runs_in_process(tmp_path):
    out = tmp_path / "network_study"
    r = cli("sweep", str(EXAMPLES / "network_study.yaml"), "--in-process", "--out", str(out), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    import pandas as pd

    table = pd.read_csv(out / "results.csv")
    assert len(table) == 6 and (table["status"] == "ok").all()
    # the outage: more losses in the conductors and a lower voltage, at every headway
    for _, pair in table.groupby("services[*].headway"):
        on, off = (pair[pair["network.substations[4].in_service"] == v].iloc[0] for v in (True, False))
        assert off["energy_conductor_losses_kwh"] > on["energy_conductor_losses_kwh"]
        assert off["voltage_min_v"] < on["voltage_min_v"]
    assert (out / "sweep_services___.headway.png").exists()


def test_the_study_runs_in_process(tmp_path):
    r = cli("sweep", str(EXAMPLES / "study.yaml"), "--in-process", "--out", str(tmp_path / "study"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    import pandas as pd

    table = pd.read_csv(tmp_path / "study" / "results.csv")
    assert len(table) == 12 and table["energy_pantograph_net_kwh"].notna().all()


def test_the_scenario_workbook_runs_as_its_sheets_say(tmp_path):
    import railwatt

    r = cli("run", str(EXAMPLES / "scenario.xlsx"), "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert (s["train"], s["season"]) == ("metro_750v", "summer")
    direct = railwatt.run(train="metro_750v", track="yizhuang_metro", mode="coasting", season="summer")
    assert s["energy_pantograph_net_kwh"] == direct.simulation.summary["energy_pantograph_net_kwh"]


@pytest.mark.parametrize(
    "script, expect",
    [
        ("compare_trains.py", ["e-transformer against transformer:", "wrote 4 files to compare_trains"]),
        ("battery_sizing.py", ["cells in parallel", "limited by"]),
        ("sweep_plot.py", ["wrote sweep_plot/wh_per_km.png"]),
    ],
)
def test_every_example_script_runs(script, expect, tmp_path):
    r = subprocess.run(
        [sys.executable, str(EXAMPLES / script)], capture_output=True, text=True, timeout=600, cwd=tmp_path
    )
    assert r.returncode == 0, r.stderr
    for words in expect:
        assert words in r.stdout, r.stdout
    if script == "compare_trains.py":
        # the breakdown's sum is the delta of the net pantograph energy
        lines = {ln.split()[0]: ln.split() for ln in r.stdout.splitlines() if ln.strip()}
        assert float(lines["sum"][1]) == pytest.approx(float(lines["energy_pantograph_net_kwh"][1]), abs=0.011)
    if script == "sweep_plot.py":
        assert (tmp_path / "sweep_plot" / "wh_per_km.png").read_bytes()[:4] == b"\x89PNG"
