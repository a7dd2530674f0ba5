"""Many trains on one power supply: the load flow of a DC traction network (``load_flow``) and
many trains run on it in time (``run``, from a network scenario).

A network file (YAML or JSON, or a library name such as ``yizhuang_metro_dc``) gives the system's
voltages, the tracks with their contact-line and rail resistances, cross-bonds and substations; the
core solves it (see ``railwatt_core::network``)."""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from . import _core
from . import case as _case
from .errors import SimulationError, SpecError
from .io.documents import to_json
from .io.inputs import Loaded, load_document
from .io.inputs import beside as _beside
from .options import Override
from .results import table

#: what an injection is given as: (track, position_km, power_kw), or a dict with those keys
InjectionLike = Sequence[Any] | Mapping[str, Any] | str


def load_network(network: str | Path | Mapping[str, Any] | None = None) -> Loaded:
    """A network from a library name, a path or a dict (default: the embedded metro network)."""
    from . import library

    return load_document("networks", network, library.DEFAULT_NETWORK, "network")


def parse_injection(text: str) -> tuple[str, float, float]:
    """``TRACK:KM:KW`` (kW > 0 drawn, < 0 fed back) as a tuple; the track name may hold colons."""
    parts = text.rsplit(":", 2)
    try:
        if len(parts) != 3 or not parts[0]:
            raise ValueError
        return parts[0], float(parts[1]), float(parts[2])
    except ValueError:
        raise SpecError([("--inject", text, "expected TRACK:KM:KW, e.g. up:3.5:2000")]) from None


def _injection(i: InjectionLike, k: int) -> tuple[str, float, float]:
    if isinstance(i, str):
        return parse_injection(i)
    try:
        if isinstance(i, Mapping):
            return str(i["track"]), float(i["position_km"]), float(i["power_kw"])
        track, km, kw = tuple(i)
        return str(track), float(km), float(kw)
    except (KeyError, TypeError, ValueError):
        raise SpecError(
            [("injections", f"[{k}]", "expected (track, position_km, power_kw) or a dict with those keys")]
        ) from None


def load_flow(
    network: str | Path | Mapping[str, Any] | None = None, injections: Iterable[InjectionLike] = ()
) -> dict[str, Any]:
    """One snapshot of the network with constant-power injections (kW > 0 drawn, < 0 fed back):
    a dict with ``injections`` (track, position_km, power_kw, voltage_v, current_a, accepted_kw,
    state), ``substations`` (name, voltage_v, current_a, power_kw, grid_power_kw, loss_kw),
    ``losses_kw`` (contact lines and rails), ``converged``. Raises ``SimulationError`` when the
    network has no solution for them."""
    net = load_network(network)
    inj = [_injection(i, k) for k, i in enumerate(injections)]
    try:
        out: dict[str, Any] = json.loads(_core.load_flow(to_json(net.doc), inj))
    except _core.SpecError as e:
        raise SpecError([(net.source if d == "network" else d, p, m) for d, p, m in e.args[1]]) from None
    except _core.SimulationError as e:
        raise SimulationError(str(e)) from None
    return out


# --- many trains on the network ------------------------------------------------------------------

#: the fields of a network scenario
SCENARIO_FIELDS = (
    "name",
    "description",
    "source",
    "network",
    "track",
    "general_inputs",
    "topology_specification",
    "time_step_s",
    "services",
    "trains",
)
SERVICE_FIELDS = ("name", "train", "track", "direction", "first_departure", "headway", "count", "set")
TRAIN_FIELDS = ("id", "train", "track", "direction", "departure", "set")


@dataclass
class TrainRun:
    """One train of a network scenario: which train, on which network track and way, when."""

    id: str
    train: Any
    track: str
    direction: str
    departure_s: float
    overrides: list[Override] = field(default_factory=list)


@dataclass
class NetworkScenario:
    """A network scenario as read: the network, the line (a track file), what applies to every
    train (a scenario's ``general_inputs`` and ``topology_specification``) and the trains, the
    services expanded."""

    name: str
    source: str
    network: Loaded
    line: Any
    overrides: list[Override]
    trains: list[TrainRun]
    time_step_s: float = 1.0
    document: dict[str, Any] = field(default_factory=dict)


def _seconds(value: Any, where: str, source: str, minutes_seconds: bool = False) -> float:
    """A time in s: a number, or ``H:MM:SS``; two fields are ``H:MM`` (``M:SS`` for a headway)."""
    if isinstance(value, bool):
        raise SpecError([(source, where, f"{value!r}: expected seconds or H:MM:SS")])
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        parts = value.strip().split(":")
        try:
            nums = [float(p) for p in parts]
        except ValueError:
            nums = []
        if len(nums) == 3:
            return nums[0] * 3600 + nums[1] * 60 + nums[2]
        if len(nums) == 2:
            return nums[0] * 60 + nums[1] if minutes_seconds else nums[0] * 3600 + nums[1] * 60
    raise SpecError(
        [(source, where, f"{value!r}: expected seconds or H:MM:SS" + (" (or M:SS)" if minutes_seconds else ""))]
    )


def _entry_overrides(entry: Mapping[str, Any], where: str, source: str) -> list[Override]:
    sets = entry.get("set") or {}
    if not isinstance(sets, Mapping):
        raise SpecError([(source, f"{where}.set", "expected a mapping PATH: VALUE")])
    return [(str(k), v, f"{source}: {where}.set") for k, v in sets.items()]


def _entries(
    doc: Mapping[str, Any], key: str, fields: Sequence[str], src: str, issues: list[tuple[str, str, str]]
) -> list[tuple[int, str, Mapping[str, Any]]]:
    """The mappings listed under ``key`` with their index and path; the problems of their shape
    and of unknown fields go to ``issues``."""
    out = []
    for i, entry in enumerate(doc.get(key) or []):
        where = f"{key}[{i}]"
        if not isinstance(entry, Mapping):
            issues.append((src, where, "expected a mapping"))
            continue
        issues += [
            (src, f"{where}.{k}", f"unknown field (known: {', '.join(fields)})") for k in entry if k not in fields
        ]
        out.append((i, where, entry))
    return out


def load_network_scenario(
    scenario: str | Path | Mapping[str, Any] | None = None, beside: str | Path | None = None
) -> NetworkScenario:
    """A network scenario from a library name, a YAML/JSON file or a dict (default: the embedded
    metro peak); every problem of its fields at once. Files it names are found beside it, or for
    a dict beside the file ``beside`` (else from the working directory)."""
    from . import library

    loaded = load_document("network_scenarios", scenario, library.DEFAULT_NETWORK_SCENARIO, "network scenario")
    doc, src = loaded.doc, loaded.source
    issues: list[tuple[str, str, str]] = []
    for k in doc:
        if k not in SCENARIO_FIELDS:
            issues.append((src, k, f"unknown field (known: {', '.join(SCENARIO_FIELDS)})"))
    for k in ("network", "track"):
        if not doc.get(k):
            issues.append((src, k, f"give the {'network file' if k == 'network' else 'line (a track file)'}"))
    g = doc.get("general_inputs") or {}
    t = doc.get("topology_specification") or {}
    overrides: list[Override] = []
    for sec, values in (("general_inputs", g), ("topology_specification", t)):
        if not isinstance(values, Mapping):
            issues.append((src, sec, "expected a mapping of fields"))
            continue
        for key, value in values.items():
            if sec == "general_inputs" and key in ("train", "track", "profile", "topology"):
                issues.append((src, f"{sec}.{key}", "name it per train or service (train) or for the scenario (track)"))
            elif key == "plan_options" and isinstance(value, Mapping):
                overrides += [(f"general_inputs.plan_options.{k}", v, src) for k, v in value.items()]
            elif value is not None:
                overrides.append((f"{sec}.{key}", value, src))
    trains: list[TrainRun] = []
    for i, where, svc in _entries(doc, "services", SERVICE_FIELDS, src, issues):
        try:
            first = _seconds(svc.get("first_departure", 0), f"{where}.first_departure", src)
            headway = _seconds(svc.get("headway", 0), f"{where}.headway", src, minutes_seconds=True)
            count = svc.get("count", 1)
            if not isinstance(count, int) or isinstance(count, bool) or count < 1 or count > 10000:
                raise SpecError([(src, f"{where}.count", f"{count!r}: expected a whole number of trains, 1 to 10000")])
            if count > 1 and not headway > 0:
                raise SpecError([(src, f"{where}.headway", "give the time between trains, > 0")])
            sets = _entry_overrides(svc, where, src)
        except SpecError as e:
            issues += e.issues
            continue
        name = str(svc.get("name") or f"service{i + 1}")
        for n in range(count):
            trains.append(
                TrainRun(
                    f"{name}-{n + 1:02d}",
                    svc.get("train"),
                    str(svc.get("track", "")),
                    str(svc.get("direction", "forward")),
                    first + n * headway,
                    sets,
                )
            )
    for i, where, tr in _entries(doc, "trains", TRAIN_FIELDS, src, issues):
        try:
            dep = _seconds(tr.get("departure", 0), f"{where}.departure", src)
            sets = _entry_overrides(tr, where, src)
        except SpecError as e:
            issues += e.issues
            continue
        trains.append(
            TrainRun(
                str(tr.get("id") or f"train{i + 1}"),
                tr.get("train"),
                str(tr.get("track", "")),
                str(tr.get("direction", "forward")),
                dep,
                sets,
            )
        )
    if not trains and not issues:
        issues.append((src, "services", "no train runs: give services or trains"))
    step = doc.get("time_step_s", 1.0)
    if isinstance(step, bool) or not isinstance(step, (int, float)):
        issues.append((src, "time_step_s", f"{step!r}: expected a number of seconds"))
    if issues:
        raise SpecError(issues)
    # the files it names are found beside it (a dict's beside the file ``beside``)
    home = src if not src.startswith("<") else beside
    for tr_run in trains:
        tr_run.train = _beside(tr_run.train, home)
    network = load_network(_beside(doc["network"], home))
    name = str(doc.get("name") or Path(src).stem)
    return NetworkScenario(name, src, network, _beside(doc["track"], home), overrides, trains, float(step), doc)


@dataclass
class NetworkRunResult:
    """A network run: ``summary`` (the network's, with ``substations`` and ``trains``), the
    network's time series (one row per step: its powers and losses, each substation's power and
    its mean over the last 15 minutes), the trains' (one row per train and step) and the voltage
    map (per time bin, track and point along the line: the lowest and highest voltage between
    contact line and rail)."""

    summary: dict[str, Any]
    network: pd.DataFrame
    trains: pd.DataFrame
    voltage_map: pd.DataFrame
    scenario: NetworkScenario

    def substations(self) -> pd.DataFrame:
        df: pd.DataFrame = pd.DataFrame(self.summary["substations"])
        return df

    def train_table(self) -> pd.DataFrame:
        rows = [{k: v for k, v in t.items() if k != "summary"} for t in self.summary["trains"]]
        df: pd.DataFrame = pd.DataFrame(rows)
        return df


def run(
    scenario: str | Path | Mapping[str, Any] | NetworkScenario | None = None,
    timeseries: bool = True,
    progress: Callable[[int, int], object] | None = None,
) -> NetworkRunResult:
    """Runs a network scenario (default: the embedded metro peak): every train planned on the
    line, stepped with the network at every ``time_step_s``. ``progress(done, all)`` is called
    now and then with the steps done."""
    scen = scenario if isinstance(scenario, NetworkScenario) else load_network_scenario(scenario)
    cases: list[dict[str, Any]] = []
    keys: list[tuple[str, str]] = []
    entries = []
    for tr in scen.trains:
        key = (repr(tr.train), repr(tr.overrides))
        if key not in keys:
            keys.append(key)
            c = _case.build(train=tr.train, track=scen.line, overrides=[*scen.overrides, *tr.overrides])
            c.spec_json()  # every override a value JSON can hold, named where it was given
            cases.append(c.spec())
        entries.append(
            {
                "id": tr.id,
                "case": keys.index(key),
                "track": tr.track,
                "direction": tr.direction,
                "departure_s": tr.departure_s,
            }
        )
    spec = {
        "network": scen.network.doc,
        "cases": cases,
        "trains": entries,
        "time_step_s": scen.time_step_s,
        "record": timeseries,
    }
    try:
        summary, (nn, nd), (tn, td), (mn, md) = _core.network_run(to_json(spec), progress)
    except _core.SpecError as e:
        raise SpecError([_located(scen, *i) for i in e.args[1]]) from None
    except _core.SimulationError as e:
        raise SimulationError(str(e)) from None
    trains = table(tn, td)
    if "train" in trains:
        ids = [t.id for t in scen.trains]
        trains["train"] = pd.Categorical.from_codes(trains["train"].to_numpy().astype(int), categories=ids)  # type: ignore[call-overload]
        trains["state"] = pd.Categorical.from_codes(  # type: ignore[call-overload]
            trains["state"].to_numpy().astype(int), categories=["free", "curtailed", "low_voltage"]
        )
    vmap = table(mn, md)
    if "track" in vmap:
        names = [t["name"] for t in scen.network.doc["tracks"]]
        vmap["track"] = pd.Categorical.from_codes(vmap["track"].to_numpy().astype(int), categories=names)  # type: ignore[call-overload]
    return NetworkRunResult(json.loads(summary), table(nn, nd), trains, vmap, scen)


def _located(scen: NetworkScenario, doc: str, path: str, message: str) -> tuple[str, str, str]:
    """A core issue named in the user's words: the network's file, a train of the scenario."""
    if doc == "network":
        return scen.network.source, path, message
    if doc == "network run":
        m = re.match(r"^trains\[(\d+)\](.*)$", path)
        if m and int(m.group(1)) < len(scen.trains):
            return scen.source, f"train {scen.trains[int(m.group(1))].id}{m.group(2)}", message
        return scen.source, path, message
    return doc, path, message
