"""The energy-optimal trajectory mode through the Python API, the CLI, scenarios and sweeps."""

import json
import subprocess
import sys

import railwatt
from railwatt.sweep import run_sweep


def test_plan_command_energy_optimal_json():
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "railwatt",
            "plan",
            "--track",
            "tram_line",
            "--train",
            "tram_dlc_750v",
            "--mode",
            "energy-optimal",
            "--json",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    s = json.loads(out.stdout)
    assert s["mode"] == "energy-optimal" and s["objective"] == "wheel"
    for sec in s["sections"]:
        assert sec["mode"] == "energy-optimal"
        assert abs(sec["achieved_s"] - sec["scheduled_s"]) <= 1.0
        assert sec["time_price_kw"] > 0


def test_plan_command_refuses_optimal_options_in_other_modes():
    out = subprocess.run(
        [sys.executable, "-m", "railwatt", "plan", "--track", "tram_line", "--margin", "5"],
        capture_output=True,
        text=True,
    )
    assert out.returncode != 0 and "--margin" in out.stderr


def test_pantograph_objective_saves_at_the_pantograph():
    kw = dict(train="metro_750v", track="yizhuang_metro")
    coasting = railwatt.run(mode="coasting", **kw).simulation.summary
    optimal = railwatt.run(mode="energy-optimal", objective="pantograph", **kw)
    s = optimal.simulation.summary
    assert s["energy_balance_residual"] <= 1e-9 and s["vehicle_balance_residual"] <= 1e-9
    assert optimal.plan.summary["objective"] == "pantograph"
    assert s["energy_pantograph_net_kwh"] < coasting["energy_pantograph_net_kwh"]


def test_total_time_through_the_api():
    p = railwatt.plan(train="tram_dlc_750v", track="tram_line", mode="energy-optimal", time_margin_percent=10)
    a = railwatt.plan(train="tram_dlc_750v", track="tram_line", mode="all-out")
    running = lambda r: r.sections["achieved_s"].sum()  # noqa: E731
    assert abs(running(p) - 1.10 * running(a)) <= 1.0
    assert p.sections["time_price_kw"].nunique() == 1


def test_scenario_and_sweep_in_energy_optimal_mode(tmp_path):
    sweep = {
        "base": {
            "general_inputs": {"train": "tram_dlc_750v", "track": "tram_line", "trajectory_mode": "energy-optimal"}
        },
        "axes": [{"path": "plan_options.objective", "values": ["wheel", "pantograph"]}],
    }
    t = run_sweep(sweep, tmp_path / "s", workers=1, in_process=True)
    assert (t["status"] == "ok").all(), t.get("error")
    by = t.set_index("plan_options.objective")
    assert by.loc["pantograph", "energy_pantograph_net_kwh"] <= by.loc["wheel", "energy_pantograph_net_kwh"]
