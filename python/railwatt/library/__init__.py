"""The embedded library: trains, topologies, tracks and example profiles shipped with railwatt.

A name (``regional_emu_15kv``, ``T01``) resolves to a file in this folder; anything that looks like a
path (an existing file, or a name with a suffix or a slash) is taken as the user's own file.
"""

from __future__ import annotations

import functools
from pathlib import Path

from ..errors import SpecError

ROOT = Path(__file__).resolve().parent
KINDS = {
    "trains": (".yaml", ".yml", ".json"),
    "topologies": (".yaml", ".yml", ".json"),
    "profiles": (".csv", ".xlsx"),
    "tracks": (".csv", ".xlsx", ".yaml", ".yml"),
    "scenarios": (".yaml", ".yml", ".json", ".xlsx"),
    "networks": (".yaml", ".yml", ".json"),
    "network_scenarios": (".yaml", ".yml", ".json"),
}
ENTRY_POINT_GROUP = "railwatt.library"


@functools.lru_cache(maxsize=1)
def _plugin_roots() -> tuple[Path, ...]:
    out = []
    try:
        from importlib.metadata import entry_points

        for ep in entry_points(group=ENTRY_POINT_GROUP):
            try:
                obj = ep.load()
                folder = Path(obj() if callable(obj) else obj)
            except Exception:  # a broken plugin must not break the library
                continue
            if folder.is_dir():
                out.append(folder)
    except Exception:
        pass
    return tuple(out)


def roots() -> list[Path]:
    """The embedded library, then those of installed packages: an entry point in the group
    ``railwatt.library`` names a callable (or a module attribute) giving a folder laid out like this
    one (``trains/``, ``topologies/``, ``tracks/``, ``profiles/``, ``scenarios/``)."""
    return [ROOT, *_plugin_roots()]


DEFAULT_TRAIN = "regional_emu_15kv"
DEFAULT_PROFILE = "regional_140_example"
DEFAULT_TRACK = "regional_140"
DEFAULT_NETWORK = "yizhuang_metro_dc"
DEFAULT_NETWORK_SCENARIO = "yizhuang_peak"


def items(kind: str) -> dict[str, Path]:
    """Library items of a kind (``trains``, ``topologies``, ``tracks``, ``profiles``, ``scenarios``)
    by name; the embedded library wins over a plugin's item of the same name."""
    found: dict[str, Path] = {}
    for root in roots():
        folder = root / kind
        if folder.is_dir():
            for p in sorted(folder.iterdir()):
                if p.suffix in KINDS[kind] and p.stem not in found:
                    found[p.stem] = p
    return found


def names(kind: str) -> list[str]:
    return sorted(items(kind))


def resolve(kind: str, name_or_path: str | Path) -> Path:
    """The file of a library item, or the user's own file."""
    s = str(name_or_path)
    p = Path(s).expanduser()
    if p.exists() and not p.is_dir():  # the user's own (its reader refuses a pipe or a device)
        return p
    looks_like_path = ("/" in s) or ("\\" in s) or p.suffix != ""
    if not looks_like_path:
        found = items(kind).get(s)
        if found is not None:
            return found
    what = {"topologies": "topology"}.get(kind, kind[:-1])
    raise SpecError(
        [(s, "", f"no such file, and no library {what} of that name (library {kind}: {', '.join(names(kind))})")]
    )
