"""MkDocs hooks: the reference pages are generated at build time from what the code itself says,
so that they cannot drift: the input files from the documents' JSON schemas, the options from the
option catalogue, the summary keys from the core's output schemas."""

from __future__ import annotations

import json
from typing import Any

from mkdocs.structure.files import File, Files

from railwatt import _core, options, schemas

#: generated page -> (title, the function that writes its body)
PAGES: dict[str, Any] = {}


def _page(path: str) -> Any:
    def register(fn: Any) -> Any:
        PAGES[path] = fn
        return fn

    return register


def _cell(text: Any) -> str:
    return " ".join(str(text or "").split()).replace("|", "\\|")


def _type(prop: dict[str, Any], defs: dict[str, Any]) -> str:
    """A short type of a schema property: its type(s), enum, or the definition it names."""
    if "$ref" in prop:
        return f"[{prop['$ref'].split('/')[-1]}](#{prop['$ref'].split('/')[-1].lower()})"
    if "enum" in prop:
        return " \\| ".join(f"`{v}`" for v in prop["enum"])
    if "const" in prop:
        return f"`{prop['const']}`"
    for key in ("anyOf", "oneOf", "allOf"):
        if key in prop:
            return " or ".join(_type(p, defs) for p in prop[key])
    t = prop.get("type")
    if isinstance(t, list):
        return " or ".join(t)
    if t == "array" and "items" in prop:
        return f"list of {_type(prop['items'], defs)}"
    return str(t or "any")


def _object(name: str, schema: dict[str, Any], defs: dict[str, Any], level: int) -> list[str]:
    out = [f"{'#' * level} {name}", ""]
    if schema.get("description"):
        out += [_cell(schema["description"]), ""]
    variants = schema.get("oneOf") or schema.get("anyOf")
    props = schema.get("properties") or {}
    if props:
        required = set(schema.get("required") or [])
        out += ["| field | type | required | meaning |", "| --- | --- | --- | --- |"]
        for key, prop in props.items():
            default = f" (default `{json.dumps(prop['default'])}`)" if "default" in prop else ""
            out.append(
                f"| `{key}` | {_type(prop, defs)} | {'yes' if key in required else ''} | "
                f"{_cell(prop.get('description'))}{default} |"
            )
        closed = schema.get("additionalProperties") is False
        out += ["", "No other field." if closed else "Other fields are checked by `railwatt validate`.", ""]
    elif variants:
        out += ["One of:", ""]
        for v in variants:
            what = _type(v, defs)
            inner = v.get("properties") or {}
            if inner:
                tag = next((f"`{k}: {p['const']}`" for k, p in inner.items() if "const" in p), "")
                fields = ", ".join(f"`{k}`" for k in inner if "const" not in inner[k])
                what = f"{tag} with {fields}" if tag else fields
            out.append(f"- {what}{': ' + _cell(v.get('description')) if v.get('description') else ''}")
        out.append("")
    elif "enum" in schema or "type" in schema:
        out += [f"Type: {_type(schema, defs)}", ""]
    return out


def _document(kind: str, seen: set[str]) -> list[str]:
    """A kind's page section, with its definitions not shown above already (``seen``)."""
    s = schemas.schema(kind)
    defs = s.get("$defs", {})
    out = _object(kind.replace("_", " ").capitalize(), s, defs, 2)
    for name, d in defs.items():
        if name not in seen:
            seen.add(name)
            out += _object(name, d, defs, 3)
    return out


@_page("reference/inputs.md")
def inputs() -> str:
    lines = [
        "# Input files",
        "",
        "Generated from the JSON schemas (`railwatt schema KIND`, the same files as in",
        "`python/railwatt/library/schemas/`). A schema says which fields exist and what they hold;",
        "`railwatt validate FILE` checks the rest (ranges, the topology against the train).",
        "",
    ]
    seen: set[str] = set()
    for kind in schemas.KINDS:
        lines += _document(kind, seen)
    return "\n".join(lines)


@_page("reference/options.md")
def options_page() -> str:
    lines = [
        "# Options",
        "",
        "Generated from the option catalogue (the core's option schemas). Each option has one name: a",
        "flag of the commands (`--name-with-dashes`), a keyword of the Python functions, a field of a",
        "scenario's `general_inputs`, a sweep axis `options.NAME` or `plan_options.NAME`.",
        "",
        "| option | path | kind | choices | default | meaning |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for o in options.catalogue().values():
        choices = ", ".join(f"`{c}`" for c in o.choices)
        lines.append(
            f"| `{o.name}` | `{o.path}` | {o.kind} | {choices} | `{json.dumps(o.default)}` | {_cell(o.help)} |"
        )
    return "\n".join(lines) + "\n"


@_page("reference/signals.md")
def signals_page() -> str:
    lines = [
        "# Time-series signals",
        "",
        "Generated from the core's data dictionary (a debug build checks every column a run makes",
        "against it). Units are in the names. In a name, `{block}`, `{dc_link}`, `{load}` and `{storage}`",
        "stand for the ids of the chain's blocks, DC link, loads and storage units (as the topology",
        "names them), `{group}` for a traction group's number. Power is positive toward the wheel and",
        "drawn at the pantograph, negative in regeneration.",
        "",
        "| signal | meaning |",
        "| --- | --- |",
    ]
    lines += [f"| `{name}` | {_cell(meaning)} |" for name, meaning in _core.signal_dictionary()]
    return "\n".join(lines) + "\n"


@_page("reference/summary.md")
def summary_page() -> str:
    lines = [
        "# Summary keys",
        "",
        "Generated from the core's output schemas. Units are in the names (`_kwh`, `_kw`, `_s`, `_v`);",
        "power is positive toward the wheel in a train's chain and drawn from the supply at the",
        "pantograph (fed back: negative).",
        "",
    ]
    for kind, title in (("summary", "A run's summary"), ("network_summary", "A network run's summary")):
        s = json.loads(_core.output_schema(kind) or "{}")
        defs = s.get("$defs", {})
        lines += _object(title, s, defs, 2)
        for name, d in defs.items():
            lines += _object(name, d, defs, 3)
    return "\n".join(lines)


def on_files(files: Files, config: Any) -> Files:
    for path, make in PAGES.items():
        files.append(File.generated(config, path, content=make()))
    return files
