"""Excel inputs in the original tool's layouts: a component's efficiency map (a sheet
``efficiencymap`` with speeds along a row, powers down a column and efficiencies in the block, manual
4.2.3) and a scenario workbook (sheets General_Inputs, Topology_Specification, Output_Specification
with a field per row: name in column A, value in column B). Errors name the sheet and the cell."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import SpecError


def _cell(ws: Any, r: int, c: int) -> str:
    from openpyxl.utils import get_column_letter

    return f"{ws.title}!{get_column_letter(c)}{r}"


def _open(path: str | Path, sheet: str) -> Any:
    import openpyxl

    path = Path(path)
    try:
        wb = openpyxl.load_workbook(path, data_only=True, read_only=False)
    except FileNotFoundError:
        raise SpecError([(str(path), "", "file not found")]) from None
    except Exception as e:
        raise SpecError([(str(path), "", f"not a readable XLSX workbook: {e}")]) from None
    if sheet not in wb.sheetnames:
        raise SpecError([(str(path), sheet, f"no sheet '{sheet}' (the workbook has: {', '.join(wb.sheetnames)})")])
    return wb[sheet]


def _num(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def read_efficiency_map(path: str | Path, sheet: str = "efficiencymap") -> dict[str, Any]:
    """The efficiency map of a sheet as a spec ``{power_pu, speed_pu, values}``: the first row with
    numbers from column B on holds the speeds, the rows below with a number in column A the powers
    and, to their right, the efficiencies. Percentages (values above 1.5) are converted."""
    ws = _open(path, sheet)
    f = str(path)
    rows = list(ws.iter_rows(values_only=True))
    head = None
    for r, row in enumerate(rows, start=1):
        nums = [v for v in row[1:] if v is not None]
        if len(nums) >= 2 and all(_num(v) for v in nums):
            head = r
            break
    if head is None:
        raise SpecError([(f, sheet, "no row of speeds found (numbers from column B on)")])
    speeds = [v for v in rows[head - 1][1:] if v is not None]
    n = len(speeds)
    powers: list[float] = []
    values: list[list[float]] = []
    issues: list[tuple[str, str, str]] = []
    for r in range(head + 1, len(rows) + 1):
        row = rows[r - 1]
        if row[0] is None and all(v is None for v in row[1 : n + 1]):
            break
        if not _num(row[0]):
            issues.append((f, _cell(ws, r, 1), f"{row[0]!r} is not a number (the power of this row)"))
            continue
        powers.append(float(row[0]))
        line: list[float] = []
        for c in range(2, n + 2):
            v = row[c - 1] if c - 1 < len(row) else None
            if not _num(v):
                issues.append((f, _cell(ws, r, c), f"{v!r} is not a number (an efficiency)"))
                v = float("nan")
            line.append(float(v))  # type: ignore[arg-type]  # a number: checked above
        values.append(line)
    if not powers:
        issues.append((f, _cell(ws, head + 1, 1), "no rows of powers and efficiencies below the speeds"))
    if issues:
        raise SpecError(issues)

    def scale(xs: list[float]) -> list[float]:
        return [x / 100.0 for x in xs] if max(xs) > 1.5 else [float(x) for x in xs]

    flat = [v for line in values for v in line]
    eta_scale = 100.0 if max(flat) > 1.5 else 1.0
    return {
        "power_pu": scale(powers),
        "speed_pu": scale([float(s) for s in speeds]),
        "values": [[v / eta_scale for v in line] for line in values],
    }


SCENARIO_SHEETS = {
    "General_Inputs": "general_inputs",
    "Topology_Specification": "topology_specification",
    "Output_Specification": "output_specification",
}


def read_scenario_workbook(path: str | Path) -> dict[str, Any]:
    """A scenario from a workbook with the manual's sheets; a list value (signals, formats) is given
    comma-separated."""
    import openpyxl

    path = Path(path)
    try:
        wb = openpyxl.load_workbook(path, data_only=True)
    except Exception as e:
        raise SpecError([(str(path), "", f"not a readable XLSX workbook: {e}")]) from None
    missing = [s for s in ("General_Inputs",) if s not in wb.sheetnames]
    if missing:
        raise SpecError(
            [(str(path), missing[0], f"no sheet '{missing[0]}' (the workbook has: {', '.join(wb.sheetnames)})")]
        )
    doc, issues = {}, []
    for sheet, section in SCENARIO_SHEETS.items():
        if sheet not in wb.sheetnames:
            continue
        ws = wb[sheet]
        fields = {}
        for r, row in enumerate(ws.iter_rows(values_only=True), start=1):
            if not row or row[0] is None or (r == 1 and str(row[0]).strip().lower() in ("field", "parameter", "name")):
                continue
            key = str(row[0]).strip()
            value = row[1] if len(row) > 1 else None
            if not isinstance(row[0], str):
                issues.append((str(path), _cell(ws, r, 1), f"{row[0]!r} is not a field name"))
                continue
            if key in ("standard_output", "formats") and isinstance(value, str):
                value = [v.strip() for v in value.split(",") if v.strip()]
            elif isinstance(value, str) and value.strip().lower() in ("on", "off", "yes", "no", "true", "false"):
                value = value.strip().lower() in ("on", "yes", "true")
            fields[key] = value
        doc[section] = fields
    if issues:
        raise SpecError(issues)
    return doc
