"""A network run's files: its summary (JSON), its tables (CSV: the network's time series, the
trains' positions, powers and voltages, the substations, the trains) and a workbook (XLSX)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

from ..errors import SpecError
from .writer import publish

if TYPE_CHECKING:
    from ..network import NetworkRunResult

NETWORK_FORMATS = ("json", "csv", "xlsx")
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
    """Refuses a format a network run cannot write (before the run, and again when writing)."""
    unknown = [f for f in formats if f not in NETWORK_FORMATS]
    if unknown:
        raise SpecError([("--format", unknown[0], f"unknown format (use {', '.join(NETWORK_FORMATS)})")])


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
            files.append(("substations.csv", lambda p: subs.to_csv(p, index=False)))
            files.append(("trains.csv", lambda p: trains.to_csv(p, index=False)))
        elif fmt == "xlsx":
            files.append(("network.xlsx", lambda p: _workbook(p, result)))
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
    for name, df in (("Substations", result.substations()), ("Trains", result.train_table())):
        ws = wb.add_worksheet(name)
        ws.write_row(0, 0, list(df.columns), bold)
        for i, row in enumerate(df.itertuples(index=False), start=1):
            ws.write_row(i, 0, ["" if v is None else v for v in row])
    for name, df in (("Network", result.network), ("Trains_timeseries", result.trains)):
        ws = wb.add_worksheet(name)
        ws.write_row(0, 0, list(df.columns), bold)
        cols = [df[c].astype(str).to_numpy() if df[c].dtype == "category" else df[c].to_numpy() for c in df.columns]
        for i in range(len(df)):
            ws.write_row(i + 1, 0, [c[i] for c in cols])
    wb.close()
