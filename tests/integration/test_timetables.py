"""Timetables read whole: running times and dwells from any of the columns that give them, and a
Sections table that follows the plan's stops."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

import railwatt
from railwatt.report import section_table

LIBRARY = Path(railwatt.__file__).parent / "library"


def regional(tmp_path: Path, edit) -> Path:
    rows = list(csv.DictReader((LIBRARY / "tracks" / "regional_140.csv").open()))
    for i, r in enumerate(rows):
        edit(i, r)
    path = tmp_path / "regional_140_edited.csv"
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    return path


@pytest.fixture(scope="module")
def library_run():
    return railwatt.run(track="regional_140")


@pytest.mark.parametrize(
    "emptied", [("travel_time_s",), ("stopping_time_min",), ("travel_time_s", "stopping_time_min")]
)
def test_arrival_and_departure_alone_give_the_same_run(tmp_path, library_run, emptied):
    def edit(i, r):
        for c in emptied:
            r[c] = ""

    r = railwatt.run(track=regional(tmp_path, edit))
    want = library_run.simulation.summary
    got = r.simulation.summary
    assert got["duration_s"] == want["duration_s"] and abs(got["duration_s"] - 4140.0) < 1.0
    assert got["energy_pantograph_net_kwh"] == pytest.approx(want["energy_pantograph_net_kwh"], rel=1e-12)
    assert list(r.plan.sections["scheduled_s"]) == list(library_run.plan.sections["scheduled_s"])


def test_a_stop_without_dwell_keeps_its_section_and_names(tmp_path):
    def edit(i, r):
        if r["stop"] == "Station C":
            r["stopping_time_min"], r["departure_s"] = "0", r["arrival_s"]
        elif r["arrival_s"] and float(r["distance_km"]) > 5:
            # every later time one minute earlier
            r["arrival_s"] = str(float(r["arrival_s"]) - 60)
            r["departure_s"] = str(float(r["departure_s"]) - 60)

    r = railwatt.run(track=regional(tmp_path, edit))
    sec = section_table(r.simulation, r.plan)
    assert len(sec) == 14
    assert list(sec["section"][1:3]) == ["Station B - Station C", "Station C - Station D"]
    assert sec["distance_km"].to_list() == pytest.approx(r.plan.sections["distance_km"].to_list(), abs=1e-9)
    s = r.simulation.summary
    assert sec["energy_pantograph_net_kwh"].sum() == pytest.approx(s["energy_pantograph_net_kwh"], rel=1e-9)
    # a dwell is counted in the section it ends
    assert sec["duration_s"].to_list() == pytest.approx(
        [
            a + d
            for a, d in zip(r.plan.sections["achieved_s"], [60, 0, 60, 120, 60, 60, 120, 60, 60, 120, 60, 60, 60, 0])
        ],
        abs=1e-6,
    )
