"""railwatt compare: variants run as `run` runs them, their deltas against the first, and where
the difference of the net energy comes from."""

from __future__ import annotations

import json
import subprocess
import sys

import openpyxl
import pytest

import railwatt
from railwatt.labels import label

ETR = "regional_emu_15kv_etransformer"
ARGS = ["--train", ETR, "--variant", "switch-off:options.partial_switch_off=true"]


def railwatt_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "railwatt", "compare", *args], capture_output=True, text=True)


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    r = railwatt_cli(*ARGS, "--json", "--out", str(out))
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout), out


def test_deltas_are_the_direct_runs_less_the_baseline(compared):
    d, _ = compared
    assert d["baseline"] == "baseline"
    assert [v["name"] for v in d["variants"]] == ["baseline", ETR, "switch-off"]
    runs = [railwatt.run(), railwatt.run(train=ETR), railwatt.run(partial_switch_off=True)]
    base = runs[0].simulation.summary
    for v, r in zip(d["variants"], runs):
        s = r.simulation.summary
        assert v["summary"]["energy_pantograph_net_kwh"] == s["energy_pantograph_net_kwh"]
        assert (
            v["delta"]["energy_pantograph_net_kwh"]
            == s["energy_pantograph_net_kwh"] - base["energy_pantograph_net_kwh"]
        )
        assert v["delta"]["losses_kwh"]["motor"] == s["losses_kwh"]["motor"] - base["losses_kwh"]["motor"]
        pct = v["delta_percent"]["wh_per_km"]
        assert pct == pytest.approx(100 * (s["wh_per_km"] / base["wh_per_km"] - 1), rel=1e-12, abs=1e-12)
    assert all(x == 0 for x in d["variants"][0]["breakdown_kwh"].values())


def test_the_breakdown_adds_up_to_the_difference(compared):
    d, _ = compared
    for v in d["variants"][1:]:
        total = sum(v["breakdown_kwh"].values())
        assert abs(total - v["delta"]["energy_pantograph_net_kwh"]) <= 1e-9, v["name"]
        assert abs(v["delta"]["energy_pantograph_net_kwh"]) > 1.0
    etr = d["variants"][1]["breakdown_kwh"]
    # the e-transformer replaces the transformer and the line converters: their losses go, its own come
    assert etr["losses: transformer"] < 0 and etr["losses: e_transformer"] > 0
    assert d["variants"][2]["breakdown_kwh"]["losses: motor"] < 0  # switch-off saves motor losses
    assert etr["wheel traction"] == 0.0  # the same plan


def test_the_files_hold_the_same_figures(compared):
    d, out = compared
    assert json.loads((out / "comparison.json").read_text()) == d
    wb = openpyxl.load_workbook(out / "comparison.xlsx", read_only=True)
    assert wb.sheetnames == ["Headline", "Breakdown", "Losses", "Sections"]
    rows = [[c.value for c in row] for row in wb["Headline"].iter_rows()]
    header, net = rows[0], next(r for r in rows if r[0] == label("energy_pantograph_net_kwh"))
    col = header.index(f"{ETR} - baseline")
    # a workbook holds numbers to 16 significant digits (xlsxwriter's format), a digit short of
    # a double's round trip
    assert net[col] == pytest.approx(d["variants"][1]["delta"]["energy_pantograph_net_kwh"], rel=1e-15)
    total = next(r for r in wb["Breakdown"].iter_rows(values_only=True) if r[0] == "Total")
    assert total[1] == pytest.approx(d["variants"][1]["delta"]["energy_pantograph_net_kwh"], abs=1e-9)
    sections = [r for r in wb["Sections"].iter_rows(values_only=True)]
    etr_col = sections[0].index(ETR)
    assert sum(r[etr_col] for r in sections[1:]) == pytest.approx(
        d["variants"][1]["summary"]["energy_pantograph_net_kwh"], rel=1e-9
    )
    html = (out / "comparison.html").read_text()
    assert "Where the difference comes from" in html and ETR in html
    # the page prints the JSON's figures: the net difference and the breakdown's total
    delta = d["variants"][1]["delta"]["energy_pantograph_net_kwh"]
    assert f"{delta:,.3f}" in html and f"{sum(d['variants'][1]['breakdown_kwh'].values()):,.3f}" in html
    assert label("energy_pantograph_net_kwh") in (out / "comparison.csv").read_text()


def test_the_api_gives_what_the_command_gives(compared):
    d, _ = compared
    c = railwatt.compare(
        [{"name": "baseline"}, {"train": ETR}, {"name": "switch-off", "overrides": ["options.partial_switch_off=true"]}]
    )
    got = c.to_dict()
    assert [v["name"] for v in got["variants"]] == [v["name"] for v in d["variants"]]
    for a, b in zip(got["variants"], d["variants"]):
        assert a["breakdown_kwh"] == b["breakdown_kwh"] and a["delta"] == b["delta"]


@pytest.mark.parametrize(
    "args,message",
    [
        ([], "at least two variants"),
        (["--train", ETR, "--train", ETR], f"{ETR} given twice"),
        (["--variant", "nothing"], "expected NAME:PATH=VALUE"),
        (["--variant", "x:train.vehicle.mass_t=-3"], "variant x: --variant: train.vehicle.mass_t: -3 must be greater"),
        (["--train", ETR, "--format", "pdf", "--out", "somewhere"], "unknown format for compare"),
    ],
)
def test_bad_comparisons_are_refused_before_any_run(args, message):
    r = railwatt_cli(*args)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr
    assert "variant 1 of" not in r.stderr


def test_the_comparison_page_fits_and_speaks_in_labels(compared, tmp_path):
    from conftest import layout_in_chromium
    from railwatt import labels

    d, out = compared
    layout = layout_in_chromium(out / "comparison.html", tmp_path)
    assert not layout["wide"], layout["wide"]
    names = [v["name"] for v in d["variants"]]
    heads = layout["heads"]
    assert len(heads) > 10
    known = set(labels.LABELS.values()) | set(labels.PAGE_WORDS)
    # a variant's name is the one header that is not a text of the label table
    unknown = [h for h in heads if h not in known and not any(n in h for n in names)]
    assert not unknown, unknown
