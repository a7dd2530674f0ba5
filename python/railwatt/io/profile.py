"""Speed profiles from CSV or XLSX: columns ``time_s`` and ``speed_kmh`` or ``speed_mps`` (both, when
they agree), optionally ``position_m``, ``gradient_permille``, ``curve_radius_m``, ``tunnel``,
``neutral_section``, ``electrified``, ``receptivity_kw`` (empty: the train's). A trajectory that ``railwatt plan --out`` wrote reads back as it
is (its ``acceleration_mps2`` and ``drive`` are the plan's own, derived from the speeds: read, not
used), and so does the manual's Table 2 layout (``time``, ``position``, ``speed`` in m/s,
``acceleration``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd

from pathlib import Path

import numpy as np

from ..errors import SpecError
from .documents import check_readable

NUMERIC = ("time_s", "speed_kmh", "speed_mps", "position_m", "gradient_permille", "curve_radius_m", "receptivity_kw")
# columns whose empty cells mean "the train's" (read as NaN)
MAY_BE_EMPTY = ("receptivity_kw",)
FLAGS = ("tunnel", "neutral_section", "electrified")
# what a plan's trajectory carries beside the profile: the step's acceleration and its mode
DERIVED = ("acceleration_mps2", "drive")
KNOWN = NUMERIC + FLAGS + DERIVED
# the manual's Table 2 (the original tool's trajectory files), in SI units
TABLE_2 = {"time": "time_s", "position": "position_m", "speed": "speed_mps", "acceleration": "acceleration_mps2"}
# two speed columns agree within this (relative, m/s)
SPEEDS_AGREE = 1e-6


def read_profile(path: str | Path) -> dict[str, np.ndarray]:
    """Reads a profile file into the profile spec (a dict of numpy arrays, speeds in m/s)."""
    import pandas as pd

    path = Path(path)
    f = str(path)
    check_readable(path)
    try:
        if path.suffix.lower() in (".xlsx", ".xlsm", ".xls"):
            df = pd.read_excel(path)
        else:
            df = pd.read_csv(path, comment="#", skipinitialspace=True, encoding="utf-8-sig")
    except FileNotFoundError:
        raise SpecError([(f, "", "file not found")]) from None
    except Exception as e:  # the readers raise many kinds; the message is what matters
        raise SpecError([(f, "", f"cannot read the profile: {e}")]) from None
    return profile_from_table(df, f)


def profile_from_table(df: pd.DataFrame, file: str) -> dict[str, np.ndarray]:
    """The columns of a profile table, checked, speeds in m/s."""
    import pandas as pd

    df = df.rename(columns=lambda c: str(c).strip())
    if set(TABLE_2) <= {str(c).lower() for c in df.columns}:
        df = df.rename(columns=lambda c: TABLE_2.get(str(c).lower(), c))
    issues = []
    unknown = [c for c in df.columns if c not in KNOWN]
    if unknown:
        issues.append((file, unknown[0], f"unknown column (known columns: {', '.join(KNOWN)})"))
    if "time_s" not in df.columns:
        issues.append((file, "time_s", "missing column"))
    if "speed_kmh" not in df.columns and "speed_mps" not in df.columns:
        issues.append((file, "speed_kmh", "missing column: give speed_kmh or speed_mps"))
    if issues:
        raise SpecError(issues)
    out = {}
    for col in NUMERIC:
        if col not in df.columns:
            continue
        values = pd.to_numeric(df[col], errors="coerce").to_numpy(dtype=float)
        bad = np.flatnonzero(~np.isfinite(values))
        if col in MAY_BE_EMPTY:
            empty = df[col].isna().to_numpy() | (df[col].astype(str).str.strip() == "").to_numpy()
            bad = bad[~empty[bad]]
        if bad.size:
            i = int(bad[0])
            issues.append((file, f"{col}[row {i + 2}]", f"{df[col].iloc[i]!r} is not a finite number"))
        out[col] = values
    for col in FLAGS:
        if col not in df.columns:
            continue
        s = df[col].astype(str).str.strip().str.lower()
        yes = s.isin(("1", "1.0", "true", "yes", "y")).to_numpy()
        no = s.isin(("0", "0.0", "false", "no", "n", "", "nan")).to_numpy()
        bad = np.flatnonzero(~(yes | no))
        if bad.size:
            i = int(bad[0])
            issues.append((file, f"{col}[row {i + 2}]", f"{df[col].iloc[i]!r} is not a flag (use 1/0)"))
        out[col] = yes
    if issues:
        raise SpecError(issues)
    if "speed_kmh" in out:
        kmh = out.pop("speed_kmh") / 3.6
        if "speed_mps" in out:
            mps = out["speed_mps"]
            off = np.flatnonzero(np.abs(kmh - mps) > SPEEDS_AGREE * (1.0 + np.abs(mps)))
            if off.size:
                i = int(off[0])
                raise SpecError(
                    [
                        (
                            file,
                            f"speed_kmh[row {i + 2}]",
                            f"{df['speed_kmh'].iloc[i]} km/h disagrees with speed_mps {df['speed_mps'].iloc[i]} m/s",
                        )
                    ]
                )
        else:
            out["speed_mps"] = kmh
    return out


def data_row(path: Path, index: int) -> int:
    """The row of the file (1-based, as a spreadsheet counts) holding sample ``index``: the header
    is the first row that is not a comment, and comment and blank lines are skipped as the reader
    skips them. Read only when a message names a sample."""
    if path.suffix.lower() != ".csv":
        return index + 2
    seen = -1  # the header
    try:
        with path.open(encoding="utf-8-sig", errors="replace") as f:
            for line_no, line in enumerate(f, start=1):
                text = line.strip()
                if not text or text.startswith("#"):
                    continue
                if seen == index:
                    return line_no
                seen += 1
    except OSError:
        pass
    return index + 2
