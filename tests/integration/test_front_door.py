"""One front door: the command line and the API take the same options under the same names and give
the same results; a train keeps its own topology; validate names every problem at once."""

from __future__ import annotations

import html
import json
import subprocess
import sys
from typing import Any

import pytest
import yaml

import railwatt
from railwatt import cli, library, options
from railwatt.sweep import run_sweep

TRAIN, TRACK = "battery_emu_15kv", "stgallen_wil"

# a value other than the default for every option; the options that act only in energy-optimal
# mode get that mode with them
VALUES: dict[str, Any] = {
    "season": "winter",
    "smoothing": 3.0,
    "partial_switch_off": True,
    "load_distribution": True,
    "storage": "none",
    "charge_sustaining": False,
    "a_split": 0.5,
    "t_split": 0.5,
    "priority": "battery",
    "charge_target_soc": 0.8,
    "charge_max_power_kw": 100.0,
    "auxiliary_connection": "transformer",
    "receptivity_at": "dc_link",
    "mode": "all-out",
    "max_step_m": 10.0,
    "tolerance_s": 0.1,
    "max_acceleration_mps2": 0.8,
    "max_deceleration_mps2": 0.7,
    "remotor_fraction": 0.4,
    "max_power_unelectrified_kw": 500.0,
    "objective": "pantograph",
    "total_time_s": 2400.0,
    "time_margin_percent": 8.0,
    "speed_step_mps": 0.1,
}
OPTIMAL_ONLY = {"objective", "total_time_s", "time_margin_percent", "speed_step_mps"}
COMMANDS = {"simulate": ("options",), "plan": ("options", "plan_options"), "run": ("options", "plan_options")}


def _flag(name: str, value: Any) -> list[str]:
    flag = f"--{name.replace('_', '-')}"
    if isinstance(value, bool):
        return [flag if value else f"--no-{flag[2:]}"]
    return [flag, str(value)]


def _cli_json(capsys: pytest.CaptureFixture[str], argv: list[str]) -> dict[str, Any]:
    assert cli.main(argv) == 0, capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


def test_every_option_has_a_value_here():
    assert set(options.catalogue()) == set(VALUES), "give the new option a value in VALUES"


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_option_gives_the_same_result_from_the_command_line_and_the_api(capsys, command):
    for name, opt in sorted(options.catalogue().items()):
        if opt.path.split(".")[0] not in COMMANDS[command]:
            continue
        if command != "simulate" and name == "smoothing":
            continue  # a plan is exact: smoothing is for measured profiles
        extra = {"mode": "energy-optimal"} if name in OPTIMAL_ONLY else {}
        kwargs = {**extra, name: VALUES[name]}
        argv = [command, "--train", TRAIN, "--json"] + sum((_flag(k, v) for k, v in kwargs.items()), [])
        if command == "simulate":
            got, want = _cli_json(capsys, argv), railwatt.simulate(train=TRAIN, **kwargs).summary
        elif command == "plan":
            got, want = (
                _cli_json(capsys, argv + ["--track", TRACK]),
                railwatt.plan(train=TRAIN, track=TRACK, **kwargs).summary,
            )
        else:
            got = _cli_json(capsys, argv + ["--track", TRACK])
            r = railwatt.run(train=TRAIN, track=TRACK, **kwargs)
            want = {**r.simulation.summary, "plan": r.plan.summary}
        assert got == want, f"{command} --{name}"


def test_set_reaches_every_document_and_the_scenario_sections(capsys):
    sets = [
        "train.vehicle.mass_t=140",
        "general_inputs.season=winter",
        "topology_specification.storage=none",
        "track.rows[3].speed_limit_kmh=80",
        "plan_options.mode=all-out",
    ]
    got = _cli_json(
        capsys, ["run", "--train", TRAIN, "--track", TRACK, "--json", *sum((["--set", s] for s in sets), [])]
    )
    r = railwatt.run(train=TRAIN, track=TRACK, overrides=sets)
    assert got == {**r.simulation.summary, "plan": r.plan.summary}
    assert got["season"] == "winter" and got["soc_start"] is None and got["plan"]["mode"] == "all-out"
    plain = railwatt.run(train=TRAIN, track=TRACK, season="winter", storage="none", mode="all-out").simulation.summary
    assert got["energy_pantograph_net_kwh"] > plain["energy_pantograph_net_kwh"], "140 t need more than 122 t"


def test_every_library_train_runs_with_its_own_topology():
    nets = {}
    for name, path in library.items("trains").items():
        r = subprocess.run(
            [sys.executable, "-m", "railwatt", "run", "--train", name, "--json"],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert r.returncode == 0, (name, r.stderr)
        s = json.loads(r.stdout)
        assert s["topology"] == yaml.safe_load(path.read_text())["topology"], name
        assert not any("replaces" in w for w in s["warnings"]), (name, s["warnings"])
        nets[name] = s["energy_pantograph_net_kwh"]
    assert len(set(nets.values())) == len(nets), nets


def test_a_sweep_over_the_library_trains_runs_each_with_its_own_topology(tmp_path):
    trains = library.names("trains")
    sweep = {
        "base": "default",
        "axes": [{"path": "general_inputs.train", "values": trains}],
        "indicators": ["energy_pantograph_net_kwh", "duration_s"],
    }
    t = run_sweep(sweep, tmp_path / "o", workers=2, in_process=True)
    assert (t["status"] == "ok").all(), t["error"].tolist()
    assert t["energy_pantograph_net_kwh"].nunique() == len(trains)
    for name in trains:  # each row is the run with the train's own topology, to the bit
        row = t[t["general_inputs.train"] == name].iloc[0]
        assert (
            row["energy_pantograph_net_kwh"] == railwatt.run(train=name).simulation.summary["energy_pantograph_net_kwh"]
        )


def test_a_scenario_topology_replacing_the_trains_own_is_said(tmp_path):
    scen = tmp_path / "scenario.yaml"
    scen.write_text("general_inputs: {train: regional_emu_15kv_etransformer, topology: T01, track: regional_140}\n")
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "railwatt",
            "run",
            str(scen),
            "--json",
            "--out",
            str(tmp_path / "o"),
            "--format",
            "html",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    warning = f"topology T01 from {library.resolve('topologies', 'T01')} replaces the train's own T02"
    assert s["topology"] == "T01" and warning in s["warnings"], s["warnings"]
    page = (tmp_path / "o" / "report.html").read_text()
    assert html.escape(warning) in page and '<table class="inputs">' in page
    # named on the command line instead: the same
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "railwatt",
            "run",
            "--train",
            "regional_emu_15kv_etransformer",
            "--topology",
            "T01",
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0 and warning in json.loads(r.stdout)["warnings"], r.stderr
    # a topology that does not fit the supply names the train and the topology
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "run", "--train", "metro_750v", "--topology", "T01"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2 and "T01.yaml" in r.stderr and "DC" in r.stderr, r.stderr


def test_validate_names_five_problems_of_five_kinds_at_once(tmp_path):
    t = railwatt.load_train()
    t["vehicle"]["mas_t"] = t["vehicle"].pop("mass_t")  # unknown key, and so a missing field
    t["vehicle"]["length_m"] = "long"  # wrong type
    t["vehicle"]["traction_mass_t"] = -5.0  # negative mass
    t["vehicle"]["adhesion"]["traction_mu"] = 3.0  # out of range
    f = tmp_path / "train.yaml"
    f.write_text(yaml.safe_dump(t))
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "validate", str(f)], capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 2, r.stderr
    lines = r.stdout.splitlines()
    assert lines == [
        f"{f}: vehicle.length_m: 'long' is not a number",
        f"{f}: vehicle.mas_t: unknown key 'mas_t' (did you mean 'mass_t'?)",
        f"{f}: vehicle.mass_t: required field 'mass_t' is missing",
        f"{f}: vehicle.traction_mass_t: -5 must be greater than 0",
        f"{f}: vehicle.adhesion.traction_mu: 3 is outside [0, 1]",
    ], lines
    assert "5 problems" in r.stderr


def test_the_readme_lists_every_option_once():
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    rows = [ln for ln in readme.splitlines() if ln.startswith("| `")]
    assert sorted(ln.split("`")[1] for ln in rows) == sorted(options.catalogue()), "README table and core disagree"
    for ln in rows:
        opt = options.catalogue()[ln.split("`")[1]]
        part = opt.path.split(".")[0]
        assert f"`{opt.path}`" in ln, ln
        cells = [c.strip() for c in ln.split("|")[3:6]]
        assert cells == ["x" if part in COMMANDS[c] else "" for c in ("simulate", "plan", "run")], ln
