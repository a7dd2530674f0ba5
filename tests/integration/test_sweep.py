"""Parameter studies: results, determinism across workers and Dask, resume, a worker killed."""

import os
import signal
import subprocess
import sys

import pandas as pd
import pytest

import railwatt
from railwatt.sweep import run_sweep

SWEEP = {
    "base": "default",
    "axes": [
        {"path": "train.vehicle.mass_t", "values": [110, 122, 140]},
        {"path": "general_inputs.season", "values": ["summer", "winter"]},
        {"path": "topology_specification.storage", "values": ["none"]},
    ],
    "chunk": 2,
}


def _values(t):
    return t.drop(columns=["chunk"])


def test_rows_match_single_runs_and_do_not_depend_on_workers(tmp_path):
    one = run_sweep(SWEEP, tmp_path / "one", workers=1, in_process=True)
    two = run_sweep(SWEEP, tmp_path / "two", workers=2, in_process=True)
    dask = run_sweep(SWEEP, tmp_path / "dask", workers=2)
    assert len(one) == 6 and (one["status"] == "ok").all()
    assert _values(one).equals(_values(two)) and _values(one).equals(_values(dask))
    # each row is the run of that variant, to the last bit
    direct = railwatt.run(
        season="winter",
        storage="none",
        train={**railwatt.load_train(), "vehicle": {**railwatt.load_train()["vehicle"], "mass_t": 140}},
    )
    row = one[(one["train.vehicle.mass_t"] == 140) & (one["general_inputs.season"] == "winter")].iloc[0]
    assert row["energy_pantograph_net_kwh"] == direct.simulation.summary["energy_pantograph_net_kwh"]
    assert (tmp_path / "one" / "results.parquet").exists()


def test_a_failing_variant_is_an_error_row(tmp_path):
    sweep = {**SWEEP, "axes": [{"path": "train.vehicle.mass_t", "values": [122, -5]}]}
    t = run_sweep(sweep, tmp_path / "o", workers=1, in_process=True)
    assert list(t["status"]) == ["ok", "error"]
    assert "vehicle.mass_t" in t["error"].iloc[1]


def test_interrupted_and_resumed_sweep_gives_the_same_table(tmp_path):
    full = run_sweep(SWEEP, tmp_path / "full", workers=1, in_process=True)

    class Stop(Exception):
        pass

    def stop_after_first(c):
        raise Stop()

    with pytest.raises(Stop):
        run_sweep(SWEEP, tmp_path / "part", workers=1, in_process=True, on_chunk=stop_after_first)
    assert len(list((tmp_path / "part" / "parts").glob("part-*.parquet"))) == 1
    with pytest.raises(railwatt.SpecError):
        run_sweep(SWEEP, tmp_path / "part", workers=1, in_process=True)  # not without --resume
    resumed = run_sweep(SWEEP, tmp_path / "part", workers=1, in_process=True, resume=True)
    assert _values(resumed).equals(_values(full))


def test_a_killed_dask_worker_still_gives_every_row_once(tmp_path):
    killed = []

    def kill_one(c, client):
        if killed:
            return
        pids = client.run(os.getpid)
        addr, pid = sorted(pids.items())[0]
        os.kill(pid, signal.SIGKILL)
        killed.append(addr)

    sweep = {**SWEEP, "chunk": 1}
    t = run_sweep(sweep, tmp_path / "k", workers=2, on_chunk=kill_one)
    assert killed
    assert sorted(t["variant"]) == list(range(6)) and (t["status"] == "ok").all()
    ref = run_sweep(sweep, tmp_path / "ref", workers=1, in_process=True)
    assert _values(t).equals(_values(ref))


def test_sweep_command(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("base: default\naxes:\n  - {path: train.vehicle.mass_t, range: {start: 110, stop: 130, step: 10}}\n")
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "sweep", str(f), "--in-process", "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    t = pd.read_parquet(tmp_path / "o" / "results.parquet")
    assert list(t["train.vehicle.mass_t"]) == [110.0, 120.0, 130.0]
    assert (tmp_path / "o" / "sweep_train.vehicle.mass_t.png").exists()
    bad = tmp_path / "b.yaml"
    bad.write_text("axes:\n  - {path: general_inputs.seasons, values: [winter]}\n")
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "sweep", str(bad), "--in-process"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and "axes[0].path" in r.stderr
