"""Parameter studies of a network scenario (a sweep file with ``kind: network``): the headway, an
outage, the substations' spacing or any field of the scenario or of its network, run as
``railwatt sweep`` runs any sweep (threads in-process, or a Dask cluster; Parquet parts, resume)::

    kind: network
    base: yizhuang_peak                              # a network scenario
    axes:
      - {path: "services[*].headway", values: [120, 150, 180]}
      - {path: "network.substations[4].in_service", values: [true, false]}
    indicators: [energy_substations_kwh, peak_power_15min_kw]

A path names a field of the network scenario by its keys and list indices (``services[0].count``),
``[*]`` for every item of a list, and ``network.`` for the network file's own fields
(``network.substations[2].internal_resistance_ohm``). An axis over ``network`` itself names whole
network files (another spacing of substations, say); other ``network.`` axes then change those. A
file named in a value is found beside the base scenario, else from the working directory.
"""

from __future__ import annotations

import copy
import hashlib
import json
import re
from typing import Any

from . import network as _network
from .errors import SimulationError, SpecError
from .io.inputs import beside

#: what a network sweep gives per variant unless told: the network summary's figures, and the
#: highest of the substations' own
SUBSTATION_PEAKS = {
    "peak_power_kw": "the highest substation power, kW",
    "peak_power_15min_kw": "the highest 15-minute mean of any substation, kW",
    "peak_current_a": "the highest substation current, A",
}
SUMMARY_FIGURES = (
    "energy_substations_kwh",
    "energy_substations_fed_back_kwh",
    "energy_trains_pantograph_net_kwh",
    "energy_conductor_losses_kwh",
    "energy_substation_losses_kwh",
    "energy_regenerated_kwh",
    "energy_regenerated_used_by_trains_kwh",
    "energy_regeneration_curtailed_kwh",
    "energy_low_voltage_shortfall_kwh",
    "voltage_min_v",
    "voltage_max_v",
    "network_balance_residual",
    "network_solves",
    "newton_iterations",
)
INDICATORS = (*SUMMARY_FIGURES, *SUBSTATION_PEAKS)
DEFAULT_INDICATORS = list(INDICATORS)

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(\d+|\*)\]|(\.)")


def parse_path(path: str) -> list[str | int]:
    """A path's keys and indices (``-1`` for ``[*]``); ``SpecError``-free: ``ValueError`` names the
    problem."""
    out: list[str | int] = []
    pos, want_key = 0, True
    while pos < len(path):
        m = _TOKEN.match(path, pos)
        if m is None:
            raise ValueError(f"cannot read '{path[pos:]}' (a path is keys and [index] or [*])")
        key, index, dot = m.groups()
        if dot:
            if want_key:
                raise ValueError("an empty key")
            want_key = True
        elif key:
            if not want_key:
                raise ValueError(f"'{key}' must follow a dot")
            out.append(key)
            want_key = False
        else:
            if not out:
                raise ValueError("a path starts with a field")
            out.append(-1 if index == "*" else int(index))
            want_key = False
        pos = m.end()
    if not out or want_key:
        raise ValueError("an empty key")
    return out


def path_problem(path: str) -> str | None:
    """Why a path cannot be an axis of a network sweep (``None`` when it can)."""
    try:
        keys = parse_path(path)
    except ValueError as e:
        return str(e)
    if keys[0] not in _network.SCENARIO_FIELDS:
        return f"'{keys[0]}' is not a field of a network scenario (its fields: {', '.join(_network.SCENARIO_FIELDS)})"
    return None


def set_path(doc: Any, keys: list[str | int], value: Any, path: str) -> None:
    """Sets the field at ``keys`` in ``doc`` (every item for ``[*]``); only the last key may be
    new."""
    head, rest = keys[0], keys[1:]
    if isinstance(head, int):
        if not isinstance(doc, list):
            raise SpecError([(path, "", "indexes something that is not a list")])
        items = range(len(doc)) if head < 0 else [head]
        if head >= len(doc):
            raise SpecError([(path, "", f"index {head} is past the end (the list has {len(doc)} items)")])
        for i in items:
            if rest:
                set_path(doc[i], rest, copy.deepcopy(value), path)
            else:
                doc[i] = copy.deepcopy(value)
        return
    if not isinstance(doc, dict):
        raise SpecError([(path, "", f"'{head}' is a field of something that is not a mapping")])
    if not rest:
        doc[head] = copy.deepcopy(value)
        return
    if head not in doc:
        raise SpecError([(path, "", f"no field '{head}' to change")])
    set_path(doc[head], rest, value, path)


def base_scenario(sweep: dict[str, Any], src: str) -> _network.NetworkScenario:
    """The sweep's base network scenario (a library name, a file beside the sweep file, or one
    from the working directory)."""
    return _network.load_network_scenario(beside(sweep.get("base"), src))


def variant_document(scen: _network.NetworkScenario, names: list[str], combo: tuple[Any, ...]) -> dict[str, Any]:
    """The base scenario's document with the network inlined and the axes' values set: whole
    networks first, then the rest in the order of the axes."""
    doc = copy.deepcopy(scen.document)
    doc["network"] = copy.deepcopy(scen.network.doc)
    order = sorted(range(len(names)), key=lambda i: names[i] != "network")
    for i in order:
        value = combo[i]
        if names[i] == "network":
            value = _network.load_network(beside(value, scen.source)).doc
        set_path(doc, parse_path(names[i]), value, names[i])
    return doc


def indicators(summary: dict[str, Any], names: list[str]) -> list[float]:
    """The variant's figures, in the order asked."""
    out = []
    for name in names:
        if name in SUBSTATION_PEAKS:
            out.append(max((float(s[name]) for s in summary["substations"]), default=float("nan")))
        else:
            out.append(float(summary[name]))
    return out


_PREPARED: dict[str, tuple[_network.NetworkScenario, list[str], list[tuple[Any, ...]]]] = {}


def prepared(sweep: dict[str, Any], src: str) -> tuple[_network.NetworkScenario, list[str], list[tuple[Any, ...]]]:
    """The base scenario and the sweep's expansion, once per process."""
    from .sweep import expand

    key = json.dumps([sweep, src], sort_keys=True, default=str)
    if key not in _PREPARED:
        names, combos = expand(sweep, src)
        _PREPARED[key] = (base_scenario(sweep, src), names, combos)
    return _PREPARED[key]


def run_chunk(
    chunk_id: int, sweep: dict[str, Any], src: str, ids: list[int], names: list[str], threads: int = 1
) -> dict[str, Any]:
    """Runs these variants one after the other: the chunk's table as columns, a row per variant
    (an error row with its message when one fails). ``names``: the indicators; ``threads`` is
    taken for the sweep runner's call and not used (a network run is one thread)."""
    import numpy as np

    scen, axes, combos = prepared(sweep, src)
    status, error = [], []
    table = np.full((len(ids), len(names)), np.nan)
    for row, vid in enumerate(ids):
        try:
            doc = variant_document(scen, axes, combos[vid])
            result = _network.run(_network.load_network_scenario(doc, beside=scen.source), timeseries=False)
            table[row] = indicators(result.summary, names)
            status.append("ok")
            error.append("")
        except (SpecError, SimulationError) as e:
            status.append("error")
            error.append(f"{src}: variant {vid}: {e}")
    cols: dict[str, Any] = {"variant": list(ids), "chunk": [chunk_id] * len(ids), "status": status, "error": error}
    for j, name in enumerate(names):
        cols[name] = table[:, j]
    return cols


def fingerprint(sweep: dict[str, Any], src: str, chunk: int, names: list[str]) -> str:
    """What the parts of a network sweep depend on: its definition, chunking and indicators, and
    the base scenario's and network's documents as read."""
    scen, _, _ = prepared(sweep, src)
    text = json.dumps(
        {"sweep": sweep, "chunk": chunk, "indicators": names, "base": scen.document, "network": scen.network.doc},
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(text.encode()).hexdigest()
