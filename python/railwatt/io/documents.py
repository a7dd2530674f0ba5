"""YAML and JSON documents into plain dicts, with errors that name the file and the field."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import yaml

from ..errors import SpecError

#: the largest input file read, bytes: anything larger cannot be meant
MAX_FILE_BYTES = 512 * 1024 * 1024
#: the most values a document may expand to (YAML aliases can multiply a short file)
MAX_VALUES = 2_000_000

# the C loader when PyYAML has it: ten times faster on the maps of a train file
_BASE = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _StrictLoader(_BASE):  # type: ignore[misc, valid-type]
    """YAML with JSON's types only: mappings, lists, text, numbers, booleans and null."""


def _refuse(what: str) -> Any:
    def construct(loader: Any, node: Any) -> Any:
        raise yaml.constructor.ConstructorError(
            None, None, f"{what} is not a value railwatt reads (write it as text in quotes)", node.start_mark
        )

    return construct


for _tag, _what in (
    ("timestamp", "a date or time"),
    ("binary", "binary data"),
    ("set", "a set"),
    ("omap", "an ordered map"),
    ("pairs", "a list of pairs"),
):
    _StrictLoader.add_constructor(f"tag:yaml.org,2002:{_tag}", _refuse(_what))
_StrictLoader.add_constructor(None, _refuse("a value with a custom tag"))


def check_readable(path: Path) -> None:
    """Refuses what is not a regular file of a sane size (a FIFO, a device, a directory)."""
    try:
        st = path.stat()
    except OSError as e:
        raise SpecError([(str(path), "", f"cannot read the file: {e.strerror or e}")]) from None
    import stat

    if not stat.S_ISREG(st.st_mode):
        raise SpecError([(str(path), "", "not a regular file (a directory, a pipe or a device cannot be read)")])
    if st.st_size > MAX_FILE_BYTES:
        raise SpecError(
            [
                (
                    str(path),
                    "",
                    f"{st.st_size / 2**20:.0f} MiB: larger than the {MAX_FILE_BYTES // 2**20} MiB an input file may be",
                )
            ]
        )


def read_text(path: Path) -> str:
    """A file's text, UTF-8 (with or without a byte-order mark); anything else refused by name."""
    check_readable(path)
    try:
        data = path.read_bytes()
    except OSError as e:
        raise SpecError([(str(path), "", f"cannot read the file: {e.strerror or e}")]) from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise SpecError(
            [(str(path), f"line {line}", f"not UTF-8 text (byte 0x{data[e.start]:02x}): save the file as UTF-8")]
        ) from None


def read_document(path: str | Path) -> dict[str, Any]:
    """Reads a YAML or JSON mapping with JSON's types only; refuses non-finite numbers (NaN, inf)
    with their field path, and documents that expand beyond reason."""
    path = Path(path)
    text = read_text(path)
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            data = yaml.load(text, Loader=_StrictLoader)
    except (yaml.YAMLError, json.JSONDecodeError) as e:
        mark = getattr(e, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise SpecError(
            [(str(path), where, f"not valid {'JSON' if path.suffix == '.json' else 'YAML'}: {problem}")]
        ) from None
    if not isinstance(data, dict):
        raise SpecError([(str(path), "", f"expected a mapping of fields at the top, found {type(data).__name__}")])
    check_finite(data, str(path))
    return data


def check_finite(data: Any, file: str, path: str = "") -> None:
    """Raises a SpecError listing every NaN or infinite number in a nested document, and refuses a
    document that expands to more than ``MAX_VALUES`` values (YAML aliases)."""
    bad: list[tuple[str, str, str]] = []
    count = 0
    stack: list[tuple[Any, str]] = [(data, path)]
    while stack:
        x, p = stack.pop()
        count += 1
        if count > MAX_VALUES:
            raise SpecError(
                [
                    (
                        file,
                        "",
                        f"the document expands to more than {MAX_VALUES:,} values (YAML aliases?): "
                        "not an input railwatt reads",
                    )
                ]
            )
        if isinstance(x, float) and not math.isfinite(x):
            bad.append((file, p, f"{x} is not a finite number"))
        elif isinstance(x, dict):
            stack.extend((v, f"{p}.{k}" if p else str(k)) for k, v in reversed(list(x.items())))
        elif isinstance(x, (list, tuple)):
            stack.extend((v, f"{p}[{i}]") for i, v in reversed(list(enumerate(x))))
    if bad:
        raise SpecError(bad)


def to_json(data: Any) -> str:
    """JSON text as the core takes it (no NaN or infinity)."""
    return json.dumps(data, allow_nan=False)
