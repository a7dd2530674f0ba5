"""The Excel workbook of a run (manual 3.2.2): Summary, Sections, Standard_Output with native charts
over time and over position, Additional_Outputs, Inputs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

    from ..results import PlanResult, SimulationResult

import json

import yaml

#: the most rows of one worksheet (Excel's limit, the header row included)
SHEET_ROWS = 1_048_576


def write_table(wb: Any, name: str, df: pd.DataFrame, header: Any) -> None:
    """A table under a header row on the sheet ``name``, written row by row (so that it works in
    constant-memory mode too); past a sheet's rows it goes on in ``name_2``, ``name_3``, ...: no
    row is dropped."""
    cols = [df[c].astype(str).tolist() if df[c].dtype == "category" else df[c].tolist() for c in df.columns]
    per_sheet = SHEET_ROWS - 1
    for part, first in enumerate(range(0, max(len(df), 1), per_sheet)):
        ws = wb.add_worksheet(name if part == 0 else f"{name}_{part + 1}")
        ws.write_row(0, 0, list(df.columns), header)
        for i in range(first, min(first + per_sheet, len(df))):
            ws.write_row(i - first + 1, 0, [c[i] for c in cols])
        ws.freeze_panes(1, 0)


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


def write_workbook(
    path: str,
    result: SimulationResult,
    plan: PlanResult | None,
    summary: pd.DataFrame,
    sections: pd.DataFrame,
    inputs: dict[str, Any],
    standard: list[str] | None = None,
) -> None:
    import xlsxwriter

    ts = result.timeseries
    std = [c for c in (standard or DEFAULT_STANDARD) if c in ts.columns]
    for c in ("time_s", "position_m"):
        if c not in std:
            std.insert(0, c)
    soc = [c for c in ts.columns if c.endswith("_soc")]
    std += [c for c in soc if c not in std]
    extra = [c for c in ts.columns if c not in std]
    wb = xlsxwriter.Workbook(path, {"nan_inf_to_errors": True})
    bold = wb.add_format({"bold": True})
    num = wb.add_format({"num_format": "0.000"})

    ws = wb.add_worksheet("Summary")
    ws.write_row(0, 0, list(summary.columns), bold)
    for i, row in enumerate(summary.itertuples(index=False), start=1):
        ws.write(i, 0, row[0])
        ws.write(i, 1, row[1] if not isinstance(row[1], (dict, list)) else json.dumps(row[1]))
        ws.write(i, 2, row[2])
    ws.set_column(0, 0, 62)
    ws.set_column(1, 1, 18, num)

    ws = wb.add_worksheet("Sections")
    ws.write_row(0, 0, list(sections.columns), bold)
    for i, row in enumerate(sections.itertuples(index=False), start=1):
        ws.write_row(i, 0, list(row))
    ws.set_column(0, 0, 28)

    write_table(wb, "Standard_Output", ts[std], bold)
    ws = wb.get_worksheet_by_name("Standard_Output")
    # the charts draw what the first sheet holds
    n = min(len(ts), SHEET_ROWS - 1)
    col = {c: j for j, c in enumerate(std)}

    def chart(title: str, x: str, ys: Sequence[str], x_title: str, anchor: tuple[int, int]) -> None:
        ch = wb.add_chart({"type": "scatter", "subtype": "straight"})
        for y in ys:
            ch.add_series(
                {
                    "name": y,
                    "categories": ["Standard_Output", 1, col[x], n, col[x]],
                    "values": ["Standard_Output", 1, col[y], n, col[y]],
                    "line": {"width": 1.25},
                }
            )
        ch.set_title({"name": title})
        ch.set_x_axis({"name": x_title})
        ch.set_size({"width": 900, "height": 360})
        ws.insert_chart(anchor[0], anchor[1], ch)

    c0 = len(std) + 1
    if "speed_kmh" in col:
        chart("Speed over time", "time_s", ["speed_kmh"], "time [s]", (1, c0))
        chart("Speed over position", "position_m", ["speed_kmh"], "position [m]", (20, c0))
    powers = [c for c in ("pantograph_kw", "power_wheel_kw", "auxiliary_kw", "rheostat_kw") if c in col]
    if powers:
        chart("Power over time", "time_s", powers, "time [s]", (39, c0))
        chart("Power over position", "position_m", powers, "position [m]", (58, c0))
    if soc:
        chart("State of charge over time", "time_s", soc, "time [s]", (77, c0))
    write_table(wb, "Additional_Outputs", ts[["time_s", *extra]], bold)

    ws = wb.add_worksheet("Inputs")
    ws.write(0, 0, "railwatt version", bold)
    ws.write(0, 1, inputs["railwatt_version"])
    r = 2
    for key in ("scenario", "options", "train", "topology", "track_or_profile"):
        ws.write(r, 0, key, bold)
        r += 1
        text = (
            yaml.safe_dump(inputs[key], sort_keys=False, width=200) if not isinstance(inputs[key], str) else inputs[key]
        )
        for line in text.splitlines():
            ws.write(r, 0, line)
            r += 1
        r += 1
    if plan is not None:
        ws.write(r, 0, "plan", bold)
        ws.write(r + 1, 0, json.dumps({k: v for k, v in plan.summary.items() if k != "sections"}))
    ws.set_column(0, 0, 120)
    wb.close()
