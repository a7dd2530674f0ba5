"""Every command and every Python example of the README and of the documentation runs as written,
so that none of them can rot: the `railwatt ...` lines of their code blocks (``bash`` blocks in
the docs, the plain blocks of the README; `text` blocks are shown, not run) and every ``python``
block, each in a fresh folder holding a copy of `examples/`. Commands that need a cluster
(`--scheduler`) are left out."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BLOCK = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)


def blocks(path: Path) -> list[tuple[str, str]]:
    return [(m.group(1), m.group(2)) for m in BLOCK.finditer(path.read_text(encoding="utf-8"))]


def command_blocks() -> list:
    """The commands of each runnable block, in order (a block's commands share a folder: a later
    one may read what an earlier one wrote)."""
    out = []
    sources = [(ROOT / "README.md", ("",)), *((p, ("bash",)) for p in sorted((ROOT / "docs").rglob("*.md")))]
    for path, runnable in sources:
        for k, (lang, body) in enumerate(blocks(path)):
            if lang not in runnable:
                continue
            lines = [re.sub(r"\s+#\s.*$", "", ln).strip() for ln in body.splitlines()]
            lines = [ln for ln in lines if ln.startswith("railwatt ") and "--scheduler" not in ln]
            if lines:
                out.append(pytest.param(lines, id=f"{path.relative_to(ROOT)}: block {k}"))
    return out


def python_blocks() -> list:
    out = []
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        for k, (lang, body) in enumerate(blocks(path)):
            if lang == "python":
                out.append(pytest.param(body, id=f"{path.relative_to(ROOT)}: python block {k}"))
    return out


@pytest.fixture
def folder(tmp_path):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    return tmp_path


def test_the_docs_and_readme_have_commands_and_examples():
    assert sum(len(p.values[0]) for p in command_blocks()) > 40 and len(python_blocks()) >= 5


@pytest.mark.parametrize("lines", command_blocks())
def test_every_command_runs(lines, folder):
    for line in lines:
        args = shlex.split(line)[1:]
        r = subprocess.run(
            [sys.executable, "-m", "railwatt", *args], capture_output=True, text=True, cwd=folder, timeout=600
        )
        assert r.returncode == 0, f"{line}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"


@pytest.mark.parametrize("code", python_blocks())
def test_every_python_example_runs(code, folder):
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=folder, timeout=600)
    assert r.returncode == 0, f"{code}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
