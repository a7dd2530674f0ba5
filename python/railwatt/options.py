"""The options of a run, the simulation's and the planner's, as the core defines them: their names,
types, choices, defaults and help come from the core's JSON schemas, so that the API, the command
line, scenarios and sweeps offer the same options under the same names, and a new option in the
core appears everywhere at once."""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from . import _core
from .errors import SpecError, did_you_mean

#: a changed field as the core takes it: (path, value, where it was given)
Override = tuple[str, Any, str]


@dataclass(frozen=True)
class Option:
    """One option: ``name`` as the API and the command line call it, ``path`` in the case
    (``options.season``, ``options.storage_control.charge_target_soc``, ``plan_options.mode``)."""

    name: str
    path: str
    kind: str  # "flag", "number", "choice" or "choice-or-number"
    choices: tuple[str, ...]
    default: Any
    help: str


def catalogue() -> dict[str, Option]:
    """Every option by name: the fields of the simulation and planner options, and the fields of
    their nested mappings (``storage_control``) by their own names."""
    return _schemas()[0]


def groups() -> dict[str, str]:
    """The nested mappings of options by name, with their paths (``storage_control`` ->
    ``options.storage_control``): given whole, such a mapping replaces the defaults of its fields."""
    return _schemas()[1]


@functools.lru_cache(maxsize=1)
def _schemas() -> tuple[dict[str, Option], dict[str, str]]:
    out: dict[str, Option] = {}
    nested: dict[str, str] = {}
    for part, schema in json.loads(_core.option_schemas()).items():
        _collect(out, nested, part, schema, schema.get("$defs", {}))
    return out, nested


def _collect(
    out: dict[str, Option], nested: dict[str, str], prefix: str, schema: dict[str, Any], defs: dict[str, Any]
) -> None:
    for name, prop in schema.get("properties", {}).items():
        ref = _deref(prop, defs)
        path = f"{prefix}.{name}"
        if ref.get("type") == "object":
            nested[name] = path
            _collect(out, nested, path, ref, defs)
            continue
        help_text = " ".join((prop.get("description") or ref.get("description") or "").split())
        kind, choices = _kind(ref)
        if name in out:
            raise RuntimeError(f"option {name} is defined twice ({out[name].path}, {path})")
        out[name] = Option(name, path, kind, choices, prop.get("default"), help_text)


def _deref(prop: dict[str, Any], defs: dict[str, Any]) -> dict[str, Any]:
    ref = prop.get("$ref")
    return defs[ref.rsplit("/", 1)[1]] if ref else prop


def _kind(schema: dict[str, Any]) -> tuple[str, tuple[str, ...]]:
    variants = schema.get("oneOf") or schema.get("anyOf") or [schema]
    choices: list[str] = []
    number = boolean = False
    for v in variants:
        types = v.get("type")
        types = types if isinstance(types, list) else [types]
        choices += v.get("enum", []) + ([v["const"]] if "const" in v else [])
        number |= "number" in types
        boolean |= "boolean" in types
    if boolean:
        return "flag", ()
    if choices and number:
        return "choice-or-number", tuple(choices)
    if choices:
        return "choice", tuple(choices)
    return "number", ()


def find(name: str, where: str = "options") -> Option:
    """The option of that name; an unknown name is an error naming the closest one."""
    cat = catalogue()
    if name in cat:
        return cat[name]
    raise SpecError([(where, name, f"unknown option{did_you_mean(name, sorted(cat))}")])


def parse_value(option: Option, text: str, where: str) -> Any:
    """A value given as text (the command line) as the option takes it."""
    if option.kind == "flag":
        low = text.strip().lower()
        if low in ("true", "yes", "1", "on"):
            return True
        if low in ("false", "no", "0", "off"):
            return False
        raise SpecError([(where, "", f"{text!r} is not true or false")])
    if option.kind == "choice":
        return text
    if option.kind == "choice-or-number" and text in option.choices:
        return text
    try:
        value = float(text)
    except ValueError:
        choices = f" or one of {', '.join(option.choices)}" if option.choices else ""
        raise SpecError([(where, "", f"{text!r} is not a number{choices}")]) from None
    if not math.isfinite(value):
        raise SpecError([(where, "", f"{text!r} is not a finite number")])
    return value


def overrides(options: Mapping[str, Any], origin: str = "options") -> list[Override]:
    """Options given by name (``season="winter"``, ``charge_target_soc=0.8``) as the overrides of
    the case fields they set; a value of None leaves the option at its default."""
    out: list[Override] = []
    issues = []
    for name, value in options.items():
        if value is None:
            continue
        if name in groups():  # a whole nested mapping (storage_control={...})
            out.append((groups()[name], dict(value) if isinstance(value, Mapping) else value, origin))
            continue
        try:
            out.append((find(name, origin).path, value, origin))
        except SpecError as e:
            issues += e.issues
    if issues:
        raise SpecError(issues)
    return out
