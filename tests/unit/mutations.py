"""Mutations of documents for the bad-input tests: every field path of a document, and a copy with
one field removed, renamed or set to another value. Written apart from the core's path setter, so
that the tests do not share its bookkeeping."""

from __future__ import annotations

import copy
from typing import Any

HOW = ("remove", "rename", "set")


def paths(doc: Any, prefix: str = "", items: int = 3) -> list[str]:
    """Every field path of a document (`vehicle.mass_t`, `rows[2].height_m`), the first `items`
    elements of each list."""
    out: list[str] = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            p = f"{prefix}.{k}" if prefix else str(k)
            out += [p, *paths(v, p, items)]
    elif isinstance(doc, list):
        for i, v in enumerate(doc[:items]):
            p = f"{prefix}[{i}]"
            out += [p, *paths(v, p, items)]
    return out


def mutated(doc: dict[str, Any], path: str, how: str, value: Any = None) -> dict[str, Any]:
    """A copy of `doc` with the field at `path` removed, renamed (a typo) or set to `value`; a list
    element is set whatever `how` says."""
    d = copy.deepcopy(doc)
    keys: list[Any] = [
        int(k[1:]) if k.startswith("[") else k for k in path.replace("[", ".[").replace("]", "").split(".")
    ]
    node = d
    for k in keys[:-1]:
        node = node[k]
    last = keys[-1]
    if how == "remove" and isinstance(node, dict):
        del node[last]
    elif how == "rename" and isinstance(node, dict):
        node[f"{last}_x"] = node.pop(last)
    else:
        node[last] = value
    return d
