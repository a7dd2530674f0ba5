"""The planner from Python and from the command line."""

import json
import subprocess
import sys

import numpy as np
import pytest

import railwatt
from conftest import assert_balanced


def railwatt_cli(*args):
    return subprocess.run([sys.executable, "-m", "railwatt", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("mode", ["all-out", "reduced-speed", "coasting"])
def test_regional_140_plan(mode):
    p = railwatt.plan(track="regional_140", mode=mode)
    s = p.summary
    assert abs(s["distance_km"] - 70.0) < 1e-9
    assert len(s["sections"]) == 14
    for sec in s["sections"]:
        assert set(("from", "to", "scheduled_s", "achieved_s", "mode")) <= set(sec)
        if mode != "all-out" and sec["all_out_s"] < sec["scheduled_s"]:
            assert abs(sec["achieved_s"] - sec["scheduled_s"]) <= 1.0
    st = p.steps
    assert set(st["drive"].unique()) <= {"standstill", "accelerate", "cruise", "coast", "brake"}
    assert (st["speed_end_kmh"] <= 140 + 1e-9).all()
    # constant-acceleration steps chain up in time and position
    t_end = st["time_s"] + st["duration_s"]
    assert np.allclose(t_end.to_numpy()[:-1], st["time_s"].to_numpy()[1:])


def test_coasting_saves_traction_energy_against_reduced_speed():
    e = {
        m: railwatt.plan(track="regional_140", mode=m).summary["energy_wheel_traction_kwh"]
        for m in ("all-out", "reduced-speed", "coasting")
    }
    assert e["coasting"] < e["reduced-speed"] < e["all-out"]


def test_run_plans_and_simulates_the_default():
    r = railwatt.run()
    assert_balanced(r.simulation.summary)
    assert r.plan.summary["mode"] == "coasting"
    assert abs(r.simulation.summary["duration_s"] - r.plan.summary["duration_s"]) < 1e-6
    assert r.simulation.summary["traction_limit_exceeded_steps"] == 0


def test_plan_json_and_1s_export(tmp_path):
    out = tmp_path / "traj.csv"
    r = railwatt_cli("plan", "--track", "regional_140", "--mode", "reduced-speed", "--json", "--out", str(out))
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    for k in ("duration_s", "distance_km", "energy_wheel_traction_kwh", "sections"):
        assert k in s
    assert {"from", "to", "scheduled_s", "achieved_s", "mode"} <= set(s["sections"][0])
    import pandas as pd

    df = pd.read_csv(out)
    assert list(df.columns[:4]) == ["time_s", "position_m", "speed_mps", "speed_kmh"]
    assert np.allclose(np.diff(df["time_s"]), 1.0)
    assert abs(df["position_m"].iloc[-1] - 70000.0) < 40.0


def test_plan_xlsx_export_and_xlsx_track(tmp_path):
    import pandas as pd

    from railwatt.library import resolve

    track = pd.read_csv(resolve("tracks", "regional_140"))
    xlsx = tmp_path / "track.xlsx"
    track.to_excel(xlsx, index=False)
    out = tmp_path / "traj.xlsx"
    r = railwatt_cli("plan", "--track", str(xlsx), "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    assert len(pd.read_excel(out)) > 4000
    a = json.loads(r.stdout)["duration_s"]
    b = railwatt.plan(track="regional_140").summary["duration_s"]
    assert a == pytest.approx(b, abs=1e-9)


def test_yaml_track(tmp_path):
    f = tmp_path / "t.yaml"
    f.write_text("""name: short
rows:
  - {stop: A, distance_km: 0, speed_limit_kmh: 100, departure_s: 0}
  - {distance_km: 1.5, speed_limit_kmh: 60, height_m: 10, tunnel: 1}
  - {stop: B, distance_km: 3, speed_limit_kmh: 0, travel_time_s: 200, height_m: 0}
""")
    p = railwatt.plan(track=str(f))
    assert abs(p.summary["sections"][0]["achieved_s"] - 200) <= 1.0


def test_bad_tracks_name_the_row(tmp_path):
    f = tmp_path / "bad.csv"
    f.write_text(
        "stop,distance_km,speed_limit_kmh,travel_time_s,stopping_time_min,arrival_s,departure_s\n"
        "A,0,80,,,,0\nB,2,80,165,-1,165,225\nC,1.5,0,165,1,390,450\n"
    )
    r = railwatt_cli("plan", "--track", str(f))
    assert r.returncode == 2
    assert "rows[1].stopping_time_min: negative dwell" in r.stderr and str(f) in r.stderr
    assert "rows[2].distance_km: distances must increase" in r.stderr
    r = railwatt_cli("plan", "--track", "nowhere_line")
    assert r.returncode == 2 and "no library track" in r.stderr


def test_run_cli_json_has_simulation_and_plan():
    r = railwatt_cli("run", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["energy_balance_residual"] <= 1e-9 and "plan" in s and len(s["plan"]["sections"]) == 14
