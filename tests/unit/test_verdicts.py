"""validate refuses exactly what a run refuses: random mutations of every library train and track
(a key removed, renamed or retyped, a number made negative, huge or not a number), each validated
and run through the same front door; both agree, and a refusal is a SpecError naming a field,
never another exception."""

from __future__ import annotations

import copy
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from railwatt import SpecError, case, library
from railwatt.io.inputs import load_track, load_train

TRAINS = {n: load_train(n).doc for n in library.names("trains")}
TRACKS = {n: load_track(n).doc for n in ("tram_line", "yizhuang_metro")}
BAD = st.one_of(
    st.sampled_from([None, "", "abc", True, [], {}, -1.0, 0.0, 1e308, -1e308, 1e9, 3, "2020-01-01"]),
    st.floats(allow_nan=False, allow_infinity=False),
)


def _paths(doc: Any, prefix: str = "") -> list[str]:
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            p = f"{prefix}.{k}" if prefix else str(k)
            out.append(p)
            out += _paths(v, p)
    elif isinstance(doc, list):
        for i, v in enumerate(doc[:4]):
            out.append(f"{prefix}[{i}]")
            out += _paths(v, f"{prefix}[{i}]")
    return out


def _mutate(doc: dict[str, Any], path: str, how: str, value: Any) -> dict[str, Any]:
    d = copy.deepcopy(doc)
    keys: list[Any] = []
    for part in path.replace("]", "").replace("[", ".[").split("."):
        keys.append(int(part[1:]) if part.startswith("[") else part)
    node = d
    for k in keys[:-1]:
        node = node[k]
    last = keys[-1]
    if how == "remove" and isinstance(node, dict):
        node.pop(last)
    elif how == "rename" and isinstance(node, dict):
        node[f"{last}_x"] = node.pop(last)
    else:
        node[last] = value
    return d


def _verdicts(c: case.Case) -> tuple[list[tuple[str, str, str]], Exception | None]:
    issues = case.validate(c)
    try:
        case.run(c)
        failure: Exception | None = None
    except SpecError as e:
        failure = e
    return issues, failure


@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_validate_and_run_agree_on_mutated_trains(data):
    name = data.draw(st.sampled_from(sorted(TRAINS)))
    doc = TRAINS[name]
    path = data.draw(st.sampled_from(_paths(doc)))
    how = data.draw(st.sampled_from(["remove", "rename", "set"]))
    mutated = _mutate(doc, path, how, data.draw(BAD))
    try:
        c = case.build(train=mutated, profile=library.DEFAULT_PROFILE)
    except SpecError as e:  # refused while reading (a non-finite number, a workbook reference)
        assert e.issues
        return
    issues, failure = _verdicts(c)
    assert bool(issues) == (failure is not None), (name, path, how, issues, failure)
    for _file, _field, message in issues:
        assert message and "\n" not in message, issues


@settings(max_examples=30, deadline=None)
@given(data=st.data())
def test_validate_and_run_agree_on_mutated_tracks(data):
    name = data.draw(st.sampled_from(sorted(TRACKS)))
    doc = TRACKS[name]
    path = data.draw(st.sampled_from([p for p in _paths(doc) if p.startswith("rows")]))
    how = data.draw(st.sampled_from(["remove", "rename", "set"]))
    mutated = _mutate(doc, path, how, data.draw(BAD))
    train = "tram_dlc_750v" if name == "tram_line" else "metro_750v"
    try:
        c = case.build(train=train, track=mutated)
    except SpecError as e:
        assert e.issues
        return
    issues, failure = _verdicts(c)
    assert bool(issues) == (failure is not None), (name, path, how, issues, failure)
