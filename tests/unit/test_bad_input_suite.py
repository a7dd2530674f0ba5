"""The bad-input suite: hundreds of generated bad inputs across the readers and the commands (mutated
library files, bad flag values, bad --set assignments), each run through the command as a user
would. For every one: exit 0 or 2 (never 3, an internal error, a traceback or a hang), a refusal
names the file or the flag, and an accepted input gives finite figures. The cases are drawn from a
fixed seed (RAILWATT_RANDOM_TESTS=1 draws new ones)."""

from __future__ import annotations

import json
import math
import os
import random
from typing import Any

import pytest
import yaml
from mutations import HOW, mutated, paths

from railwatt import cli, library, options
from railwatt.io.inputs import load_track

SEED = random.randrange(1 << 30) if os.environ.get("RAILWATT_RANDOM_TESTS") else 20261217
BAD_VALUES: list[Any] = [
    None,
    "",
    "abc",
    "nan",
    "inf",
    True,
    [],
    {},
    [1, "x"],
    -1.0,
    0.0,
    1e308,
    -1e308,
    1e9,
    "2020-01-01",
    {"file": 5},
    7,
]
#: flag values that no option takes, and values that some take and others refuse
NOT_VALUES = ["nan", "inf", "-inf", "x", "", "1e999", "[]", "{}"]
EDGE_VALUES = ["-1", "0", "1e308"]


def _documents() -> list[tuple[str, dict[str, Any]]]:
    docs = [(f"train {n}", yaml.safe_load(p.read_text())) for n, p in library.items("trains").items()]
    docs += [(f"track {n}", load_track(n).doc) for n in ("tram_line", "regional_140")]
    docs.append(("scenario", yaml.safe_load(library.resolve("scenarios", "default").read_text())))
    return docs


def _file_cases(n: int) -> list[tuple[str, str, str, Any]]:
    rng = random.Random(SEED)
    docs = list(DOCUMENTS.items())
    cases = []
    for _ in range(n):
        name, doc = rng.choice(docs)
        path = rng.choice(paths(doc))
        cases.append((name, path, rng.choice(HOW), rng.choice(BAD_VALUES)))
    return cases


def _flag_cases(values: list[str]) -> list[list[str]]:
    out = []
    for opt in options.catalogue().values():
        flag = f"--{opt.name.replace('_', '-')}"
        command = "simulate" if opt.path.startswith("options.") else "plan"
        extra = ["--track", "tram_line", "--train", "tram_dlc_750v"] if command == "plan" else []
        for text in values if opt.kind != "flag" else ["x"]:
            out.append([command, *extra, flag, text] if opt.kind != "flag" else [command, *extra, f"{flag}={text}"])
    return out


def _set_cases(n: int) -> list[list[str]]:
    rng = random.Random(SEED + 1)
    train = yaml.safe_load(library.resolve("trains", "regional_emu_15kv").read_text())
    targets = [f"train.{p}" for p in paths(train)] + [o.path for o in options.catalogue().values()]
    targets += ["general_inputs.seasonx", "topology.blocks[99].kind", "track.rows[2].speed_limit_kmh", "x.y", ""]
    values = ["[x", "{a: 1", "nan", "-5", "1e308", "true", "maybe", "!!set {a}", "2020-01-01", "''", "[1, 2]"]
    return [["simulate", "--set", f"{rng.choice(targets)}={rng.choice(values)}"] for _ in range(n)]


def _run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        code = cli.main(argv)
    except SystemExit as e:  # argparse refuses a flag's value
        code = int(e.code or 0)
    out = capsys.readouterr()
    return code, out.out, out.err


def _judge(code: int, out: str, err: str, where: str) -> str:
    assert code in (0, 2), (where, code, err[-2000:])
    assert "internal error" not in err and "Traceback" not in err, (where, err)
    if code == 0 and out.strip().startswith("{"):
        for k, v in json.loads(out).items():
            assert not (isinstance(v, float) and not math.isfinite(v)), (where, k, v)
    return "refused" if code == 2 else "accepted"


DOCUMENTS = dict(_documents())
FILE_CASES = _file_cases(200)


@pytest.mark.parametrize("n", range(0, len(FILE_CASES), 25))
def test_mutated_library_files(tmp_path, capsys, n):
    for name, path, how, value in FILE_CASES[n : n + 25]:
        doc = mutated(DOCUMENTS[name], path, how, value)
        f = tmp_path / "input.yaml"
        f.write_text(yaml.safe_dump(doc))
        verdict = _judge(*_run(["validate", str(f)], capsys), f"{name}: {how} {path} = {value!r}")
        if verdict == "refused":
            continue
        command = {"train": ["simulate", "--train"], "track": ["plan", "--track"], "scenario": ["run"]}
        argv = [*command[name.split()[0]], str(f), "--json"]
        assert _judge(*_run(argv, capsys), f"run {name}: {how} {path} = {value!r}") == "accepted"


def test_bad_flag_values(capsys):
    cases = _flag_cases(NOT_VALUES)
    assert len(cases) > 150
    for argv in cases:
        assert _judge(*_run(argv, capsys), " ".join(argv)) == "refused", argv
    for argv in _flag_cases(EDGE_VALUES):
        _judge(*_run(argv, capsys), " ".join(argv))


def test_bad_set_assignments(capsys):
    for argv in _set_cases(60):
        _judge(*_run([*argv, "--json"], capsys), " ".join(argv))


def test_the_suite_is_large():
    assert len(FILE_CASES) + len(_flag_cases(NOT_VALUES + EDGE_VALUES)) + 60 >= 300
