"""validate refuses exactly what a run refuses: random mutations of every library train and track
(a key removed, renamed or retyped, a number made negative, huge or not a number), each validated
and run through the same front door; both agree, and a refusal is a SpecError naming a field,
never another exception."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st
from mutations import HOW, mutated, paths

from railwatt import SpecError, case, library
from railwatt.io.inputs import load_track, load_train

TRAINS = {n: load_train(n).doc for n in library.names("trains")}
TRACKS = {n: load_track(n).doc for n in ("tram_line", "yizhuang_metro")}
BAD = st.one_of(
    st.sampled_from([None, "", "abc", True, [], {}, -1.0, 0.0, 1e308, -1e308, 1e9, 3, "2020-01-01"]),
    st.floats(allow_nan=False, allow_infinity=False),
)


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
    path = data.draw(st.sampled_from(paths(doc)))
    how = data.draw(st.sampled_from(HOW))
    bad = mutated(doc, path, how, data.draw(BAD))
    try:
        c = case.build(train=bad, profile=library.DEFAULT_PROFILE)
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
    path = data.draw(st.sampled_from([p for p in paths(doc) if p.startswith("rows")]))
    how = data.draw(st.sampled_from(HOW))
    bad = mutated(doc, path, how, data.draw(BAD))
    train = "tram_dlc_750v" if name == "tram_line" else "metro_750v"
    try:
        c = case.build(train=train, track=bad)
    except SpecError as e:
        assert e.issues
        return
    issues, failure = _verdicts(c)
    assert bool(issues) == (failure is not None), (name, path, how, issues, failure)
