"""Inputs that cannot hurt: each bad input found by trying the command line as a demanding user would
is refused at the boundary with exit 2 and a line naming the file and the field, never a traceback,
a hang or a plausible wrong answer."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

import railwatt
from railwatt.library import resolve

TIMEOUT = 60


def railwatt_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "railwatt", *args], capture_output=True, text=True, cwd=cwd, timeout=TIMEOUT
    )


def refused(r: subprocess.CompletedProcess[str], *words: str) -> None:
    """Exit 2, no traceback, and a message holding every word."""
    out = r.stdout + r.stderr
    assert r.returncode == 2, (r.returncode, out)
    assert "Traceback" not in out, out
    for w in words:
        assert w in out, (w, out)


def train_file(tmp_path: Path, text_or_mutate) -> Path:
    f = tmp_path / "train.yaml"
    if isinstance(text_or_mutate, (str, bytes)):
        f.write_bytes(text_or_mutate if isinstance(text_or_mutate, bytes) else text_or_mutate.encode())
    else:
        t = yaml.safe_load(resolve("trains", "regional_emu_15kv").read_text())
        text_or_mutate(t)
        f.write_text(yaml.safe_dump(t))
    return f


def test_a_latin1_file_is_refused_by_name(tmp_path):
    f = train_file(tmp_path, b"name: Z\xfcrich\n")
    refused(railwatt_cli("validate", str(f)), str(f), "not UTF-8 text (byte 0xfc)", "line 1")
    refused(railwatt_cli("simulate", "--train", str(f)), "not UTF-8 text")


def test_a_byte_order_mark_is_read(tmp_path):
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + resolve("trains", "regional_emu_15kv").read_bytes())
    assert railwatt_cli("validate", str(path)).returncode == 0


@pytest.mark.parametrize(
    "value,words",
    [
        ("2020-01-01", "a date or time is not a value railwatt reads"),
        ("!!binary aGVsbG8=", "binary data"),
        ("!!set {a, b}", "a set"),
        ("!custom 5", "a custom tag"),
    ],
)
def test_yaml_values_json_cannot_hold_are_refused(tmp_path, value, words):
    text = resolve("trains", "regional_emu_15kv").read_text().replace("mass_t: 122.0", f"mass_t: {value}")
    refused(railwatt_cli("validate", str(train_file(tmp_path, text))), words, "line")


def test_a_yaml_alias_bomb_is_refused_quickly(tmp_path):
    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n" for p, c in zip("abcdefgh", "bcdefghi")
    )
    f = tmp_path / "bomb.yaml"
    f.write_text(bomb)
    t0 = time.perf_counter()
    refused(railwatt_cli("validate", str(f)), "expands to more than")
    assert time.perf_counter() - t0 < 30


def test_pipes_and_devices_are_not_read(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    refused(railwatt_cli("validate", str(fifo)), "not a regular file")
    zero = tmp_path / "zero.yaml"
    zero.symlink_to("/dev/zero")
    refused(railwatt_cli("validate", str(zero)), "not a regular file")
    table = tmp_path / "pipe.csv"
    os.mkfifo(table)
    refused(railwatt_cli("validate", str(table)), "not a regular file")
    refused(railwatt_cli("simulate", "--profile", str(table)), "not a regular file")
    refused(railwatt_cli("plan", "--track", str(table)), "not a regular file")


@pytest.mark.parametrize(
    "args,words",
    [
        (["simulate", "--set", "vehicle.mass_t=[x"], ["--set", "vehicle.mass_t", "is not a value"]),
        (["simulate", "--smoothing", "nan"], ["--smoothing", "not a finite number"]),
        (["plan", "--track", "tram_line", "--mode", "energy-optimal", "--total-time", "nan"], ["--total-time"]),
        (["run", "--mode", "energy-optimal", "--margin", "inf"], ["--margin"]),
        (["simulate", "--set", "partial_switch_off=false"], ["unknown key 'partial_switch_off'"]),
        (["simulate", "--set", "options.partial_switch_off=maybe"], ["'maybe' is not true or false"]),
        (["run", "--set", "general_inputs.trajectory_mode=teleport"], ["'teleport' is not one of"]),
        (["run", "--set", "plan_options.warp=9"], ["unknown key 'warp'"]),
        (["run", "--set", "plan_options.max_step_m=-5"], ["plan_options.max_step_m"]),
    ],
)
def test_bad_command_lines_are_refused(args, words):
    refused(railwatt_cli(*args), *words)


def test_a_string_is_not_a_switch(tmp_path):
    scen = tmp_path / "s.yaml"
    for value in ('"false"', '"0"', "maybe"):
        scen.write_text(f"general_inputs: {{partial_switch_off: {value}}}\n")
        refused(railwatt_cli("run", str(scen)), str(scen), "general_inputs.partial_switch_off", "is not true or false")


@pytest.mark.parametrize(
    "mutate,words",
    [
        (lambda t: t.__setitem__("components", [1, 2]), ["components", "expected a mapping"]),
        (lambda t: t["components"]["motor"].__setitem__("efficiency", {"file": 5}), ["components.motor.efficiency"]),
    ],
)
def test_wrong_shapes_in_a_train(tmp_path, mutate, words):
    refused(railwatt_cli("validate", str(train_file(tmp_path, mutate))), *words)


def test_wrong_shapes_in_a_scenario(tmp_path):
    scen = tmp_path / "s.yaml"
    scen.write_text("general_inputs: {plan_options: [1, 2]}\n")
    refused(railwatt_cli("run", str(scen)), str(scen), "plan_options")
    refused(railwatt_cli("validate", str(scen)), str(scen), "plan_options")
    scen.write_text("general_inputs: {trajectory_mode: teleport, plan_options: {warp: 9, max_step_m: -5}}\n")
    r = railwatt_cli("validate", str(scen))
    refused(r, "'teleport' is not one of", "unknown key 'warp'")


@pytest.mark.parametrize(
    "axis,words",
    [
        ("{path: train.vehicle.mass_t, values: 5}", ["axes[0]", "values", "a list"]),
        ("{path: train.vehicle.mass_t, values: []}", ["axes[0]", "at least one value"]),
        ("{path: train.vehicle.mass_t, range: {start: 10, stop: 1, step: 1}}", ["range.stop", "below the start"]),
        ("{path: train.vehicle.mass_t, random: {low: 0}}", ["random", "needs numbers low and high"]),
        ("{path: train.vehicle.mass_t, range: {start: 0, stop: 1e12, step: 1}}", ["variants", "--force"]),
    ],
)
def test_bad_sweep_files_are_refused_before_any_variant(tmp_path, axis, words):
    f = tmp_path / "s.yaml"
    f.write_text(f"axes:\n  - {axis}\n")
    refused(railwatt_cli("sweep", str(f), "--in-process", "--out", str(tmp_path / "o")), *words)
    assert not (tmp_path / "o").exists()


def test_sweep_chunk_and_indicators_are_checked(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text(
        "chunk: big\nindicators: [energy_pantograph_net_kwh, wh_per_kn]\n"
        "axes:\n  - {path: train.vehicle.mass_t, values: [120]}\n"
    )
    refused(
        railwatt_cli("sweep", str(f), "--in-process", "--out", str(tmp_path / "o")),
        "chunk",
        "indicators[1]",
        "did you mean 'wh_per_km'?",
    )


def test_resume_refuses_parts_of_another_sweep(tmp_path):
    from railwatt.sweep import run_sweep

    sweep = {
        "axes": [{"path": "train.vehicle.mass_t", "values": [120, 130]}],
        "chunk": 1,
        "indicators": ["energy_pantograph_net_kwh"],
    }
    run_sweep(sweep, tmp_path / "o", in_process=True)
    changed = {**sweep, "axes": [{"path": "train.vehicle.mass_t", "values": [120, 140]}]}
    with pytest.raises(railwatt.SpecError, match="holds parts of another sweep"):
        run_sweep(changed, tmp_path / "o", in_process=True, resume=True)
    again = run_sweep(sweep, tmp_path / "o", in_process=True, resume=True)
    assert list(again["train.vehicle.mass_t"]) == [120, 130]


def test_an_efficiency_workbook_that_mixes_units_is_refused(tmp_path):
    import openpyxl

    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "efficiencymap"
    ws.append([None, 0.0, 0.5, 1.0])
    for p, row in ((0.1, [0.90, 0.92, 0.93]), (0.5, [0.93, 9.4, 0.95]), (1.0, [0.94, 0.95, 0.96])):
        ws.append([p, *row])
    wb.save(tmp_path / "map.xlsx")
    mutate = lambda t: t["components"]["motor"].__setitem__("efficiency", {"file": "map.xlsx"})  # noqa: E731
    f = train_file(tmp_path, mutate)
    refused(railwatt_cli("validate", str(f)), "mix per-unit and per-cent values", "efficiencymap!C3")
    t = yaml.safe_load(f.read_text())
    t["components"]["motor"]["efficiency"]["unit"] = "per_unit"
    f.write_text(yaml.safe_dump(t))
    refused(railwatt_cli("validate", str(f)), "efficiency 9.4 is outside (0, 1]")


def test_a_formula_without_a_saved_value_is_named(tmp_path):
    import openpyxl

    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "General_Inputs"
    ws.append(["train", '=CONCATENATE("regional_", "emu_15kv")'])
    ws.append(["season", "winter"])
    wb.save(tmp_path / "s.xlsx")
    refused(railwatt_cli("run", str(tmp_path / "s.xlsx")), "General_Inputs!B1", "a formula without a saved value")


def test_a_track_in_metres_or_too_steep_is_refused(tmp_path):
    f = tmp_path / "t.csv"
    f.write_text("stop,distance_km,speed_limit_kmh,travel_time_s\nA,0,100,\nB,70000,100,3000\n")
    refused(railwatt_cli("validate", str(f)), "70000 km long", "20000 km")
    refused(railwatt_cli("plan", "--track", str(f)), "70000 km long")
    f.write_text("stop,distance_km,speed_limit_kmh,height_m,travel_time_s\nA,0,100,400,\nB,2,100,1400,300\n")
    refused(railwatt_cli("validate", str(f)), "500 per mille", "rows[1].height_m")
    refused(railwatt_cli("plan", "--track", str(f)), "500 per mille")


def test_ctrl_c_ends_with_130_and_one_line(tmp_path):
    f = tmp_path / "long.yaml"
    f.write_text(
        "base: {general_inputs: {profile: regional_140_example}}\nchunk: 50\n"
        "axes:\n  - {path: train.vehicle.mass_t, range: {start: 100, stop: 200, step: 0.001}}\n"
    )
    p = subprocess.Popen(
        [sys.executable, "-m", "railwatt", "sweep", str(f), "--in-process", "--out", str(tmp_path / "o")],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(4.0)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=TIMEOUT)
    assert p.returncode == 130, (p.returncode, err[-2000:])
    assert "Traceback" not in err and "railwatt: interrupted" in err
    # what was written stays: whole parts only
    assert not list((tmp_path / "o" / "parts").glob("*.part*"))


def test_an_interrupted_run_never_mixes_two_runs(tmp_path):
    out = tmp_path / "o"
    r = railwatt_cli("run", "--out", str(out), "--format", "csv,json")
    assert r.returncode == 0, r.stderr
    manifest = json.loads((out / "manifest.json").read_text())
    assert sorted(f["name"] for f in manifest["files"]) == ["sections.csv", "summary.json", "timeseries.csv"]
    # a second run of other formats removes the first run's files before it writes its own
    r = railwatt_cli("run", "--out", str(out), "--format", "json")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "summary.json"]


def test_a_profile_of_centuries_is_refused(tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("# a measured run\n\ntime_s,speed_kmh\n0,0\n# a gap\n10,30\n1e308,0\n")
    refused(railwatt_cli("simulate", "--profile", str(f), "--json"), "time_s[2] (row 7)", "longer than")
    refused(railwatt_cli("validate", str(f)), "time_s[2]", "longer than")


def test_validate_reads_a_profile_as_simulate_does(tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("# a measured run\ntime_s,speed_kmh\n0,0\n10,30\n20,0\n")
    assert railwatt_cli("simulate", "--profile", str(f), "--json").returncode == 0
    r = railwatt_cli("validate", str(f))
    assert r.returncode == 0 and "a valid profile" in r.stdout, r.stdout + r.stderr


def test_dwells_given_as_arrival_and_departure_are_kept(tmp_path):
    import pandas as pd

    track = pd.read_csv(resolve("tracks", "regional_140"))
    assert track["stopping_time_min"].notna().sum() > 10
    f = tmp_path / "t.csv"
    track.assign(stopping_time_min=None).to_csv(f, index=False)
    whole = railwatt.run().simulation.summary
    emptied = railwatt.run(track=str(f)).simulation.summary
    assert emptied["duration_s"] == whole["duration_s"]
    assert emptied["energy_pantograph_net_kwh"] == pytest.approx(whole["energy_pantograph_net_kwh"], rel=1e-12)
