"""Every key a person may read has a label: each template of the core's data dictionary, each key
of the summary's output schema, and each column of four library runs' time series and Sections."""

from __future__ import annotations

import json

import pytest

import railwatt
from railwatt import _core
from railwatt.labels import heading, label, unit, words
from railwatt.report import section_table


def test_every_signal_template_and_summary_key_has_a_label() -> None:
    for template, _meaning in _core.signal_dictionary():
        key = template.replace("{block}", "motor_inverter").replace("{dc_link}", "dc_link")
        key = key.replace("{load}", "auxiliary_load").replace("{storage}", "battery").replace("{group}", "a")
        assert label(key), template
    schema = json.loads(_core.output_schema("summary"))
    for key in schema["properties"]:
        if key in ("smoothing", "storage", "unserved_events", "overloads", "chain"):
            continue  # structures, shown by their parts
        assert label(key), key


@pytest.mark.parametrize(
    "train,track",
    [
        ("regional_emu_15kv", "regional_140"),
        ("battery_emu_15kv", "regional_140"),
        ("tram_dlc_750v", "tram_line"),
        ("metro_750v", "yizhuang_metro"),
    ],
)
def test_every_column_of_a_run_has_a_label(train: str, track: str) -> None:
    r = railwatt.run(train=train, track=track)
    for col in [*r.simulation.timeseries.columns, *section_table(r.simulation, r.plan).columns]:
        assert label(col) and "_" not in label(col).split(": ")[0], col


def test_labels_units_and_words() -> None:
    assert heading("energy_pantograph_net_kwh") == "Net energy at the pantograph [kWh]"
    assert label("motor_inverter_loss_kw") == "Motor inverter: loss"
    assert label("battery_soc") == "Battery: state of charge" and unit("battery_soc") == ""
    assert unit("wh_per_km") == "Wh/km" and unit("speed_kmh") == "km/h" and unit("force_wheel_kn") == "kN"
    assert words("dc_link") == "DC link" and words("e_transformer") == "e-transformer"
    with pytest.raises(KeyError, match="no label for 'nonsense'"):
        label("nonsense")
