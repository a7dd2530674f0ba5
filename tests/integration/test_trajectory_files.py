"""Trajectories round-trip: what `railwatt plan --out` writes, `railwatt simulate --profile` reads
back, with the track's attributes, and so does the manual's Table 2 layout."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
import pytest

import railwatt


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "railwatt", *args], capture_output=True, text=True)


def test_a_planned_trajectory_reads_back_to_the_same_energy(tmp_path):
    traj = tmp_path / "traj.csv"
    r = cli("plan", "--track", "high_speed_line", "--train", "high_speed_25kv", "--out", str(traj), "--json")
    assert r.returncode == 0, r.stderr
    written = pd.read_csv(traj)
    # the track's attributes travel with it: the 12 per mille climb, the tunnel, the neutral section
    assert written["gradient_permille"].max() == pytest.approx(12.0)
    assert written["tunnel"].max() == 1 and written["neutral_section"].max() == 1
    r = cli("simulate", "--train", "high_speed_25kv", "--profile", str(traj), "--json")
    assert r.returncode == 0, r.stderr
    back = json.loads(r.stdout)
    direct = railwatt.run(train="high_speed_25kv", track="high_speed_line").simulation.summary
    # the 1 s samples aside (each second taken at constant acceleration), the same run
    assert back["energy_pantograph_net_kwh"] == pytest.approx(direct["energy_pantograph_net_kwh"], rel=3e-3)
    assert back["distance_km"] == pytest.approx(direct["distance_km"], rel=1e-4)
    assert not back["smoothing"]["applied"]


def test_the_manuals_table_2_layout_is_read(tmp_path):
    p = railwatt.plan(track="regional_140", sample_s=1.0).samples
    table2 = p[["time_s", "position_m", "speed_mps", "acceleration_mps2"]].set_axis(
        ["time", "position", "speed", "acceleration"], axis=1
    )
    path = tmp_path / "trajectory.xlsx"
    table2.to_excel(path, index=False)
    ours = {"time_s": p["time_s"], "position_m": p["position_m"], "speed_mps": p["speed_mps"]}
    want = railwatt.simulate(profile=ours).summary
    got = railwatt.simulate(profile=str(path)).summary
    # (the workbook keeps 15 digits)
    assert got["energy_pantograph_net_kwh"] == pytest.approx(want["energy_pantograph_net_kwh"], rel=1e-12)


def test_speed_columns_that_disagree_are_refused_by_row(tmp_path):
    path = tmp_path / "p.csv"
    pd.DataFrame({"time_s": [0, 1, 2], "speed_mps": [0.0, 1.0, 0.0], "speed_kmh": [0.0, 3.7, 0.0]}).to_csv(
        path, index=False
    )
    r = cli("simulate", "--profile", str(path))
    assert r.returncode == 2
    assert "speed_kmh[row 3]: 3.7 km/h disagrees with speed_mps 1.0 m/s" in r.stderr
