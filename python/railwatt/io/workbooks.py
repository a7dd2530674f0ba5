"""Excel inputs in the original tool's layouts: a component's efficiency map (a sheet
``efficiencymap`` with speeds along a row, powers down a column and efficiencies in the block, manual
4.2.3) and a scenario workbook (sheets General_Inputs, Topology_Specification, Output_Specification
with a field per row: name in column A, value in column B). Errors name the sheet and the cell."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import SpecError
from .documents import check_readable


def _cell(ws: Any, r: int, c: int) -> str:
    from openpyxl.utils import get_column_letter

    return f"{ws.title}!{get_column_letter(c)}{r}"


def _open(path: str | Path, sheet: str) -> Any:
    import openpyxl

    path = Path(path)
    check_readable(path)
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


#: how the values of an efficiency workbook are given
UNITS = ("percent", "per_unit")


def read_efficiency_map(path: str | Path, sheet: str = "efficiencymap", unit: str | None = None) -> dict[str, Any]:
    """The efficiency map of a sheet as a spec ``{power_pu, speed_pu, values}``: the first row with
    numbers from column B on holds the speeds, the rows below with a number in column A the powers
    and, to their right, the efficiencies. ``unit``: ``percent`` or ``per_unit`` for every value;
    without it, the efficiencies are per unit when every one is at most 1 and per cent when every
    one is above 1 (a mix is an error naming the cells), and an axis is in per cent when it goes
    beyond 1.5."""
    _check_unit(path, unit)
    return _map_of(_open(path, sheet), str(path), sheet, unit)


def _check_unit(path: str | Path, unit: str | None) -> None:
    if unit is not None and unit not in UNITS:
        raise SpecError([(str(path), "unit", f"{unit!r}: use percent or per_unit")])


def _map_of(ws: Any, f: str, sheet: str, unit: str | None) -> dict[str, Any]:
    """The map on an open worksheet (see :func:`read_efficiency_map`)."""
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

    eta_scale = _efficiency_scale(f, ws, sheet, unit, values, head + 1, 2)
    return {
        "power_pu": _axis(powers, unit),
        "speed_pu": _axis([float(s) for s in speeds], unit),
        "values": [[v / eta_scale for v in line] for line in values],
    }


def _axis(xs: list[float], unit: str | None) -> list[float]:
    """An axis in per unit: given in per cent with ``unit == "percent"``, or without a unit when it
    goes beyond 1.5."""
    percent = unit == "percent" if unit is not None else max(xs) > 1.5
    return [x / 100.0 for x in xs] if percent else [float(x) for x in xs]


def _efficiency_scale(
    f: str, ws: Any, sheet: str, unit: str | None, values: list[list[float]], row0: int, col0: int
) -> float:
    """100 for efficiencies in per cent, 1 for per unit: as ``unit`` says, else found from the values
    (all at most 1: per unit; all above: per cent; a mix is an error naming the cells)."""
    if unit is not None:
        return 100.0 if unit == "percent" else 1.0
    above = [(r, c) for r, line in enumerate(values) for c, v in enumerate(line) if v > 1.0]
    if above and len(above) < sum(len(line) for line in values):
        cells = [_cell(ws, row0 + r, col0 + c) for r, c in above[:3]]
        below = next((r, c) for r, line in enumerate(values) for c, v in enumerate(line) if v <= 1.0)
        raise SpecError(
            [
                (
                    f,
                    sheet,
                    f"the efficiencies mix per-unit and per-cent values ({', '.join(cells)} "
                    f"above 1, {_cell(ws, row0 + below[0], col0 + below[1])} at most 1): give the "
                    "unit (efficiency: {file: ..., unit: percent or per_unit})",
                )
            ]
        )
    return 100.0 if above else 1.0


def read_efficiency_curve(path: str | Path, sheet: str = "efficiencycurve", unit: str | None = None) -> dict[str, Any]:
    """A 1-D efficiency curve of a sheet as a spec ``{power_pu, values}``: powers in column A and
    efficiencies in column B, from the first row with numbers in both (a header row above is
    skipped) to the first empty row. Units as :func:`read_efficiency_map`."""
    _check_unit(path, unit)
    return _curve_of(_open(path, sheet), str(path), sheet, unit)


def _curve_of(ws: Any, f: str, sheet: str, unit: str | None) -> dict[str, Any]:
    """The curve on an open worksheet (see :func:`read_efficiency_curve`)."""
    rows = [tuple(row) + (None,) * (2 - len(row)) for row in ws.iter_rows(min_col=1, max_col=2, values_only=True)]
    first = next((r for r, row in enumerate(rows, start=1) if _num(row[0]) and _num(row[1])), None)
    if first is None:
        raise SpecError([(f, sheet, "no rows of powers (column A) and efficiencies (column B) found")])
    powers: list[float] = []
    values: list[float] = []
    issues: list[tuple[str, str, str]] = []
    for r in range(first, len(rows) + 1):
        p, v = rows[r - 1][:2]
        if p is None and v is None:
            break
        for c, x, what in ((1, p, "the power of this row"), (2, v, "an efficiency")):
            if not _num(x):
                issues.append((f, _cell(ws, r, c), f"{x!r} is not a number ({what})"))
        if _num(p) and _num(v):
            powers.append(float(p))
            values.append(float(v))
    if issues:
        raise SpecError(issues)
    eta_scale = _efficiency_scale(f, ws, sheet, unit, [[v] for v in values], first, 2)
    return {"power_pu": _axis(powers, unit), "values": [v / eta_scale for v in values]}


def read_efficiency(path: str | Path, sheet: str, unit: str | None = None) -> dict[str, Any]:
    """An efficiency sheet, map or curve as its layout says: a row with two or more numbers from
    column B on is a map's speeds, else the sheet is a curve (columns A and B)."""
    return efficiency_of_sheet(_open(path, sheet), str(path), unit)


def efficiency_of_sheet(ws: Any, file: str, unit: str | None = None) -> dict[str, Any]:
    """:func:`read_efficiency` on a worksheet already open (an openpyxl one, values only), of the
    workbook ``file`` (for messages)."""
    _check_unit(file, unit)
    is_map = any(
        sum(1 for v in row[1:] if _num(v)) >= 2 for row in ws.iter_rows(min_row=1, max_row=50, values_only=True)
    )
    return (_map_of if is_map else _curve_of)(ws, file, ws.title, unit)


SCENARIO_SHEETS = {
    "General_Inputs": "general_inputs",
    "Topology_Specification": "topology_specification",
    "Output_Specification": "output_specification",
}


def read_scenario_workbook(path: str | Path) -> dict[str, Any]:
    """A scenario from a workbook with the manual's sheets; a list value (signals, formats) is given
    comma-separated."""
    import openpyxl

    from ..options import catalogue

    path = Path(path)
    check_readable(path)
    try:
        wb = openpyxl.load_workbook(path, data_only=True)
        formulas = openpyxl.load_workbook(path, data_only=False)
    except Exception as e:  # openpyxl raises many kinds; the message is what matters
        raise SpecError([(str(path), "", f"not a readable XLSX workbook: {e}")]) from None
    flags = {name for name, o in catalogue().items() if o.kind == "flag"}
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
        raw = list(formulas[sheet].iter_rows(values_only=True))
        fields = {}
        for r, row in enumerate(ws.iter_rows(values_only=True), start=1):
            if not row or row[0] is None or (r == 1 and str(row[0]).strip().lower() in ("field", "parameter", "name")):
                continue
            key = str(row[0]).strip()
            value = row[1] if len(row) > 1 else None
            if not isinstance(row[0], str):
                issues.append((str(path), _cell(ws, r, 1), f"{row[0]!r} is not a field name"))
                continue
            given = raw[r - 1][1] if r - 1 < len(raw) and len(raw[r - 1]) > 1 else None
            if value is None and isinstance(given, str) and given.startswith("="):
                issues.append(
                    (
                        str(path),
                        _cell(ws, r, 2),
                        f"{key}: a formula without a saved value ({given}): "
                        "open and save the workbook in Excel, or type the value",
                    )
                )
                continue
            if key in ("standard_output", "formats") and isinstance(value, str):
                value = [v.strip() for v in value.split(",") if v.strip()]
            elif isinstance(value, str) and value.strip().lower() in ("on", "off", "yes", "no", "true", "false"):
                value = value.strip().lower() in ("on", "yes", "true")
            elif key in flags and _num(value) and value in (0, 1):
                value = bool(value)
            fields[key] = value
        doc[section] = fields
    if issues:
        raise SpecError(issues)
    return doc
