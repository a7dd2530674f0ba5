"""A core install (no plotly, matplotlib, pyarrow, dask): the commands run and write CSV, JSON and
XLSX, and whatever needs an extra says which in one line, before any work. The optional modules are
hidden from a fresh interpreter, as if they were not installed."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

HIDE = """
import importlib.abc, sys
class Hide(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("plotly", "matplotlib", "pyarrow", "dask", "distributed"):
            raise ImportError(f"No module named {name!r}")
        return None
sys.meta_path.insert(0, Hide())
from railwatt.cli import main
sys.exit(main(sys.argv[1:]))
"""


def core_only(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", HIDE, *args], capture_output=True, text=True, timeout=300, cwd=cwd)


def test_a_core_install_runs_and_writes_what_it_can(tmp_path):
    r = core_only("run", "--json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["energy_pantograph_net_kwh"] > 0
    r = core_only("run", "--out", "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    files = {p.name for p in (tmp_path / "out").iterdir()}
    assert {"results.xlsx", "timeseries.csv", "summary.json"} <= files and "report.html" not in files
    # the default HTML report is left out, and said so
    assert "no html output" in r.stderr and "pip install 'railwatt[report]'" in r.stderr


def test_what_needs_an_extra_says_which_before_any_work(tmp_path):
    cases = [
        (["run", "--out", "o1", "--format", "html"], "railwatt[report]"),
        (["run", "--out", "o2", "--format", "csv,png"], "railwatt[report]"),
        (["simulate", "--out", "t.parquet"], "railwatt[parquet]"),
        (["compare", "--variant", "a:options.season=winter", "--out", "c", "--format", "html"], "railwatt[report]"),
    ]
    for args, extra in cases:
        r = core_only(*args, cwd=tmp_path)
        assert r.returncode == 2, (args, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and f"pip install '{extra}'" in lines[0] and "Traceback" not in r.stderr, (
            args,
            r.stderr,
        )
    assert not (tmp_path / "o1").exists() and not (tmp_path / "t.parquet").exists()
    sweep = tmp_path / "s.yaml"
    sweep.write_text("base: default\naxes:\n  - {path: train.vehicle.mass_t, values: [120, 130]}\n")
    for extra_args in ([], ["--in-process"]):
        r = core_only("sweep", str(sweep), "--out", "sw", *extra_args, cwd=tmp_path)
        assert r.returncode == 2 and "pip install 'railwatt[sweep]'" in r.stderr, r.stderr
        assert not (tmp_path / "sw" / "parts").exists()
