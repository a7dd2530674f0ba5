"""JSON Schemas of railwatt's documents, for editors (completion, checks as you type) and for the
documentation. Each comes from where the document is read, so that it cannot drift: the core's
structs (``train``, ``topology``, ``track`` in its YAML/JSON form, ``network``) and the field
lists the Python readers check (``scenario``, ``sweep``, ``network_scenario``).

A schema says which fields exist and what they hold; ``railwatt validate`` checks the rest (ranges,
the topology against the train, ...). A scenario's ``general_inputs`` and
``topology_specification`` list the options for completion but are not closed here: the core
names a misspelled one with a hint."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from . import _core
from .errors import SpecError

CORE_KINDS = tuple(_core.DOCUMENT_SCHEMA_KINDS)
KINDS = (*CORE_KINDS, "scenario", "sweep", "network_scenario")
DRAFT = "https://json-schema.org/draft/2020-12/schema"
#: where the library keeps the schemas (written by scripts/make_schemas.py, checked by a test), and
#: the library folder of each kind whose files name theirs
FOLDER = Path(__file__).parent / "library" / "schemas"
LIBRARY_FOLDERS = {
    "train": "trains",
    "topology": "topologies",
    "network": "networks",
    "scenario": "scenarios",
    "network_scenario": "network_scenarios",
}
MODELINE = "# yaml-language-server: $schema="


def file_of(kind: str) -> Path:
    """The library's file of a kind's schema."""
    return FOLDER / f"{kind}.schema.json"


def modeline(kind: str, target: Path | None = None) -> str:
    """The line that tells an editor a YAML file's schema: relative for the library's own files,
    the installed file's absolute path for one written elsewhere (``target``)."""
    where = file_of(kind).as_posix() if target is not None else f"../schemas/{kind}.schema.json"
    return f"{MODELINE}{where}\n"


def schema(kind: str) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a document kind (see ``KINDS``)."""
    if kind in CORE_KINDS:
        text = _core.document_schema(kind)
        if text is None:  # the core lists its kinds: a kind here without one is a bug
            raise RuntimeError(f"the core has no schema for '{kind}'")
        out: dict[str, Any] = json.loads(text)
        if kind == "train":
            _workbook_efficiency(out)
    elif kind == "scenario":
        out = _scenario()
    elif kind == "sweep":
        out = _sweep()
    elif kind == "network_scenario":
        out = _network_scenario()
    else:
        raise SpecError([("schema", kind, f"no schema for '{kind}' (the kinds: {', '.join(KINDS)})")])
    out.setdefault("$schema", DRAFT)
    out["title"] = f"railwatt {kind.replace('_', ' ')}"
    return out


def _workbook_efficiency(train: dict[str, Any]) -> None:
    """A train file may name an efficiency workbook, read in before the core sees the train."""
    from .io.inputs import WORKBOOK_EFFICIENCY_KEYS

    eff = train["$defs"]["EfficiencySpec"]
    eff["anyOf"].append(
        {
            "type": "object",
            "description": "an efficiency map in a workbook of the original tool, beside the train file",
            "properties": {k: {"type": "string"} for k in WORKBOOK_EFFICIENCY_KEYS},
            "required": ["file"],
            "additionalProperties": False,
        }
    )


def _closed(properties: dict[str, Any], required: tuple[str, ...] = ()) -> dict[str, Any]:
    return {"type": "object", "properties": properties, "required": list(required), "additionalProperties": False}


def _options_section(description: str) -> dict[str, Any]:
    from .options import catalogue

    props: dict[str, Any] = {o.name: {"description": o.help} for o in catalogue().values()}
    return {"type": "object", "description": description, "properties": props}


def _scenario() -> dict[str, Any]:
    from .scenario import OUTPUT_FIELDS, SECTIONS

    text = {"type": "string"}
    made = {
        "general_inputs": lambda: _options_section(
            "train, topology, track or profile (library names or files), trajectory_mode, plan_options, "
            "the adhesion (traction_mass_t, traction_mu, braking_mu) and any simulation option"
        ),
        "topology_specification": lambda: _options_section(
            "simulation options of the chain (storage, load distribution)"
        ),
        "output_specification": lambda: _closed({k: {} for k in OUTPUT_FIELDS}),
    }
    # every section the reader knows, each made here (a new one fails here, not in a user's editor)
    return _closed({"name": text, "description": text, **{sec: made[sec]() for sec in SECTIONS}})


def _sweep() -> dict[str, Any]:
    from .sweep import AXIS_FIELDS, FIELDS, KINDS

    axis = _closed({k: {} for k in AXIS_FIELDS}, ("path",))
    axis["properties"]["path"] = {"type": "string"}
    props: dict[str, Any] = {k: {} for k in FIELDS}
    props.update(
        {
            "kind": {"enum": list(KINDS)},
            "axes": {"type": "array", "items": axis, "minItems": 1},
            "combine": {"enum": ["grid", "zip"]},
            "indicators": {"type": "array", "items": {"type": "string"}},
            "chunk": {"type": "integer", "minimum": 1},
        }
    )
    return _closed(props, ("axes",))


def _network_scenario() -> dict[str, Any]:
    from .network import SCENARIO_FIELDS, SERVICE_FIELDS, TRAIN_FIELDS

    time = {"type": ["number", "string"], "description": "seconds, or H:MM:SS"}
    service = _closed({k: {} for k in SERVICE_FIELDS})
    service["properties"].update(
        {
            "direction": {"enum": ["forward", "backward"]},
            "first_departure": time,
            "headway": {"type": ["number", "string"], "description": "seconds, or M:SS"},
            "count": {"type": "integer", "minimum": 1},
            "set": {"type": "object"},
        }
    )
    train = _closed({k: {} for k in TRAIN_FIELDS})
    train["properties"].update(
        {"direction": {"enum": ["forward", "backward"]}, "departure": time, "set": {"type": "object"}}
    )
    net = schema("network")
    defs = net.pop("$defs", {})
    for k in ("$schema", "title"):
        net.pop(k, None)
    props: dict[str, Any] = {k: {} for k in SCENARIO_FIELDS}
    props.update(
        {
            "network": {"anyOf": [{"type": "string"}, {"$ref": "#/$defs/NetworkSpec"}]},
            "services": {"type": "array", "items": service},
            "trains": {"type": "array", "items": train},
            "time_step_s": {"type": "number", "exclusiveMinimum": 0},
        }
    )
    out = _closed(props, ("network", "track"))
    out["$defs"] = {**defs, "NetworkSpec": net}
    return out
