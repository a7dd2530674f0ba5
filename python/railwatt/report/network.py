"""A network run's files: its summary (JSON), its tables (CSV: the network's time series, the
trains' positions, powers and voltages, the voltage map, the substations, the trains), a workbook
(XLSX), a report (HTML) and its plots (PNG).

What the figures show is decided here once (the energy flows, the points of the time-distance
graph, the voltage envelope); ``network_html`` and ``network_plots`` draw them."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

from ..errors import SpecError
from ..extras import check_formats
from . import xlsx
from .writer import publish

if TYPE_CHECKING:
    import pandas as pd

    from ..network import NetworkRunResult

NETWORK_FORMATS = ("json", "csv", "xlsx", "html", "png")
#: what `railwatt network run --out` writes unless told (those whose extras are installed)
NETWORK_DEFAULT_FORMATS = ("json", "csv", "xlsx", "html")
#: the colours of a train's power, fed back to drawn: grey at zero, so that coasting and standing
#: trains stay visible
POWER_COLORS = ("#2166ac", "#b0b0b0", "#b2182b")
#: the network's voltage limits as the summary gives them, with what each means (figures)
VOLTAGE_LIMITS = (
    ("max_voltage_v", "maximum: regeneration held"),
    ("nominal_voltage_v", "nominal"),
    ("low_voltage_threshold_v", "drawing reduced below"),
    ("min_voltage_v", "minimum: nothing drawn"),
)
#: the headline figures of a network run, with their labels and units (text, workbook)
HEADLINE = (
    ("energy_substations_kwh", "substations, from the grid (net)", "kWh"),
    ("energy_substations_fed_back_kwh", "fed back to the grid", "kWh"),
    ("energy_trains_pantograph_net_kwh", "trains at their pantographs (net)", "kWh"),
    ("energy_conductor_losses_kwh", "losses in contact lines and rails", "kWh"),
    ("energy_substation_losses_kwh", "losses in the substations", "kWh"),
    ("energy_regenerated_kwh", "regenerated into the line", "kWh"),
    ("energy_regenerated_used_by_trains_kwh", "  of which drawn by other trains", "kWh"),
    ("energy_regeneration_curtailed_kwh", "regeneration the line could not take", "kWh"),
    ("energy_low_voltage_shortfall_kwh", "not drawn for low voltage", "kWh"),
    ("voltage_min_v", "lowest voltage", "V"),
    ("voltage_max_v", "highest voltage", "V"),
    ("network_balance_residual", "network balance residual", ""),
)


def headline_rows(summary: dict[str, Any]) -> list[tuple[str, str, Any, str]]:
    """(key, label, value, unit) of the headline figures."""
    return [(k, label, summary[k], unit) for k, label, unit in HEADLINE]


def check_network_formats(formats: Sequence[str]) -> None:
    """Refuses a format a network run cannot write, or whose extra is not installed (before the
    run, and again when writing)."""
    unknown = [f for f in formats if f not in NETWORK_FORMATS]
    if unknown:
        raise SpecError([("--format", unknown[0], f"unknown format (use {', '.join(NETWORK_FORMATS)})")])
    check_formats(formats)


def energy_flows(summary: dict[str, Any]) -> list[tuple[str, str, float]]:
    """The energy flows of the whole system (source, target, kWh), each node balanced: the grid
    feeds the substations, which feed the line (or take from it) and lose some; braking trains
    feed the line what it takes, the rest to their own rheostats and brakes; the line feeds the
    drawing trains and loses some in its conductors."""
    s = summary
    fed_back = s["energy_substations_fed_back_kwh"]
    to_line = s["energy_substations_kwh"] - s["energy_substation_losses_kwh"]
    line = "contact lines and rails"
    flows = [
        ("grid", "substations", s["energy_substations_kwh"] + fed_back),
        ("substations", "grid, fed back", fed_back),
        ("substations", "losses in substations", s["energy_substation_losses_kwh"]),
        ("substations", line, to_line) if to_line >= 0 else (line, "substations", -to_line),
        ("braking trains", line, s["energy_regenerated_kwh"]),
        ("braking trains", "their rheostats and brakes", s["energy_regeneration_curtailed_kwh"]),
        (line, "losses in contact lines and rails", s["energy_conductor_losses_kwh"]),
        (line, "drawing trains", s["energy_trains_pantograph_net_kwh"] + s["energy_regenerated_kwh"]),
    ]
    return [(a, b, v) for a, b, v in flows if v > 0]


def time_distance_points(trains: pd.DataFrame, start_s: float, step_s: float, most: int) -> pd.DataFrame:
    """The trains' rows every k-th step of the run (the same steps for every train), k the
    smallest that keeps at most ``most`` rows."""
    k = max(1, -(-len(trains) // most))
    if k == 1:
        return trains
    steps = ((trains["time_s"] - start_s) / step_s).round().astype("int64")
    picked: pd.DataFrame = trains[steps % k == 0]
    return picked


def power_bound(points: pd.DataFrame) -> float:
    """The colour scale's half-width of a time-distance graph: the largest power drawn or fed
    back, kW (1 when there is none), so that zero sits in its middle."""
    return max(float(points["accepted_kw"].abs().max()), 1.0) if len(points) else 1.0


def voltage_envelope(voltage_map: pd.DataFrame) -> pd.DataFrame:
    """The lowest and highest voltage over the whole run at each point of each track."""
    env: pd.DataFrame = (
        voltage_map.groupby(["track", "position_km"], observed=True)
        .agg(voltage_min_v=("voltage_min_v", "min"), voltage_max_v=("voltage_max_v", "max"))
        .reset_index()
    )
    return env


def clock(seconds: float) -> str:
    """A time of day, H:MM:SS (past midnight counting on: 25:10:00)."""
    t = int(round(seconds))
    return f"{t // 3600}:{t // 60 % 60:02d}:{t % 60:02d}"


def write_network_outputs(
    out_dir: str | Path,
    formats: Sequence[str],
    result: NetworkRunResult,
    progress: Callable[[str], None] | None = None,
) -> list[Path]:
    """Writes the requested formats (``json``, ``csv``, ``xlsx``) into ``out_dir`` as ``run``
    does: staged, then moved in whole with a manifest."""
    check_network_formats(formats)
    say = progress or (lambda msg: None)
    subs, trains = result.substations(), result.train_table()
    files: list[tuple[str, Callable[[str], object]]] = []
    for fmt in formats:
        if fmt == "json":
            files.append(("network_summary.json", lambda p: _summary_json(p, result)))
        elif fmt == "csv":
            files.append(("network_timeseries.csv", lambda p: result.network.to_csv(p, index=False)))
            files.append(("trains_timeseries.csv", lambda p: result.trains.to_csv(p, index=False)))
            files.append(("voltage_map.csv", lambda p: result.voltage_map.to_csv(p, index=False)))
            files.append(("substations.csv", lambda p: subs.to_csv(p, index=False)))
            files.append(("trains.csv", lambda p: trains.to_csv(p, index=False)))
        elif fmt == "xlsx":
            files.append(("network.xlsx", lambda p: _workbook(p, result)))
        elif fmt == "html":
            from .network_html import write_network_html

            files.append(("network_report.html", lambda p: write_network_html(p, result)))
        elif fmt == "png":
            from .network_plots import network_pngs

            files += network_pngs(result)
    sources = {"network": result.scenario.network.source, "scenario": result.scenario.source}
    return publish(out_dir, files, sources, say)


def _summary_json(path: str, result: NetworkRunResult) -> None:
    doc = {**result.summary, "scenario": result.scenario.document}
    Path(path).write_text(json.dumps(doc, indent=2))


def _workbook(path: str, result: NetworkRunResult) -> None:
    import xlsxwriter

    wb = xlsxwriter.Workbook(path, {"nan_inf_to_errors": True, "constant_memory": True})
    bold = wb.add_format({"bold": True})
    ws = wb.add_worksheet("Summary")
    ws.write_row(0, 0, ["figure", "value", "unit", "key"], bold)
    for i, (key, label, value, unit) in enumerate(headline_rows(result.summary), start=1):
        ws.write_row(i, 0, [label, value, unit, key])
    ws.set_column(0, 0, 40)
    ws.set_column(1, 1, 16)
    ws.set_column(3, 3, 40)
    sheets = [
        ("Substations", result.substations()),
        ("Trains", result.train_table()),
        ("Network", result.network),
        ("Trains_timeseries", result.trains),
    ]
    if len(result.voltage_map):
        sheets.append(("Voltage_envelope", voltage_envelope(result.voltage_map)))
    for name, df in sheets:
        xlsx.write_table(wb, name, df, bold)
    _mean_power_chart(wb, result)
    wb.close()


def _mean_power_chart(wb: Any, result: NetworkRunResult) -> None:
    """A chart of each substation's 15-minute mean power, over the Network sheet's columns."""
    df = result.network
    if not len(df) or len(df) > xlsx.SHEET_ROWS - 1:
        return
    chart = wb.add_chart({"type": "scatter", "subtype": "straight"})
    time_col = list(df.columns).index("time_s")
    for sub in result.summary["substations"]:
        col = list(df.columns).index(f"power_{sub['name']}_15min_kw")
        chart.add_series(
            {
                "name": sub["name"],
                "categories": ["Network", 1, time_col, len(df), time_col],
                "values": ["Network", 1, col, len(df), col],
                "line": {"width": 1.25},
            }
        )
    chart.set_title({"name": "Substations: mean power over the last 15 minutes"})
    chart.set_x_axis({"name": "time of day [s]"})
    chart.set_y_axis({"name": "power from the grid [kW]"})
    chart.set_size({"width": 960, "height": 480})
    ws = wb.add_worksheet("Charts")
    ws.insert_chart(1, 1, chart)
