"""``railwatt validate``: what a file is, and every problem in it, each with its location."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from . import _core, library
from . import case as _case
from .errors import SpecError
from .io.documents import check_readable, read_document, to_json
from .io.inputs import load_train
from .scenario import load_scenario

Issue = tuple[str, str, str]


def _kind_of(path: Path, doc: dict[str, Any]) -> str:
    if path.suffix.lower() in (".csv", ".xlsx", ".xls"):
        import pandas as pd

        check_readable(path)
        try:
            head = (
                pd.read_csv(path, nrows=0, comment="#", skipinitialspace=True)
                if path.suffix.lower() == ".csv"
                else pd.read_excel(path, nrows=0)
            )
        except Exception:  # any reader failure: not a table we know
            head = None
        if head is not None and "time_s" in head.columns:
            return "profile"
        if head is not None and "distance_km" in head.columns:
            return "track"
        return "scenario"
    for key, kind in (
        ("vehicle", "train"),
        ("blocks", "topology"),
        ("rows", "track"),
        ("general_inputs", "scenario"),
        ("time_s", "profile"),
    ):
        if key in doc:
            return kind
    return "unknown"


def _issues(kind: str, doc: Any, src: str, train_json: str | None = None) -> list[Issue]:
    return [(src, p, m) for _, p, m in _core.validate(kind, to_json(doc), train_json)]


def _topology_train(doc: dict[str, Any]) -> str:
    """A library train made for this topology (its block data), else the default train."""
    for name, path in library.items("trains").items():
        if read_document(path).get("topology") == doc.get("name"):
            return name
    return library.DEFAULT_TRAIN


def validate_path(path: str | Path) -> tuple[list[Issue], str]:
    """Every problem found in a file, as (file, field path, message), and what kind of file it is."""
    p = Path(path)
    src = str(p)
    try:
        doc = read_document(p) if p.suffix.lower() in (".yaml", ".yml", ".json") else {}
        kind = _kind_of(p, doc)
        # a train, a track or a profile is checked as a run of it checks it: through the case, with
        # the library's defaults for the rest (a train with its own topology)
        if kind == "train":
            return _case.validate(_case.build(train=p, profile=library.DEFAULT_PROFILE)), kind
        if kind == "topology":
            name = _topology_train(doc)
            train = to_json(load_train(name).doc)
            return _issues("topology", doc, src, train), f"{kind} (block data checked with the train {name})"
        if kind == "track":
            return _case.validate(_case.build(track=p)), kind
        if kind == "profile":
            return _case.validate(_case.build(profile=p)), kind
        if kind == "scenario":
            return _case.validate(load_scenario(p).case()), kind
        return [
            (
                src,
                "",
                "not a train, topology, track, profile or scenario "
                "(no vehicle, blocks, rows, general_inputs or time_s)",
            )
        ], kind
    except SpecError as e:
        return e.issues, "file"
