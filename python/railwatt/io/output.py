"""Writing tables, atomically (see ``railwatt.io.atomic``)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import SpecError
from ..extras import require
from .atomic import atomic

if TYPE_CHECKING:
    import pandas as pd


def check_table_path(path: str | Path) -> str:
    """The suffix of a table file to write, checked (and what it needs installed), before any work."""
    suffix = Path(path).suffix.lower()
    if suffix not in (".csv", ".parquet", ".xlsx"):
        raise SpecError([(str(path), "", "tables can be written as .csv, .xlsx or .parquet")])
    if suffix == ".parquet":
        require("pyarrow", "a Parquet file")
    return suffix


def write_table(df: pd.DataFrame, path: str | Path) -> None:
    """Writes a table as .csv, .xlsx or .parquet (by the suffix)."""
    path = Path(path)
    suffix = check_table_path(path)

    def write(tmp: str) -> None:
        if suffix == ".csv":
            df.to_csv(tmp, index=False)
        elif suffix == ".xlsx":
            df.to_excel(tmp, index=False, engine="openpyxl")
        else:
            df.to_parquet(tmp, index=False)

    atomic(path, write)
