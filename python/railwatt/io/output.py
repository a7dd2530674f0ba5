"""Writing tables and documents, atomically (see ``railwatt.io.atomic``)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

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


def write_train_yaml(train: Mapping[str, Any], header: str, out: str | Path, force: bool = False) -> Path:
    """Writes a train document as YAML, after ``header`` (comment lines) and the schema line an
    editor reads; refuses to overwrite an existing file unless ``force``."""
    import yaml

    from ..schemas import modeline

    target = Path(out)
    if target.exists() and not force:
        raise SpecError([(str(target), "", "exists already (use --force to overwrite)")])
    body = yaml.safe_dump(dict(train), sort_keys=False, width=100, allow_unicode=True)
    atomic(target, lambda p: Path(p).write_text(header + modeline("train", target) + body, encoding="utf-8"))
    return target
