"""Tracks with their timetable from CSV, XLSX or YAML, in the column layout of the manual's Table 1."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

import math
from pathlib import Path

from ..errors import SpecError
from .documents import check_readable, read_document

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
    "receptivity_kw",
)
NUMERIC = (*COLUMNS[1:9], "receptivity_kw")


def read_track(path: str | Path) -> dict[str, Any]:
    """A track spec ``{name, source, rows: [...]}``; empty cells are absent values."""
    path = Path(path)
    f = str(path)
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml", ".json"):
        doc = read_document(path)
        doc.setdefault("name", path.stem)
        return doc
    import pandas as pd

    check_readable(path)
    try:
        if suffix in (".xlsx", ".xlsm", ".xls"):
            df = pd.read_excel(path, dtype=object)
        else:
            df = pd.read_csv(
                path, comment="#", skipinitialspace=True, dtype=object, keep_default_na=False, encoding="utf-8-sig"
            )
    except FileNotFoundError:
        raise SpecError([(f, "", "file not found")]) from None
    except Exception as e:
        raise SpecError([(f, "", f"cannot read the track: {e}")]) from None
    return {"name": path.stem, "source": f, "rows": rows_from_table(df, f)}


def rows_from_table(df: pd.DataFrame, file: str) -> list[dict[str, Any]]:
    """The rows of a track table as the core takes them; every bad cell named by its row."""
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
    rows: list[dict[str, Any]] = []
    for i, rec in enumerate(df.to_dict("records")):
        row: dict[str, Any] = {}
        for key, raw in rec.items():
            c = str(key)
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
                flag: Any = raw if not isinstance(raw, str) else raw.strip()
                row[c] = int(flag) if isinstance(flag, float) and flag.is_integer() else flag
        rows.append(row)
    if issues:
        raise SpecError(issues)
    return rows
