"""The documents' JSON Schemas (`railwatt schema KIND`): every library item and example validates
against its kind's; a misspelled key anywhere in a train is rejected by the schema exactly where
the core rejects it, so that the two cannot disagree."""

import copy
import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
import yaml

import railwatt
from railwatt import schemas
from railwatt.validation import validate_path

LIBRARY = Path(railwatt.__file__).parent / "library"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def validator(kind):
    s = schemas.schema(kind)
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


def items(kind, folder, pattern="*.yaml"):
    return [pytest.param(kind, p, id=f"{kind}:{p.name}") for p in sorted((LIBRARY / folder).glob(pattern))]


@pytest.mark.parametrize(
    "kind, path",
    [
        *items("train", "trains"),
        *items("topology", "topologies"),
        *items("network", "networks"),
        *items("scenario", "scenarios"),
        *items("network_scenario", "network_scenarios"),
        pytest.param("train", EXAMPLES / "my_train.yaml", id="train:example"),
        pytest.param("sweep", EXAMPLES / "study.yaml", id="sweep:study"),
        pytest.param("sweep", EXAMPLES / "network_study.yaml", id="sweep:network_study"),
    ],
)
def test_every_library_item_and_example_fits_its_schema(kind, path):
    errors = list(validator(kind).iter_errors(yaml.safe_load(path.read_text())))
    assert not errors, [(list(e.path), e.message[:200]) for e in errors]


@pytest.mark.parametrize("name", [p.stem for p in sorted((LIBRARY / "tracks").glob("*.csv"))])
def test_every_library_track_fits_the_track_schema_in_its_yaml_form(name):
    errors = list(validator("track").iter_errors(railwatt.load_track(name)))
    assert not errors, [(list(e.path), e.message[:200]) for e in errors]


def mappings(doc, path=()):
    """Every mapping in a document with its path (keys and list indices)."""
    if isinstance(doc, dict):
        yield path, doc
        for k, v in doc.items():
            yield from mappings(v, (*path, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from mappings(v, (*path, i))


@pytest.mark.parametrize("name", ["metro_750v", "battery_emu_15kv", "tram_dlc_750v"])
def test_a_misspelled_key_is_refused_by_the_schema_where_the_core_refuses_it(name, tmp_path):
    base = yaml.safe_load((LIBRARY / "trains" / f"{name}.yaml").read_text())
    v = validator("train")
    checked = 0
    for path, _ in mappings(base):
        if path == ("components",):
            continue  # its keys are the components' names, the user's to choose
        doc = copy.deepcopy(base)
        node = doc
        for k in path:
            node = node[k]
        # a typo of one of its keys, or a stray key in a table's mapping
        key = next((k for k in node if isinstance(k, str) and k not in ("form", "kind")), "x")
        node[key + "_typo"] = node.pop(key) if key in node else 1
        schema_says = list(v.iter_errors(doc))
        f = tmp_path / f"{checked}.yaml"
        f.write_text(yaml.safe_dump(doc))
        core_says, _ = validate_path(f)
        assert bool(schema_says) == bool(core_says), (path, key, schema_says[:1], core_says[:1])
        assert schema_says, (path, key)
        checked += 1
    assert checked > 20


def test_the_schema_command_prints_a_draft_2020_12_schema(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "schema", "train"], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(s)
    out = tmp_path / "network.schema.json"
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "schema", "network", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0 and json.loads(out.read_text())["title"] == "railwatt network"
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "schema", "timetable"], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 2 and "invalid choice: 'timetable'" in r.stderr


def test_a_workbook_efficiency_is_part_of_the_train_schema():
    doc = yaml.safe_load((LIBRARY / "trains" / "metro_750v.yaml").read_text())
    doc["components"]["motor"]["efficiency"] = {"file": "map.xlsx", "sheet": "efficiencymap"}
    assert not list(validator("train").iter_errors(doc))
    doc["components"]["motor"]["efficiency"] = {"file": "map.xlsx", "sheeet": "x"}
    assert list(validator("train").iter_errors(doc))


@pytest.mark.parametrize("kind", schemas.KINDS)
def test_the_librarys_schema_files_are_the_schemas(kind):
    shipped = json.loads(schemas.file_of(kind).read_text())
    assert shipped == schemas.schema(kind), "run scripts/make_schemas.py"


@pytest.mark.parametrize("kind, folder", sorted(schemas.LIBRARY_FOLDERS.items()))
def test_every_library_file_names_its_schema_for_editors(kind, folder, tmp_path):
    for path in sorted((LIBRARY / folder).glob("*.yaml")):
        lines = path.read_text().splitlines(keepends=True)
        named = [ln for ln in lines[:2] if ln.startswith(schemas.MODELINE)]
        assert named == [schemas.modeline(kind)], path
        assert (path.parent / named[0][len(schemas.MODELINE) :].strip()).resolve() == schemas.file_of(kind)
    # an exported copy names the installed schema
    from railwatt.library import catalogue

    entry = next(e for e in catalogue.entries() if e.path.parent.name == folder)
    copied = catalogue.export(entry, tmp_path)
    line = next(ln for ln in copied.read_text().splitlines() if ln.startswith(schemas.MODELINE))
    assert Path(line[len(schemas.MODELINE) :]) == schemas.file_of(kind) and schemas.file_of(kind).is_file()


def test_a_schema_line_is_never_taken_for_a_description():
    from railwatt.library import catalogue

    for e in catalogue.entries():
        assert "yaml-language-server" not in e.description, e.name


def test_every_signal_of_the_data_dictionary_is_recorded_by_some_library_train():
    import re

    from railwatt import _core

    columns: set[str] = set()
    for train, extra in (
        ("regional_emu_15kv", ["options.load_distribution=true"]),
        ("battery_emu_15kv", []),
        ("tram_dlc_750v", []),
    ):
        r = railwatt.simulate(train=train, overrides=extra)
        columns |= set(r.timeseries.columns)
    for template, meaning in _core.signal_dictionary():
        pattern = re.compile("^" + re.sub(r"\\\{\w+\\\}", ".+", re.escape(template)) + "$")
        assert any(pattern.match(c) for c in columns), (template, meaning)


@pytest.mark.parametrize("flag", ["Yes", "no", "TRUE", "False", "y", "N", "", "1", 0, True, None, "maybe", "yess", 2])
def test_a_track_flag_is_refused_by_the_schema_where_the_core_refuses_it(flag):
    from railwatt import _core

    track = {
        "name": "t",
        "rows": [
            {"stop": "A", "distance_km": 0, "speed_limit_kmh": 80, "departure_s": 0, "tunnel": flag},
            {"stop": "B", "distance_km": 2, "speed_limit_kmh": 80, "travel_time_s": 120},
        ],
    }
    schema_says = list(validator("track").iter_errors(track))
    core_says = _core.validate("track", json.dumps(track))
    assert bool(schema_says) == bool(core_says), (flag, schema_says[:1], core_says[:1])
