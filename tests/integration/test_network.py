"""Many trains on one network, as a user runs it: the commands, their outputs and their errors."""

import json
import subprocess
import sys

import pytest

from railwatt import network

SUMMARY_KEYS = [
    "energy_substations_kwh",
    "energy_substations_fed_back_kwh",
    "energy_trains_pantograph_net_kwh",
    "energy_conductor_losses_kwh",
    "energy_substation_losses_kwh",
    "energy_regenerated_kwh",
    "energy_regenerated_used_by_trains_kwh",
    "energy_regeneration_curtailed_kwh",
    "network_balance_residual",
    "voltage_min_v",
    "voltage_max_v",
    "substations",
    "trains",
]


def railwatt(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "railwatt", *args], capture_output=True, text=True, cwd=cwd, timeout=300
    )


def small(**changes):
    """Two trains each way on the embedded metro network, every 10 minutes."""
    doc = dict(network.load_network_scenario().document)
    doc["services"] = [
        {"name": "up", "train": "metro_750v", "track": "up", "direction": "forward", "headway": 600, "count": 2},
        {
            "name": "down",
            "train": "metro_750v",
            "track": "down",
            "direction": "backward",
            "first_departure": 300,
            "headway": "10:00",
            "count": 2,
        },
    ]
    doc.update(changes)
    return doc


@pytest.fixture(scope="module")
def small_run():
    return network.run(small())


def test_the_embedded_network_run_gives_the_documented_summary():
    r = railwatt("network", "run", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    for k in SUMMARY_KEYS:
        assert k in s, k
    assert s["trains_count"] == 48
    assert s["network_balance_residual"] <= 1e-9
    for sub in s["substations"]:
        assert {"name", "energy_kwh", "peak_power_kw", "peak_power_15min_kw", "rms_current_a"} <= set(sub)
        assert sub["peak_power_15min_kw"] <= sub["peak_power_kw"] + 1e-9
    for t in s["trains"]:
        assert {"id", "energy_pantograph_net_kwh", "voltage_min_v", "curtailed_kwh", "delayed_s"} <= set(t)
        assert t["voltage_max_v"] <= 900.0 + 1e-6
    # the books close: substations give the trains and the losses
    lhs = s["energy_substations_kwh"]
    rhs = s["energy_trains_pantograph_net_kwh"] + s["energy_conductor_losses_kwh"] + s["energy_substation_losses_kwh"]
    assert lhs == pytest.approx(rhs, rel=1e-9)
    assert 0 <= s["energy_regenerated_used_by_trains_kwh"] <= s["energy_regenerated_kwh"] + 1e-9


def test_trains_alone_draw_what_their_own_chains_say(small_run):
    s = small_run.summary
    assert len(s["trains"]) == 4
    for t in s["trains"]:
        own = t["summary"]
        assert own["energy_balance_residual"] <= 1e-9
        line = t["energy_pantograph_net_kwh"] + t["low_voltage_shortfall_kwh"]
        assert line == pytest.approx(own["energy_pantograph_net_kwh"], rel=1e-6, abs=1e-6)
    # both ways, the same train kind: the time series name the trains and their states
    ts = small_run.trains
    assert set(ts["train"].astype(str)) == {"up-01", "up-02", "down-01", "down-02"}
    down = ts[ts["train"] == "down-01"]
    assert down["position_km"].iloc[0] > down["position_km"].iloc[-1], "the down train runs toward km 0"
    assert set(small_run.network.columns) >= {"time_s", "power_substations_kw", "voltage_min_v"}


def test_an_outage_moves_the_feeding_to_the_neighbours():
    base = network.run(small(), timeseries=False).summary
    net = dict(network.load_network().doc)
    net["substations"] = [dict(s) for s in net["substations"]]
    net["substations"][4]["in_service"] = False
    out = network.run(small(network=net), timeseries=False).summary
    assert out["substations"][4]["energy_kwh"] == 0.0
    assert out["energy_conductor_losses_kwh"] > base["energy_conductor_losses_kwh"]
    assert out["voltage_min_v"] < base["voltage_min_v"]
    assert out["network_balance_residual"] <= 1e-9


def test_an_outage_costs_the_substations_energy_not_the_trains():
    # trains the line cannot feed are slowed, not starved: with a substation out, the others give
    # more (longer feeding, more loss), and every train still gets what its chain draws
    peak = network.load_network_scenario().document
    doc = {**peak, "services": [dict(s, headway=120) for s in peak["services"]]}
    net = dict(network.load_network().doc)
    net["substations"] = [dict(s) for s in net["substations"]]
    base = network.run(dict(doc, network=net), timeseries=False).summary
    net["substations"][4]["in_service"] = False
    out = network.run(dict(doc, network=net), timeseries=False).summary
    assert out["energy_substations_kwh"] > base["energy_substations_kwh"]
    assert out["energy_conductor_losses_kwh"] > base["energy_conductor_losses_kwh"]
    for s in (base, out):
        assert s["network_balance_residual"] <= 1e-9
        for t in s["trains"]:
            own = t["summary"]["energy_pantograph_net_kwh"]
            assert t["energy_pantograph_net_kwh"] + t["low_voltage_unserved_kwh"] == pytest.approx(own, rel=1e-6)
            assert t["delayed_s"] is None or t["delayed_s"] >= 0.0


def test_network_run_writes_its_files(tmp_path):
    out = tmp_path / "out"
    doc = tmp_path / "small.yaml"
    import yaml

    doc.write_text(yaml.safe_dump(small()))
    r = railwatt("network", "run", str(doc), "--out", str(out))
    assert r.returncode == 0, r.stderr
    names = sorted(f.name for f in out.iterdir())
    assert names == [
        "manifest.json",
        "network.xlsx",
        "network_report.html",
        "network_summary.json",
        "network_timeseries.csv",
        "substations.csv",
        "trains.csv",
        "trains_timeseries.csv",
        "voltage_map.csv",
    ]
    import pandas as pd

    ts = pd.read_csv(out / "trains_timeseries.csv")
    assert {"time_s", "train", "position_km", "power_kw", "accepted_kw", "voltage_v", "state"} <= set(ts.columns)
    assert "network scenario" in r.stderr and "steps" in r.stderr, "progress is shown"
    vmap = pd.read_csv(out / "voltage_map.csv")
    assert list(vmap.columns) == ["time_s", "track", "position_km", "voltage_min_v", "voltage_max_v"]
    assert set(vmap["track"]) == {"up", "down"}
    import openpyxl

    wb = openpyxl.load_workbook(out / "network.xlsx", read_only=True)
    assert {"Summary", "Substations", "Trains", "Network", "Trains_timeseries", "Voltage_envelope", "Charts"} <= set(
        wb.sheetnames
    )


def test_the_network_report_renders_in_headless_chromium(small_run, tmp_path):
    from conftest import render_in_chromium
    from railwatt.report.network import write_network_outputs

    write_network_outputs(tmp_path, ["html", "png"], small_run)
    page = (tmp_path / "network_report.html").read_text()
    for section in ("time-distance", "voltage-map-up", "voltage-map-down", "voltage-envelope", "substation-power"):
        assert f'<section id="{section}">' in page, section
    assert '<section id="energy-flows">' in page
    for png in ("time_distance.png", "voltage_map.png", "voltage_envelope.png", "substation_power.png"):
        assert (tmp_path / png).read_bytes()[:4] == b"\x89PNG", png
    render_in_chromium(tmp_path / "network_report.html", tmp_path / "shot.png")


def test_the_energy_flows_balance_at_every_node(small_run):
    from railwatt.report.network import energy_flows

    flows = energy_flows(small_run.summary)
    nodes = {n for a, b, _ in flows for n in (a, b)}
    sources, sinks = (
        {"grid", "braking trains"},
        {
            "grid, fed back",
            "losses in substations",
            "losses in contact lines and rails",
            "drawing trains",
            "their rheostats and brakes",
        },
    )
    scale = small_run.summary["energy_substations_kwh"]
    for n in nodes - sources - sinks:
        inflow = sum(v for a, b, v in flows if b == n)
        outflow = sum(v for a, b, v in flows if a == n)
        assert inflow == pytest.approx(outflow, abs=1e-9 * scale), n
    # what the drawing trains take is what they drew: their net plus what they fed back
    trains = small_run.summary["trains"]
    drawn = sum(v for a, b, v in flows if b == "drawing trains")
    net_and_back = sum(t["energy_pantograph_net_kwh"] + t["energy_regenerated_kwh"] for t in trains)
    assert drawn == pytest.approx(net_and_back, rel=1e-12)
    # the flows from the totals agree with the parts they sum: the substations' own energies, and
    # the curtailment booked train by train
    subs = small_run.summary["substations"]
    grid = sum(v for a, b, v in flows if a == "grid")
    assert grid == pytest.approx(sum(x["energy_kwh"] + x["energy_fed_back_kwh"] for x in subs), rel=1e-12)
    losses = sum(v for a, b, v in flows if b == "losses in substations")
    assert losses == pytest.approx(sum(x["losses_kwh"] for x in subs), rel=1e-12)
    burnt = sum(v for a, b, v in flows if b == "their rheostats and brakes")
    assert burnt == pytest.approx(sum(t["curtailed_kwh"] for t in trains), rel=1e-12)


def test_the_15_minute_means_are_the_means_of_the_last_15_minutes(small_run):
    # recomputed apart from the core's running sum: pandas' rolling mean over 900 steps of 1 s
    net = small_run.network
    for sub in small_run.summary["substations"]:
        power = net[f"power_{sub['name']}_kw"]
        mine = power.rolling(900).mean()
        core = net[f"power_{sub['name']}_15min_kw"]
        assert core.iloc[:899].isna().all()
        assert (core.iloc[899:] - mine.iloc[899:]).abs().max() <= 1e-9 * (power.abs().max() + 1.0)
        assert sub["peak_power_15min_kw"] == pytest.approx(mine.max(), rel=1e-12)


def test_a_table_longer_than_a_worksheet_goes_on_in_the_next(small_run, tmp_path, monkeypatch):
    import openpyxl

    from railwatt.report import network as report
    from railwatt.report import xlsx

    monkeypatch.setattr(xlsx, "SHEET_ROWS", 1001)
    report.write_network_outputs(tmp_path, ["xlsx"], small_run)
    wb = openpyxl.load_workbook(tmp_path / "network.xlsx", read_only=True)
    parts = [n for n in wb.sheetnames if n == "Trains_timeseries" or n.startswith("Trains_timeseries_")]
    assert len(parts) == -(-len(small_run.trains) // 1000)
    rows = sum(wb[n].max_row - 1 for n in parts)
    assert rows == len(small_run.trains), "no row is lost"


def test_load_flow_gives_the_documented_keys():
    r = railwatt("network", "load-flow", "--inject", "up:3.5:2000", "--inject", "down:1:-1500", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["converged"] is True
    assert {"injections", "substations", "losses_kw"} <= set(s)
    for i in s["injections"]:
        assert {"track", "position_km", "power_kw", "voltage_v", "current_a", "accepted_kw"} <= set(i)
    for sub in s["substations"]:
        assert {"name", "voltage_v", "current_a", "power_kw"} <= set(sub)
    # what the substations give is what the injections take and the lines lose
    given = sum(x["power_kw"] for x in s["substations"])
    taken = sum(i["accepted_kw"] for i in s["injections"])
    assert given == pytest.approx(taken + s["losses_kw"], rel=1e-9)


@pytest.mark.parametrize(
    "args, code, words",
    [
        (
            ["network", "load-flow", "--inject", "side:1:100"],
            2,
            "no track 'side' in the network (its tracks: up, down)",
        ),
        (["network", "load-flow", "--inject", "up:x:100"], 2, "expected TRACK:KM:KW"),
        (["network", "load-flow"], 2, "give at least one injection"),
        (["network", "load-flow", "nowhere.yaml", "--inject", "up:1:1"], 2, "no such file"),
        (["network", "run", "--format", "pdf"], 2, "unknown format"),
    ],
)
def test_bad_network_commands_say_what_is_wrong(args, code, words):
    r = railwatt(*args)
    assert r.returncode == code, r.stderr
    assert words in r.stderr, r.stderr


def test_a_bad_network_file_names_its_fields(tmp_path):
    import yaml

    net = dict(network.load_network().doc)
    net["max_voltage_v"] = 700
    net["tracks"] = [{"name": "up", "contact_ohm_per_km": -1, "rail_ohm_per_km": 0.01}]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(net))
    r = railwatt("network", "load-flow", str(path), "--inject", "up:1:100")
    assert r.returncode == 2
    assert f"{path}: max_voltage_v: 700 V must be above the nominal voltage 750 V" in r.stderr
    assert f"{path}: tracks[0].contact_ohm_per_km: -1 must be greater than 0" in r.stderr


def test_a_bad_network_scenario_names_its_fields():
    bad = small(services=[{"name": "up", "train": "metro_750v", "track": "side", "count": 2, "headway": "soon"}])
    with pytest.raises(Exception) as e:
        network.run(bad)
    assert "services[0].headway" in str(e.value) and "expected seconds or H:MM:SS" in str(e.value)
    bad = small(services=[{"name": "up", "train": "metro_750v", "track": "side", "count": 1}])
    with pytest.raises(Exception) as e:
        network.run(bad)
    assert "train up-01.track: no track 'side' in the network" in str(e.value)


def test_a_load_beyond_the_lines_reach_is_reduced_at_low_voltage_not_a_nan():
    # 400 MW asked at km 11: far beyond what the line carries; the train's current limitation
    # brings it into the band between the minimum voltage and the threshold
    r = railwatt("network", "load-flow", "--inject", "up:11:400000", "--json")
    assert r.returncode == 0, r.stderr
    (i,) = json.loads(r.stdout)["injections"]
    assert i["state"] == "low_voltage"
    assert 500.0 < i["voltage_v"] < 600.0
    assert 0.0 < i["accepted_kw"] < 400000.0


def test_a_network_sweep_on_dask_gives_what_direct_runs_give(tmp_path):
    import yaml

    from railwatt.sweep import run_sweep

    (tmp_path / "small.yaml").write_text(yaml.safe_dump(small()))
    sweep = {
        "kind": "network",
        "base": "small.yaml",
        "axes": [
            {"path": "services[*].headway", "values": [600, 900]},
            {"path": "network.substations[4].in_service", "values": [True, False]},
        ],
        "indicators": ["energy_substations_kwh", "peak_power_15min_kw"],
    }
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(sweep))
    table = run_sweep(tmp_path / "sweep.yaml", tmp_path / "out", workers=2)
    assert list(table["status"]) == ["ok"] * 4
    for _, row in table.iterrows():
        doc = small()
        for svc in doc["services"]:
            svc["headway"] = int(row["services[*].headway"])
        net = dict(network.load_network().doc)
        net["substations"] = [dict(s) for s in net["substations"]]
        net["substations"][4]["in_service"] = bool(row["network.substations[4].in_service"])
        doc["network"] = net
        s = network.run(doc, timeseries=False).summary
        assert row["energy_substations_kwh"] == s["energy_substations_kwh"]
        assert row["peak_power_15min_kw"] == max(x["peak_power_15min_kw"] for x in s["substations"])


def test_a_network_sweep_names_its_bad_paths(tmp_path):
    from railwatt.errors import SpecError
    from railwatt.sweep import load_sweep, run_sweep

    bad = {"kind": "network", "base": "yizhuang_peak", "axes": [{"path": "nope.x", "values": [1]}]}
    with pytest.raises(SpecError, match="'nope' is not a field of a network scenario"):
        load_sweep(bad)
    bad["axes"] = [{"path": "services[9].headway", "values": [100]}]
    bad["indicators"] = ["energy_substations_kwh", "wh_per_km"]
    with pytest.raises(SpecError, match="'wh_per_km' is not a numeric field"):
        load_sweep(bad)
    del bad["indicators"]
    table = run_sweep(bad, tmp_path / "out", in_process=True)
    assert list(table["status"]) == ["error"]
    assert "index 9 is past the end (the list has 2 items)" in table["error"][0]
