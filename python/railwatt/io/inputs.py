"""The documents of a run, from what users give: a library name, a file, or the document itself.
Each is returned with its source (the file, or what it was given as), for messages."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import library
from ..errors import SpecError
from .documents import check_finite, read_document
from .profile import profile_from_table, read_profile
from .track import read_track
from .workbooks import read_efficiency

#: the columns of a profile as the core takes them
PROFILE_COLUMNS = (
    "time_s",
    "speed_mps",
    "position_m",
    "gradient_permille",
    "curve_radius_m",
    "tunnel",
    "neutral_section",
    "electrified",
    "receptivity_kw",
)


@dataclass(frozen=True)
class Loaded:
    """A document and where it came from (a file path, or ``<train dict>`` and the like)."""

    doc: dict[str, Any]
    source: str


#: the fields of an efficiency given as a workbook (``efficiency: {file: map.xlsx, ...}``)
WORKBOOK_EFFICIENCY_KEYS = ("file", "sheet", "unit")


def load_train(train: str | Path | Mapping[str, Any] | None = None) -> Loaded:
    """A train from a library name, a path or a dict (default: the embedded regional EMU). An
    ``efficiency: {file: map.xlsx, sheet: efficiencymap}`` is replaced by the map (or the 1-D curve,
    as the sheet's layout says) in that workbook (a path relative to the train file)."""
    loaded = load_document("trains", train, library.DEFAULT_TRAIN, "train")
    base = Path(loaded.source).parent if not loaded.source.startswith("<") else Path.cwd()
    components = loaded.doc.get("components")
    for name, comp in components.items() if isinstance(components, dict) else ():
        eff = comp.get("efficiency") if isinstance(comp, dict) else None
        if isinstance(eff, dict) and "file" in eff:
            unknown = [k for k in eff if k not in WORKBOOK_EFFICIENCY_KEYS]
            if unknown or not isinstance(eff["file"], str):
                what = (
                    f"unknown key '{unknown[0]}' (known: {', '.join(WORKBOOK_EFFICIENCY_KEYS)})"
                    if unknown
                    else "file: expected a file name"
                )
                raise SpecError([(loaded.source, f"components.{name}.efficiency", what)])
            unit = eff.get("unit")
            comp["efficiency"] = read_efficiency(
                base / eff["file"], str(eff.get("sheet", "efficiencymap")), None if unit is None else str(unit)
            )
    return loaded


def load_topology(topology: str | Path | Mapping[str, Any]) -> Loaded:
    """A topology from ``T01``/``T02``/``T03``, a path or a dict."""
    return load_document("topologies", topology, None, "topology")


def beside(ref: Any, source: str | Path | None) -> Any:
    """A file named in a document is found beside it: ``ref`` as a path in the folder of the file
    ``source`` where that file exists, else ``ref`` as given (a library name, a path from the
    working directory, a mapping). A ``source`` that is no file (``<... dict>``, None) has no folder."""
    if isinstance(ref, (str, Path)) and source is not None and not str(source).startswith("<"):
        path = Path(source).parent / ref
        if path.is_file():
            return path
    return ref


def train_topology(train: Loaded) -> Loaded | None:
    """The topology a train names (``topology: T02`` or a file beside the train), if it names one."""
    name = train.doc.get("topology")
    if not isinstance(name, str) or not name:
        return None
    return load_topology(beside(name, train.source))


def load_track(track: str | Path | Mapping[str, Any] | None = None) -> Loaded:
    """A track from a library name, a CSV/XLSX/YAML path or a dict (default: Regional 140)."""
    if isinstance(track, Mapping):
        return _given(track, "track")
    path = library.resolve("tracks", track if track is not None else library.DEFAULT_TRACK)
    return Loaded(read_track(path), str(path))


def load_profile(profile: Any = None) -> Loaded:
    """A profile from a library name, a CSV/XLSX path, a DataFrame or a dict of columns (speeds
    ``speed_mps`` or ``speed_kmh``): the columns as numpy arrays, speeds in m/s."""
    if isinstance(profile, Mapping):
        prof = dict(profile)
        if "speed_kmh" in prof and "speed_mps" not in prof:
            try:
                prof["speed_mps"] = np.asarray(prof.pop("speed_kmh"), dtype=float) / 3.6
            except (TypeError, ValueError):
                raise SpecError([("<profile dict>", "speed_kmh", "expected a list of numbers")]) from None
        return Loaded(prof, "<profile dict>")
    if hasattr(profile, "columns") and hasattr(profile, "iloc"):
        return Loaded(profile_from_table(profile, "<profile DataFrame>"), "<profile DataFrame>")
    path = library.resolve("profiles", profile if profile is not None else library.DEFAULT_PROFILE)
    return Loaded(read_profile(path), str(path))


def profile_columns(profile: Mapping[str, Any], source: str = "profile") -> dict[str, bytes]:
    """The profile as float64 bytes per column, as the core takes it."""
    unknown = [k for k in profile if k not in PROFILE_COLUMNS]
    if unknown:
        raise SpecError([(source, unknown[0], f"unknown profile column (known: {', '.join(PROFILE_COLUMNS)})")])
    out = {}
    for k, v in profile.items():
        try:
            arr = np.asarray(v, dtype="<f8")
        except (TypeError, ValueError):
            raise SpecError([(source, k, "expected a list of numbers")]) from None
        if arr.ndim != 1:
            raise SpecError([(source, k, "expected a list of numbers")])
        out[k] = arr.tobytes()
    return out


def load_document(kind: str, value: Any, default: str | None, what: str) -> Loaded:
    """A document of a library kind from a name, a path or a dict (`default` when `value` is None)."""
    if isinstance(value, Mapping):
        return _given(value, what)
    name = value if value is not None else default
    if name is None:
        raise SpecError([(what, "", f"no {what} given")])
    path = library.resolve(kind, name)
    return Loaded(read_document(path), str(path))


def _given(value: Mapping[str, Any], what: str) -> Loaded:
    src = f"<{what} dict>"
    check_finite(value, src)
    return Loaded(copy.deepcopy(dict(value)), src)
