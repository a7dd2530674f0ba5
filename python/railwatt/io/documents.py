"""YAML and JSON documents into plain dicts, with errors that name the file and the field."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import yaml

from ..errors import SpecError

# the C loader when PyYAML has it: ten times faster on the maps of a train file
_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_document(path: str | Path) -> dict[str, Any]:
    """Reads a YAML or JSON mapping; refuses non-finite numbers (NaN, inf) with their field path."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise SpecError([(str(path), "", f"cannot read the file: {e.strerror or e}")]) from None
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            data = yaml.load(text, Loader=_LOADER)
    except (yaml.YAMLError, json.JSONDecodeError) as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise SpecError(
            [(str(path), where, f"not valid {'JSON' if path.suffix == '.json' else 'YAML'}: {problem}")]
        ) from None
    if not isinstance(data, dict):
        raise SpecError([(str(path), "", f"expected a mapping of fields at the top, found {type(data).__name__}")])
    check_finite(data, str(path))
    return data


def check_finite(data: Any, file: str, path: str = "") -> None:
    """Raises a SpecError listing every NaN or infinite number in a nested document."""
    bad: list[tuple[str, str, str]] = []

    def walk(x: Any, p: str) -> None:
        if isinstance(x, float) and not math.isfinite(x):
            bad.append((file, p, f"{x} is not a finite number"))
        elif isinstance(x, dict):
            for k, v in x.items():
                walk(v, f"{p}.{k}" if p else str(k))
        elif isinstance(x, (list, tuple)):
            for i, v in enumerate(x):
                walk(v, f"{p}[{i}]")

    walk(data, path)
    if bad:
        raise SpecError(bad)


def to_json(data: Any) -> str:
    """JSON text as the core takes it (no NaN or infinity)."""
    return json.dumps(data, allow_nan=False)
