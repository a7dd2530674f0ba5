"""The Excel workbook of a run (manual 3.2.2): Summary, Sections, Energy_Flows, Standard_Output with
native charts over time and over position, Additional_Outputs, and the inputs, one sheet per
document (field | value | unit). The time series lies on a 1 s grid by default (``time_step_s``;
0 for the steps themselves), every column headed by its label with unit and, below, its key.

xlsxwriter lays out the sheets, headings, formats and charts; the time series' rows, which are
most of the file, are written into its sheets as XML afterwards (``splice_rows``): xlsxwriter
costs a few microseconds a cell, which made a 70 km run's workbook take seconds."""

from __future__ import annotations

import math
import os
import re
import zipfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..labels import heading
from ..units import unit_of

if TYPE_CHECKING:
    import pandas as pd

    from ..results import PlanResult, SimulationResult

#: the most rows of one worksheet (Excel's limit, the header rows included)
SHEET_ROWS = 1_048_576
#: a time series longer than this is named in the progress as it is written
LONG_SHEET_ROWS = 50_000
#: header rows above a time series: the label with its unit, then the key
HEADER_ROWS = 2

DEFAULT_STANDARD = [
    "time_s",
    "position_m",
    "speed_kmh",
    "acceleration_mps2",
    "force_wheel_kn",
    "power_wheel_kw",
    "pantograph_kw",
    "auxiliary_kw",
    "rheostat_kw",
    "force_friction_kn",
    "adhesion_utilisation",
]


def write_table(wb: Any, name: str, df: pd.DataFrame, header: Any) -> None:
    """A table of any types under a header row on the sheet ``name`` of an xlsxwriter workbook,
    written row by row (so that it works in constant-memory mode too); past a sheet's rows it goes
    on in ``name_2``, ``name_3``, ...: no row is dropped. (A run's time series, all numbers, is
    written faster by ``splice_rows``.)"""
    cols = [df[c].astype(str).tolist() if df[c].dtype == "category" else df[c].tolist() for c in df.columns]
    per_sheet = SHEET_ROWS - 1
    for part, first in enumerate(range(0, max(len(df), 1), per_sheet)):
        ws = wb.add_worksheet(name if part == 0 else f"{name}_{part + 1}")
        ws.write_row(0, 0, list(df.columns), header)
        for i in range(first, min(first + per_sheet, len(df))):
            ws.write_row(i - first + 1, 0, [c[i] for c in cols])
        ws.freeze_panes(1, 0)


def splice_rows(path: str, rows: Mapping[int, tuple[Sequence[Any], int]]) -> None:
    """Writes the rows of numbers into sheets of a closed xlsxwriter workbook: ``rows`` maps a
    sheet's index (0-based, in the order the sheets were added) to its columns and the row (0-based)
    they start at; each sheet's existing rows (its headings) stay above them."""
    src = Path(path)
    tmp = src.with_name(src.name + ".splice")
    # the fastest deflate: the rows compress well at any level, and level 1 takes a third of the time
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            m = re.fullmatch(r"xl/worksheets/sheet(\d+)\.xml", item.filename)
            if m and int(m.group(1)) - 1 in rows:
                columns, first = rows[int(m.group(1)) - 1]
                data = _with_rows(data.decode("utf-8"), columns, first).encode("utf-8")
            zout.writestr(item, data, compress_type=zipfile.ZIP_DEFLATED, compresslevel=1)
    os.replace(tmp, src)


def _with_rows(xml: str, columns: Sequence[Any], first: int) -> str:
    from ..io.sheets import column_letter

    n = len(columns[0]) if columns else 0
    # each number in its shortest exact form (%r); NaN and infinities as Excel's #N/A, as
    # xlsxwriter's nan_inf_to_errors writes them
    if all(bool(np.isfinite(np.asarray(c, dtype=float)).all()) for c in columns):
        columns = [np.asarray(c, dtype=float).tolist() for c in columns]
        row = '<row r="%d">' + "<c><v>%r</v></c>" * len(columns) + "</row>"
        body = "".join(row % (first + k + 1, *values) for k, values in enumerate(zip(*columns)))
    else:
        cells = [
            [f"<c><v>{v!r}</v></c>" if math.isfinite(v) else '<c t="e"><v>#N/A</v></c>' for v in c] for c in columns
        ]
        body = "".join(f'<row r="{first + k + 1}">{"".join(r)}</row>' for k, r in enumerate(zip(*cells)))
    last = f"{column_letter(max(len(columns), 1))}{max(first + n, 1)}"
    xml = re.sub(r'<dimension ref="[^"]*"/>', f'<dimension ref="A1:{last}"/>', xml, count=1)
    if "<sheetData/>" in xml:
        return xml.replace("<sheetData/>", f"<sheetData>{body}</sheetData>", 1)
    return xml.replace("</sheetData>", f"{body}</sheetData>", 1)


def _flatten(
    doc: Any, prefix: str, rows: list[tuple[str, Any]], tables: list[tuple[str, list[dict[str, Any]]]]
) -> None:
    """A document as (field, value) rows, nested fields dotted; a list of mappings is a table of its
    own, a list of numbers one row with the numbers side by side."""
    if isinstance(doc, Mapping):
        for k, v in doc.items():
            _flatten(v, f"{prefix}{k}.", rows, tables)
        return
    name = prefix[:-1]
    if isinstance(doc, list) and doc and all(isinstance(x, Mapping) for x in doc):
        tables.append((name, [dict(x) for x in doc]))
    elif isinstance(doc, list):
        rows.append((name, doc))
    else:
        rows.append((name, doc))


def document_rows(doc: Any) -> tuple[list[tuple[str, Any]], list[tuple[str, list[dict[str, Any]]]]]:
    """The (field, value) rows and the tables of a document, for an Inputs sheet."""
    rows: list[tuple[str, Any]] = []
    tables: list[tuple[str, list[dict[str, Any]]]] = []
    if isinstance(doc, Mapping):
        _flatten(doc, "", rows, tables)
    else:
        rows.append(("value", doc))
    return rows, tables


def _cell_value(v: Any) -> Any:
    if isinstance(v, bool) or v is None:
        return "" if v is None else str(v).lower()
    if isinstance(v, (int, float)):
        return v
    if isinstance(v, list):
        return ", ".join(str(x) for x in v)
    return str(v)


def write_workbook(
    path: str,
    result: SimulationResult,
    plan: PlanResult | None,
    summary: pd.DataFrame,
    sections: pd.DataFrame,
    inputs: dict[str, Any],
    standard: list[str] | None = None,
    time_step_s: float = 1.0,
    progress: Callable[[str], None] | None = None,
) -> None:
    import xlsxwriter

    from .flows import PHASES, chain_flows, node_label
    from .tables import on_time_grid

    say = progress or (lambda msg: None)
    native = result.timeseries
    ts = on_time_grid(native, time_step_s) if time_step_s > 0 else native
    std = [c for c in (standard or DEFAULT_STANDARD) if c in ts.columns]
    for c in ("time_s", "position_m"):
        if c not in std:
            std.insert(0, c)
    soc = [c for c in ts.columns if c.endswith("_soc")]
    std += [c for c in soc if c not in std]
    extra = ["time_s", *(c for c in ts.columns if c not in std)]
    wb = xlsxwriter.Workbook(path, {"nan_inf_to_errors": True})
    bold = wb.add_format({"bold": True, "text_wrap": True, "valign": "bottom"})
    key_fmt = wb.add_format({"italic": True, "font_color": "#666666"})
    num = wb.add_format({"num_format": "0.000"})
    sheets: list[str] = []
    splice: dict[int, tuple[Sequence[Any], int]] = {}

    def sheet(name: str) -> Any:
        sheets.append(name)
        return wb.add_worksheet(name)

    ws = sheet("Summary")
    ws.write_row(0, 0, ["Quantity", "Value", "Unit"], bold)
    for i, (q, v, u, _k) in enumerate(summary.itertuples(index=False), start=1):
        ws.write_row(i, 0, [q, _cell_value(v), u])
    ws.set_column(0, 0, 70)
    ws.set_column(1, 1, 18, num)

    ws = sheet("Sections")
    cols = list(sections.columns)
    ws.write_row(0, 0, [heading(c) for c in cols], bold)
    ws.write_row(1, 0, cols, key_fmt)
    for i, row in enumerate(sections.itertuples(index=False), start=HEADER_ROWS):
        ws.write_row(i, 0, [_cell_value(v) for v in row])
    ws.set_row(0, 45)
    ws.set_column(0, 0, 28)
    ws.set_column(1, len(cols), 14)
    ws.freeze_panes(HEADER_ROWS, 1)

    flows = chain_flows(native, result.summary["chain"])
    ws = sheet("Energy_Flows")
    ws.write_row(0, 0, ["Phase", "From", "To", "Energy [kWh]"], bold)
    r = 1
    for phase in PHASES:
        for a, b, v in flows[phase]:
            ws.write_row(r, 0, [phase, node_label(a), node_label(b), v])
            r += 1
    ws.set_column(0, 2, 30)

    def table(name: str, df: pd.DataFrame) -> str:
        """A time series on ``name`` (``name_2``, ... past a sheet's rows); returns the first sheet."""
        per_sheet = SHEET_ROWS - HEADER_ROWS
        columns = [df[c].to_numpy(dtype=float) for c in df.columns]
        for part, first in enumerate(range(0, max(len(df), 1), per_sheet)):
            title = name if part == 0 else f"{name}_{part + 1}"
            if len(df) > LONG_SHEET_ROWS:
                say(f"writing xlsx: {title} ({min(per_sheet, len(df) - first):,} rows)")
            ws = sheet(title)
            ws.write_row(0, 0, [heading(c) for c in df.columns], bold)
            ws.write_row(1, 0, list(df.columns), key_fmt)
            ws.set_row(0, 45)
            ws.set_column(0, len(df.columns), 14)
            ws.freeze_panes(HEADER_ROWS, 1)
            splice[len(sheets) - 1] = ([c[first : first + per_sheet] for c in columns], HEADER_ROWS)
        return name

    table("Standard_Output", ts[std])
    ws = wb.get_worksheet_by_name("Standard_Output")
    # the charts draw what the first sheet holds
    n = min(len(ts), SHEET_ROWS - HEADER_ROWS)
    col = {c: j for j, c in enumerate(std)}
    first, last = HEADER_ROWS, HEADER_ROWS + n - 1

    def chart(title: str, x: str, ys: Sequence[str], y_title: str, anchor: tuple[int, int]) -> None:
        ch = wb.add_chart({"type": "scatter", "subtype": "straight"})
        for y in ys:
            ch.add_series(
                {
                    "name": ["Standard_Output", 0, col[y]],
                    "categories": ["Standard_Output", first, col[x], last, col[x]],
                    "values": ["Standard_Output", first, col[y], last, col[y]],
                    "line": {"width": 1.25},
                }
            )
        ch.set_title({"name": title})
        ch.set_x_axis({"name": heading(x)})
        ch.set_y_axis({"name": y_title})
        ch.set_legend({"position": "bottom"})
        ch.set_size({"width": 900, "height": 380})
        ws.insert_chart(anchor[0], anchor[1], ch)

    c0 = len(std) + 1
    if "speed_kmh" in col:
        chart("Speed over time", "time_s", ["speed_kmh"], "Speed [km/h]", (2, c0))
        chart("Speed over position", "position_m", ["speed_kmh"], "Speed [km/h]", (22, c0))
    powers = [c for c in ("pantograph_kw", "power_wheel_kw", "auxiliary_kw", "rheostat_kw") if c in col]
    if powers:
        chart("Power over time", "time_s", powers, "Power [kW]", (42, c0))
        chart("Power over position", "position_m", powers, "Power [kW]", (62, c0))
    if soc:
        chart("State of charge over time", "time_s", soc, "State of charge [-]", (82, c0))
    table("Additional_Outputs", ts[extra])

    docs = [
        ("Inputs_scenario", inputs.get("scenario")),
        ("Inputs_train", inputs.get("train")),
        ("Inputs_topology", inputs.get("topology")),
        ("Inputs_line", inputs.get("track_or_profile")),
        ("Inputs_options", inputs.get("options")),
    ]
    for name, doc in docs:
        if doc is None:
            continue
        ws = sheet(name)
        ws.write_row(0, 0, ["Field", "Value", "Unit"], bold)
        ws.write_row(1, 0, ["railwatt version", inputs["railwatt_version"], ""])
        rows, tables = document_rows(doc)
        r = 2
        for field, value in rows:
            ws.write_row(r, 0, [field, _cell_value(value), unit_of(field) if isinstance(value, (int, float)) else ""])
            r += 1
        for tname, items in tables:
            r += 1
            ws.write(r, 0, tname, bold)
            keys = list(dict.fromkeys(k for it in items for k in it))
            ws.write_row(r + 1, 0, keys, bold)
            for k, it in enumerate(items):
                ws.write_row(r + 2 + k, 0, [_cell_value(it.get(key)) for key in keys])
            r += len(items) + 3
        if name == "Inputs_options" and plan is not None:
            r += 1
            ws.write(r, 0, "plan", bold)
            for field, value in document_rows({k: v for k, v in plan.summary.items() if k != "sections"})[0]:
                r += 1
                ws.write_row(
                    r, 0, [field, _cell_value(value), unit_of(field) if isinstance(value, (int, float)) else ""]
                )
        ws.set_column(0, 0, 44)
        ws.set_column(1, 1, 40)
    wb.close()
    splice_rows(path, splice)
