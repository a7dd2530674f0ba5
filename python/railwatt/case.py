"""The front door of every run: a case (the documents read from what the user named, and the
changes made to them) handed to the core, which resolves it (the topology rule, the overrides,
every check) and runs it. The API, the command line, scenarios, sweeps and ``validate`` all build
their runs here."""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from . import _core, library
from .errors import SimulationError, SpecError
from .io.documents import to_json
from .io.inputs import Loaded, load_profile, load_topology, load_track, load_train, profile_columns, train_topology
from .io.profile import data_row
from .options import Override
from .results import Inputs, PlanResult, RunResult, SimulationResult, plan_result, table

#: the fields of a scenario's general inputs that name a document rather than set a field
REFERENCES = ("train", "topology", "track", "profile")


def is_reference(path: str) -> bool:
    """Whether an override path names a document (``general_inputs.train``) rather than a field."""
    head, _, name = path.partition(".")
    return head == "general_inputs" and name in REFERENCES


@dataclass
class Case:
    """A run's inputs: its documents as read, and the overrides the core applies to them in order
    (``(path, value, origin)``: ``train.vehicle.mass_t``, ``general_inputs.season``,
    ``plan_options.mode``...)."""

    train: Loaded
    topology: Loaded | None = None
    train_topology: Loaded | None = None
    track: Loaded | None = None
    profile: Loaded | None = None
    overrides: list[Override] = field(default_factory=list)

    def spec(self) -> dict[str, Any]:
        """The case as the core takes it (the profile goes apart, as columns)."""
        return {
            "train": self.train.doc,
            "topology": self.topology.doc if self.topology else None,
            "train_topology": self.train_topology.doc if self.train_topology else None,
            "track": self.track.doc if self.track else None,
            "overrides": [{"path": p, "value": v, "origin": o} for p, v, o in self.overrides],
            "sources": self.sources(),
        }

    def sources(self) -> dict[str, str]:
        docs = {
            "train": self.train,
            "topology": self.topology,
            "train_topology": self.train_topology,
            "track": self.track,
            "profile": self.profile,
        }
        return {k: d.source for k, d in docs.items() if d is not None}

    def spec_json(self) -> str:
        """:meth:`spec` as JSON text; a value that JSON cannot hold (NaN, a set, an object) is an
        error naming the override that gave it."""
        for path, value, origin in self.overrides:
            try:
                to_json(value)
            except (TypeError, ValueError) as e:
                raise SpecError([(origin, path, f"{value!r} is not a value a document can hold ({e})")]) from None
        return to_json(self.spec())

    def profile_bytes(self) -> dict[str, bytes] | None:
        return profile_columns(self.profile.doc, self.profile.source) if self.profile else None


def parse_sets(items: Sequence[str | Override | tuple[str, Any]], origin: str = "--set") -> list[Override]:
    """``PATH=VALUE`` assignments (values read as YAML scalars), or (path, value) pairs, as overrides."""
    out: list[Override] = []
    issues = []
    for item in items:
        if not isinstance(item, str):
            path, value, *rest = item
            out.append((str(path), value, rest[0] if rest else origin))
            continue
        if "=" not in item:
            issues.append((origin, item, "expected FIELD.PATH=VALUE"))
            continue
        path, raw = item.split("=", 1)
        try:
            value = yaml.safe_load(raw) if raw.strip() else ""
            json.dumps(value, allow_nan=False)
        except (yaml.YAMLError, TypeError, ValueError) as e:
            issues.append((origin, path.strip(), f"{raw!r} is not a value: {str(e).splitlines()[0]}"))
            continue
        out.append((path.strip(), value, origin))
    if issues:
        raise SpecError(issues)
    return out


def build(
    train: Any = None, topology: Any = None, track: Any = None, profile: Any = None, overrides: Sequence[Override] = ()
) -> Case:
    """Reads the documents a case names and keeps its overrides (see :func:`references`)."""
    refs, kept = references({"train": train, "topology": topology, "track": track, "profile": profile}, overrides)
    return read(refs, own_topology(kept), kept)


def references(refs: Mapping[str, Any], overrides: Sequence[Override]) -> tuple[dict[str, Any], list[Override]]:
    """The documents a case names, and the overrides that are not references: an override of a
    document reference (``general_inputs.train``, ``.topology``, ``.track``, ``.profile``) names
    that document instead (a track replacing a profile, and a profile a track)."""
    out = dict(refs)
    kept: list[Override] = []
    for path, value, origin in overrides:
        if not is_reference(path):
            kept.append((path, value, origin))
            continue
        name = path.partition(".")[2]
        out[name] = value
        other = {"track": "profile", "profile": "track"}.get(name)
        if other and value is not None:
            out[other] = None
    return out, kept


def own_topology(overrides: Sequence[Override]) -> Any:
    """The train's own topology as an override names it (``train.topology``), if one does."""
    return next((v for p, v, _ in reversed(overrides) if p == "train.topology"), None)


def read(refs: Mapping[str, Any], own: Any = None, overrides: Sequence[Override] = ()) -> Case:
    """The case of these documents: each read, the train's own topology too (``own``, else the one
    the train names); every problem of every document in one error."""
    issues = []

    def load(fn: Any, value: Any) -> Any:
        if value is None:
            return None
        try:
            return fn(value)
        except SpecError as e:
            issues.extend(e.issues)
            return None

    train_doc = load(load_train, refs.get("train") or library.DEFAULT_TRAIN)
    own_doc = load(load_topology, own) if own is not None else load(train_topology, train_doc)
    case_topology = load(load_topology, refs.get("topology"))
    case_track = load(load_track, refs.get("track"))
    case_profile = load(load_profile, refs.get("profile"))
    if issues or train_doc is None:
        raise SpecError(issues)
    return Case(train_doc, case_topology, own_doc, case_track, case_profile, list(overrides))


def run(case: Case, timeseries: bool = True) -> RunResult:
    """Plans the case's track and simulates the plan, or simulates its profile as given.
    ``timeseries=False`` keeps the summary only (an empty ``timeseries``): what a long profile
    needs when only its totals are wanted."""
    try:
        steps, plan_summary, names, data, summary, used = _core.run_case(
            case.spec_json(), case.profile_bytes(), record=timeseries
        )
    except (_core.SpecError, _core.SimulationError) as e:
        raise _error(case, e) from None
    sim = SimulationResult(table(names, data), json.loads(summary), _inputs(case, json.loads(used)))
    plan = plan_result(steps, plan_summary) if steps is not None and plan_summary is not None else None
    return RunResult(plan, sim)


def plan(case: Case, sample_s: float | None = None) -> PlanResult:
    """Plans the case's track (through the chain for the pantograph objective)."""
    try:
        steps, samples, summary, warnings = _core.plan_case(case.spec_json(), sample_s)
    except (_core.SpecError, _core.SimulationError) as e:
        raise _error(case, e) from None
    return plan_result(steps, summary, samples, warnings)


def validate(case: Case) -> list[tuple[str, str, str]]:
    """Every problem of the case, as (file, field path, message), without running it."""
    issues = _core.validate_case(case.spec_json(), case.profile_bytes())
    return [_located(case, d, p, m) for d, p, m in issues]


_INDEX = re.compile(r"^(\w+)\[(\d+)\]$")


def _located(case: Case, doc: str, path: str, message: str) -> tuple[str, str, str]:
    """A core issue with the profile's sample index as the row (line) of its file."""
    if doc == "profile" and case.profile is not None:
        doc = case.profile.source
        m = _INDEX.match(path)
        if m and doc.endswith((".csv", ".xlsx")):
            path = f"{path} (row {data_row(Path(doc), int(m.group(2)))})"
    return doc, path, message


def _error(case: Case, e: Exception) -> Exception:
    if isinstance(e, _core.SpecError):
        return SpecError([_located(case, *i) for i in e.args[1]])
    return SimulationError(str(e))


def _inputs(case: Case, used: dict[str, Any]) -> Inputs:
    """The inputs as the core used them (every override applied), and where each came from."""
    sources = case.sources()
    if case.track is not None:
        profile: dict[str, Any] = {"planned_from": case.track.source, "track": case.track.doc}
        sources["profile"] = f"the plan of {case.track.source}"
    else:
        profile = dict(case.profile.doc) if case.profile is not None else {}
    chosen = case.topology or case.train_topology
    if chosen is not None:
        sources["topology"] = chosen.source
    options = {"options": used["options"], "plan_options": used["plan_options"]}
    return Inputs(used["train"], used["topology"] or {}, profile, options, sources)
