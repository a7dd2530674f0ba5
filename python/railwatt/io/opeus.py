"""A train as a folder of component workbooks, the original tool's train data library (manual 2.1,
4.2): one workbook per component, named after its id in the report's Table 1 (``C00_vehicle.xlsx``,
``C05_motor.xlsx``, ... ``C30_infrastructure.xlsx``).

Each workbook has a sheet ``parameters``: the field name in column A, its value in column B and its
unit in column C (read off the name; a unit that disagrees with the name's is an error). Nested
fields are dotted (``resistance.k0_kn``, ``power_kw.winter``). An efficiency map lies on the sheet
``efficiencymap`` in the manual's layout (speeds along a row, powers down column A), a 1-D curve on
``efficiencycurve`` (powers in column A, efficiencies in column B); the row ``efficiency`` then names
the sheet, with ``percent`` or ``per_unit`` in column C (without the row, such a sheet is read with
its unit found from its values). Any other table (a tabulated effort, an open-circuit voltage over
state of charge) lies on a sheet named after its field, one column per key. ``C00_vehicle.xlsx`` also
has a sheet ``train`` with the train's name, description, source and topology.

A component's file name after ``CNN_`` is its id in the train; its number gives its kind (and the
motor's type, the inverter's semiconductor): a ``kind`` row that contradicts it is an error."""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import SpecError
from ..units import unit_of
from .sheets import column_letter, is_float_cell, write_workbook
from .workbooks import efficiency_of_sheet

#: Table 1 of the report: component id -> (kind, field fixed by the id)
TABLE_1: dict[int, tuple[str, dict[str, str]]] = {
    4: ("gearbox", {}),
    5: ("motor", {"type": "induction"}),
    6: ("motor", {"type": "synchronous"}),
    7: ("motor_inverter", {"semiconductor": "si"}),
    8: ("motor_inverter", {"semiconductor": "sic"}),
    9: ("rheostat_converter", {}),
    10: ("rheostat", {}),
    11: ("absorption_circuit", {}),
    12: ("line_converter", {}),
    13: ("transformer", {}),
    14: ("e_transformer", {}),
    15: ("line_inductor", {}),
    16: ("battery_converter", {}),
    17: ("battery", {}),
    19: ("dlc_converter", {}),
    20: ("dlc", {}),
    22: ("auxiliary_converter", {}),
    23: ("auxiliary_load", {}),
    24: ("auxiliary_converter", {}),
    25: ("auxiliary_load", {}),
    26: ("onboard_battery_converter", {}),
    27: ("onboard_battery_load", {}),
}
VEHICLE, INFRASTRUCTURE = 0, 30
#: the train's own fields, on C00's sheet ``train``
TRAIN_FIELDS = ("name", "description", "source", "topology")
PARAMETERS, TRAIN_SHEET, MAP_SHEET, CURVE_SHEET = "parameters", "train", "efficiencymap", "efficiencycurve"
_FILE = re.compile(r"^C(\d\d)_(\w+)\.xlsx$", re.IGNORECASE)
_HEADER = ("parameter", "value", "unit")


def number_of(comp: Mapping[str, Any]) -> int:
    """The Table 1 id of a component (the first that fits its kind and fixed fields)."""
    for number, (kind, fixed) in TABLE_1.items():
        if comp.get("kind") == kind and all(comp.get(k, v) == v for k, v in fixed.items()):
            return number
    raise SpecError([("<train>", "kind", f"{comp.get('kind')!r} has no id in Table 1")])


# ----------------------------------------------------------------------------------------- writing


def _is_table(value: Any) -> bool:
    """A mapping of equal-length lists of numbers (and scalars beside them), as a sheet of its own."""
    if not isinstance(value, Mapping):
        return False
    lists = [v for v in value.values() if isinstance(v, list)]
    return bool(lists) and all(
        all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v) and len(v) == len(lists[0])
        for v in lists
    )


def _flatten(doc: Mapping[str, Any], prefix: str, rows: list[tuple[str, Any]], tables: dict[str, Any]) -> None:
    for key, value in doc.items():
        path = f"{prefix}{key}"
        if key == "efficiency" and not prefix and isinstance(value, Mapping):
            tables[MAP_SHEET if "speed_pu" in value else CURVE_SHEET] = value
            rows.append((path, MAP_SHEET if "speed_pu" in value else CURVE_SHEET))
        elif _is_table(value):
            tables[path] = value
            for k, v in value.items():
                if not isinstance(v, list):
                    rows.append((f"{path}.{k}", v))
        elif isinstance(value, Mapping):
            _flatten(value, f"{path}.", rows, tables)
        elif isinstance(value, list):
            raise SpecError([("<train>", path, "a list that is no table of numbers cannot go into a workbook")])
        elif value is not None:
            rows.append((path, value))


def _value(cell: Any) -> Any:
    """A cell's value; a whole number shown with decimals (``122.0``) is a float."""
    v = cell.value
    if isinstance(v, int) and not isinstance(v, bool) and is_float_cell(cell):
        return float(v)
    return v


def _sheets(rows: list[tuple[str, Any]], tables: dict[str, Any], train: Any = None) -> dict[str, list[tuple[Any, ...]]]:
    """The sheets of one component workbook."""
    params: list[tuple[Any, ...]] = [_HEADER]
    for name, value in rows:
        unit = ("per_unit" if name == "efficiency" else "") if isinstance(value, str) else unit_of(name)
        params.append((name, value, unit))
    sheets = {PARAMETERS: params}
    if train:
        sheets[TRAIN_SHEET] = [("field", "value"), *((k, train[k]) for k in TRAIN_FIELDS if k in train)]
    for sheet, table in tables.items():
        if sheet == MAP_SHEET:
            sheets[sheet] = [
                ("power_pu \\ speed_pu", *table["speed_pu"]),
                *((p, *line) for p, line in zip(table["power_pu"], table["values"])),
            ]
        elif sheet == CURVE_SHEET:
            sheets[sheet] = [("power_pu", "efficiency"), *zip(table["power_pu"], table["values"])]
        else:
            cols = [k for k, v in table.items() if isinstance(v, list)]
            sheets[sheet] = [tuple(cols), *zip(*(table[c] for c in cols))]
    return sheets


def export_opeus(train: Mapping[str, Any], folder: str | Path, force: bool = False) -> list[Path]:
    """Writes a train document as a folder of component workbooks; returns the files written."""
    from .atomic import atomic_dir

    target = Path(folder)
    if target.exists() and any(target.iterdir()) and not force:
        raise SpecError([(str(target), "", "exists and is not empty (use --force to replace it)")])
    plan: list[tuple[str, list[tuple[str, Any]], dict[str, Any], Any]] = []
    rows: list[tuple[str, Any]] = []
    tables: dict[str, Any] = {}
    _flatten(train.get("vehicle", {}), "", rows, tables)
    plan.append((f"C{VEHICLE:02d}_vehicle.xlsx", rows, tables, train))
    for cid, comp in train.get("components", {}).items():
        rows, tables = [], {}
        _flatten(comp, "", rows, tables)
        plan.append((f"C{number_of(comp):02d}_{cid}.xlsx", rows, tables, None))
    if "infrastructure" in train:
        rows, tables = [], {}
        _flatten(train["infrastructure"], "", rows, tables)
        plan.append((f"C{INFRASTRUCTURE:02d}_infrastructure.xlsx", rows, tables, None))

    def write(tmp: Path) -> None:
        for name, r, t, tr in plan:
            write_workbook(tmp / name, _sheets(r, t, tr), widths={PARAMETERS: (34, 24, 10)})

    atomic_dir(target, write)
    return [target / name for name, *_ in plan]


# ----------------------------------------------------------------------------------------- reading


def _set(doc: dict[str, Any], dotted: str, value: Any) -> None:
    *parents, last = dotted.split(".")
    for p in parents:
        doc = doc.setdefault(p, {})
    doc[last] = value


def _cell(sheet: str, row: int, col: int) -> str:
    return f"{sheet}!{column_letter(col)}{row}"


class _Reader:
    """Reads one folder, gathering every problem with its file and cell, and where each field came from."""

    def __init__(self) -> None:
        self.issues: list[tuple[str, str, str]] = []
        self.where: dict[str, tuple[str, str]] = {}  # train field path -> (file, cell)

    def problem(self, file: Path, where: str, message: str) -> None:
        self.issues.append((str(file), where, message))

    def workbook(self, path: Path) -> Any:
        import openpyxl

        from .documents import check_readable

        check_readable(path)
        try:
            return openpyxl.load_workbook(path, data_only=True)
        except Exception as e:  # openpyxl raises many kinds; the message is what matters
            self.problem(path, "", f"not a readable XLSX workbook: {e}")
            return None

    def parameters(self, path: Path, wb: Any, prefix: str) -> dict[str, Any]:
        """The sheet ``parameters`` as a (nested) mapping; efficiency sheets and tables read in."""
        doc: dict[str, Any] = {}
        if PARAMETERS not in wb.sheetnames:
            self.problem(path, "", f"no sheet '{PARAMETERS}' (the workbook has: {', '.join(wb.sheetnames)})")
            return doc
        ws = wb[PARAMETERS]
        for r, cells in enumerate(ws.iter_rows(min_col=1, max_col=3), start=1):
            name, value, unit = (tuple(_value(c) for c in cells) + (None, None, None))[:3]
            if r == 1 and tuple(str(x).lower() if x else x for x in (name, value, unit)) == _HEADER:
                continue
            if name is None and value is None:
                continue
            if not isinstance(name, str) or not name.strip():
                self.problem(path, _cell(PARAMETERS, r, 1), f"{name!r} is not a field name")
                continue
            name = name.strip()
            if value is None:
                self.problem(path, _cell(PARAMETERS, r, 2), f"{name}: no value")
                continue
            if name == "efficiency" and isinstance(value, str):
                eff = self.efficiency(path, wb, value, unit, r)
                if eff is not None:
                    doc["efficiency"] = eff
                    self.where[f"{prefix}efficiency"] = (str(path), value)
                continue
            expected = unit_of(name)
            if unit not in (None, "") and isinstance(value, (int, float)) and str(unit).strip() != expected:
                self.problem(
                    path,
                    _cell(PARAMETERS, r, 3),
                    f"{name}: the unit is {expected or 'none'} (read off the name), not {unit!r}",
                )
                continue
            if isinstance(value, str):
                value = value.strip()
            _set(doc, name, value)
            self.where[f"{prefix}{name}"] = (str(path), _cell(PARAMETERS, r, 2))
        if "efficiency" not in doc:
            for sheet in (MAP_SHEET, CURVE_SHEET):
                if sheet in wb.sheetnames:
                    eff = self.efficiency(path, wb, sheet, None, None)
                    if eff is not None:
                        doc["efficiency"] = eff
                        self.where[f"{prefix}efficiency"] = (str(path), sheet)
        for sheet in wb.sheetnames:
            if sheet not in (PARAMETERS, TRAIN_SHEET, MAP_SHEET, CURVE_SHEET):
                self.table(path, wb[sheet], doc, prefix)
        return doc

    def efficiency(self, path: Path, wb: Any, sheet: str, unit: Any, row: int | None) -> dict[str, Any] | None:
        unit = None if unit in (None, "") else str(unit).strip()
        where = _cell(PARAMETERS, row, 2) if row else sheet
        if sheet not in wb.sheetnames:
            self.problem(path, where, f"efficiency: no sheet '{sheet}' (the workbook has: {', '.join(wb.sheetnames)})")
            return None
        try:
            return efficiency_of_sheet(wb[sheet], str(path), unit)
        except SpecError as e:
            self.issues.extend(e.issues)
            return None

    def table(self, path: Path, ws: Any, doc: dict[str, Any], prefix: str) -> None:
        rows = [tuple(_value(c) for c in row) for row in ws.iter_rows()]
        if not rows or not any(v is not None for v in rows[0]):
            self.problem(path, ws.title, "an empty sheet (a table has its keys in row 1)")
            return
        keys = [k for k in rows[0] if k is not None]
        cols: dict[str, list[Any]] = {str(k): [] for k in keys}
        for r, row in enumerate(rows[1:], start=2):
            if all(v is None for v in row[: len(keys)]):
                break
            for c, k in enumerate(keys, start=1):
                v = row[c - 1] if c - 1 < len(row) else None
                if not isinstance(v, (int, float)) or isinstance(v, bool):
                    self.problem(path, f"{ws.title}!{column_letter(c)}{r}", f"{v!r} is not a number ({k})")
                    v = float("nan")
                cols[str(k)].append(v)
        for k, values in cols.items():
            _set(doc, f"{ws.title}.{k}", values)
        self.where[f"{prefix}{ws.title}"] = (str(path), ws.title)


def import_opeus(folder: str | Path) -> dict[str, Any]:
    """A train document from a folder of component workbooks, checked as a run checks a train:
    every problem at once, named by the file and cell it came from."""
    from .. import _core
    from .documents import to_json

    root = Path(folder)
    if not root.is_dir():
        raise SpecError([(str(root), "", "not a folder (give the folder of the component workbooks)")])
    rd = _Reader()
    train: dict[str, Any] = {}
    components: dict[str, Any] = {}
    infrastructure: dict[str, Any] | None = None
    files = sorted(p for p in root.iterdir() if p.suffix.lower() == ".xlsx" and not p.name.startswith("~$"))
    if not files:
        raise SpecError([(str(root), "", "no component workbooks (C00_vehicle.xlsx, C05_motor.xlsx, ...)")])
    for path in files:
        m = _FILE.match(path.name)
        if not m:
            rd.problem(path, "", "not named as a component of Table 1 (CNN_name.xlsx, e.g. C05_motor.xlsx)")
            continue
        number, cid = int(m.group(1)), m.group(2)
        if number not in TABLE_1 and number not in (VEHICLE, INFRASTRUCTURE):
            known = ", ".join(f"C{n:02d}" for n in sorted([VEHICLE, *TABLE_1, INFRASTRUCTURE]))
            rd.problem(path, "", f"C{number:02d} is not a component of Table 1 ({known})")
            continue
        wb = rd.workbook(path)
        if wb is None:
            continue
        if number == VEHICLE:
            train["vehicle"] = rd.parameters(path, wb, "vehicle.")
            if TRAIN_SHEET in wb.sheetnames:
                for r, (k, v) in enumerate(wb[TRAIN_SHEET].iter_rows(min_col=1, max_col=2, values_only=True), 1):
                    if r == 1 and k == "field" or k is None:
                        continue
                    if k not in TRAIN_FIELDS:
                        rd.problem(
                            path, f"{TRAIN_SHEET}!A{r}", f"{k!r}: the train's fields are {', '.join(TRAIN_FIELDS)}"
                        )
                    elif v is not None:
                        train[str(k)] = str(v)
                        rd.where[str(k)] = (str(path), f"{TRAIN_SHEET}!B{r}")
            continue
        if number == INFRASTRUCTURE:
            infrastructure = rd.parameters(path, wb, "infrastructure.")
            continue
        if cid in components:
            rd.problem(path, "", f"a second workbook for the component '{cid}'")
            continue
        prefix = f"components.{cid}."
        comp = rd.parameters(path, wb, prefix)
        kind, fixed = TABLE_1[number]
        for k, v in {"kind": kind, **fixed}.items():
            if k in comp and comp[k] != v:
                where = rd.where.get(prefix + k, (str(path), ""))[1]
                rd.problem(path, where, f"{k}: {comp[k]!r} contradicts the file's id C{number:02d} ({k} {v})")
            comp.setdefault(k, v)
        components[cid] = {"kind": comp.pop("kind"), **comp}
    if "vehicle" not in train and not any(p.name.upper().startswith("C00_") for p in files):
        rd.problem(root, "", "no C00_vehicle.xlsx: the vehicle's data is missing")
    if rd.issues:
        raise SpecError(rd.issues)
    train.setdefault("name", root.name)
    doc = {k: train[k] for k in TRAIN_FIELDS if k in train}
    doc["vehicle"] = train.get("vehicle", {})
    doc["components"] = components
    if infrastructure is not None:
        doc["infrastructure"] = infrastructure
    problems = _core.validate("train", to_json(doc))
    if problems:
        raise SpecError(_locate(problems, rd.where))
    return doc


def _locate(issues: list[tuple[str, str, str]], where: Mapping[str, tuple[str, str]]) -> list[tuple[str, str, str]]:
    """The core's problems with a train read from workbooks, named by the file and cell the field came
    from (the longest known prefix of the field's path)."""
    out = []
    for _, path, message in issues:
        probe = path
        while probe and probe not in where:
            probe = probe.rsplit(".", 1)[0] if "." in probe else ""
        file, cell = where.get(probe, ("", ""))
        out.append((file, f"{cell} ({path})" if cell else path, message) if file else ("<train>", path, message))
    return out
