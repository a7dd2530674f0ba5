"""Scenarios: what to run, in the layout of the manual's input workbook (General_Inputs,
Topology_Specification, Output_Specification). A scenario names its documents (train, topology,
track or profile) and sets options; each option it sets is an override of the case, given with the
scenario's file as its origin, so that the core checks it and names it there."""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import case as _case
from . import library
from .errors import SpecError
from .io.documents import read_document
from .io.workbooks import read_scenario_workbook
from .options import Override
from .results import RunResult

SECTIONS = ("general_inputs", "topology_specification", "output_specification")
OUTPUT_FIELDS = ("standard_output", "formats", "xlsx_time_step_s")


@dataclass
class Scenario:
    """A scenario as read: ``references`` names its documents (None: not named; the train's own
    topology then, the library's default train and track), ``overrides`` the options it sets,
    ``output`` its Output_Specification, ``document`` the file's content."""

    name: str
    source: str
    references: dict[str, Any]
    overrides: list[Override] = field(default_factory=list)
    output: dict[str, Any] = field(default_factory=dict)
    document: dict[str, Any] = field(default_factory=dict)

    def case(
        self,
        train: Any = None,
        topology: Any = None,
        track: Any = None,
        profile: Any = None,
        overrides: Sequence[Override] = (),
    ) -> _case.Case:
        """The scenario's case, with the documents and changes a command gives on top of it (a
        track given replaces the scenario's profile, and a profile its track)."""
        refs = dict(self.references)
        for k, v in (("train", train), ("topology", topology), ("track", track), ("profile", profile)):
            if v is not None:
                refs[k] = v
        if track is not None:
            refs["profile"] = None
        elif profile is not None:
            refs["track"] = None
        if refs.get("track") is None and refs.get("profile") is None:
            refs["track"] = library.DEFAULT_TRACK
        return _case.build(overrides=[*self.overrides, *overrides], **refs)


def load_scenario(path: str | Path | Mapping[str, Any] | None = None) -> Scenario:
    """A scenario from a library name, a YAML/JSON/XLSX file or a dict (default: the embedded one)."""
    if isinstance(path, Mapping):
        doc, src = copy.deepcopy(dict(path)), "<scenario dict>"
    else:
        p = library.resolve("scenarios", path if path is not None else "default")
        doc = read_scenario_workbook(p) if p.suffix.lower() in (".xlsx", ".xlsm") else read_document(p)
        src = str(p)
    issues = []
    for k in doc:
        if k not in SECTIONS and k not in ("name", "description"):
            issues.append((src, k, f"unknown section (the sections are: {', '.join(SECTIONS)})"))
    sections: dict[str, dict[str, Any]] = {}
    for sec in SECTIONS:
        given = doc.get(sec) or {}
        if not isinstance(given, dict):
            issues.append((src, sec, "expected a mapping of fields"))
            given = {}
        sections[sec] = given
    g = sections["general_inputs"]
    refs = {k: g.get(k) for k in _case.REFERENCES}
    if refs["track"] is not None and refs["profile"] is not None:
        issues.append(
            (src, "general_inputs.profile", "give a track (to plan) or a profile (to simulate as given), not both")
        )
    overrides: list[Override] = []
    for key, value in g.items():
        if key in _case.REFERENCES:
            continue
        if key == "plan_options" and isinstance(value, dict):
            overrides += [(f"general_inputs.plan_options.{k}", v, src) for k, v in value.items()]
        elif value is not None:
            overrides.append((f"general_inputs.{key}", value, src))
    overrides += [
        (f"topology_specification.{k}", v, src) for k, v in sections["topology_specification"].items() if v is not None
    ]
    out = sections["output_specification"]
    for k in out:
        if k not in OUTPUT_FIELDS:
            issues.append((src, f"output_specification.{k}", f"unknown field (known: {', '.join(OUTPUT_FIELDS)})"))
    if issues:
        raise SpecError(issues)
    name = str(doc.get("name") or Path(src).stem)
    return Scenario(name, src, refs, overrides, {k: out.get(k) for k in OUTPUT_FIELDS}, doc)


def run_scenario(scenario: Scenario, **command: Any) -> RunResult:
    """Plans (unless the scenario gives a profile) and simulates; ``command``: the documents and
    overrides of :meth:`Scenario.case`."""
    return _case.run(scenario.case(**command))
