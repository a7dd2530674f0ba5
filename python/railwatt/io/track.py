"""Tracks with their timetable from CSV, XLSX or YAML, in the column layout of the manual's Table 1."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import SpecError
from .documents import read_document

COLUMNS = (
    "stop",
    "distance_km",
    "speed_limit_kmh",
    "height_m",
    "travel_time_s",
    "stopping_time_min",
    "arrival_s",
    "departure_s",
    "curve_radius_m",
    "tunnel",
    "neutral_section",
    "electrified",
)
NUMERIC = COLUMNS[1:9]


def read_track(path) -> dict:
    """A track spec ``{name, source, rows: [...]}``; empty cells are absent values."""
    path = Path(path)
    f = str(path)
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml", ".json"):
        doc = read_document(path)
        doc.setdefault("name", path.stem)
        return doc
    import pandas as pd

    try:
        if suffix in (".xlsx", ".xlsm", ".xls"):
            df = pd.read_excel(path, dtype=object)
        else:
            df = pd.read_csv(path, comment="#", skipinitialspace=True, dtype=object, keep_default_na=False)
    except FileNotFoundError:
        raise SpecError([(f, "", "file not found")]) from None
    except Exception as e:
        raise SpecError([(f, "", f"cannot read the track: {e}")]) from None
    return {"name": path.stem, "source": f, "rows": rows_from_table(df, f)}


def rows_from_table(df, file: str) -> list:
    df = df.rename(columns=lambda c: str(c).strip())
    issues = [
        (file, c, f"unknown column (the columns of the manual's Table 1 are: {', '.join(COLUMNS)})")
        for c in df.columns
        if c not in COLUMNS
    ]
    for c in ("distance_km", "speed_limit_kmh"):
        if c not in df.columns:
            issues.append((file, c, "missing column"))
    if issues:
        raise SpecError(issues)
    rows = []
    for i, rec in enumerate(df.to_dict("records")):
        row = {}
        for c, raw in rec.items():
            if (
                raw is None
                or (isinstance(raw, float) and math.isnan(raw))
                or (isinstance(raw, str) and not raw.strip())
            ):
                continue
            if c == "stop":
                row[c] = str(raw).strip()
            elif c in NUMERIC:
                try:
                    v = float(str(raw).replace(",", ".")) if isinstance(raw, str) else float(raw)
                except ValueError:
                    issues.append((file, f"rows[{i}].{c} (row {i + 2})", f"{raw!r} is not a number"))
                    continue
                if not math.isfinite(v):
                    issues.append((file, f"rows[{i}].{c} (row {i + 2})", f"{raw!r} is not a finite number"))
                    continue
                row[c] = v
            else:  # flags; the core checks their values
                row[c] = raw if not isinstance(raw, str) else raw.strip()
                if isinstance(row[c], float) and row[c].is_integer():
                    row[c] = int(row[c])
        rows.append(row)
    if issues:
        raise SpecError(issues)
    return rows
