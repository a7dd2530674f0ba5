"""Writes examples/scenario.xlsx: a scenario in the layout of the manual's input workbook (sheets
General_Inputs, Topology_Specification and Output_Specification, a field per row: its name in
column A, its value in column B). Run it after changing the fields below."""

from pathlib import Path

import openpyxl
from openpyxl.styles import Font

OUT = Path(__file__).resolve().parents[1] / "examples" / "scenario.xlsx"

SHEETS = {
    "General_Inputs": [
        ("train", "metro_750v", "a library name or a train file beside the workbook"),
        ("track", "yizhuang_metro", "the line: a library name or a track file"),
        ("trajectory_mode", "coasting", "all-out, reduced-speed, coasting or energy-optimal"),
        ("season", "summer", "summer, winter or autumn-spring (the auxiliaries' base load)"),
        ("partial_switch_off", "off", "switch traction drives off at part load"),
    ],
    "Topology_Specification": [
        ("auxiliary_connection", "topology", "where the auxiliaries draw: as the topology says"),
    ],
    "Output_Specification": [
        ("standard_output", "time_s, position_m, speed_kmh, pantograph_kw, auxiliary_kw", "signals, comma-separated"),
        ("formats", "xlsx, csv, json", "what railwatt run --out writes"),
    ],
}


def main() -> None:
    wb = openpyxl.Workbook()
    wb.remove(wb.active)
    for name, rows in SHEETS.items():
        ws = wb.create_sheet(name)
        ws.append(["field", "value", "what it is"])
        for cell in ws[1]:
            cell.font = Font(bold=True)
        for row in rows:
            ws.append(list(row))
        ws.column_dimensions["A"].width = 24
        ws.column_dimensions["B"].width = 56
        ws.column_dimensions["C"].width = 60
    wb.save(OUT)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
