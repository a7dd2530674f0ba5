"""Parameter studies: a base scenario and axes over any field of its documents, run in the Rust core
in batches (threads, GIL released), in-process or on a Dask cluster, written incrementally.

A sweep file::

    base: default                       # a scenario (library name, path or mapping)
    axes:
      - {path: train.vehicle.mass_t, values: [110, 122, 140]}
      - {path: general_inputs.season, values: [summer, winter]}
      - {path: train.components.transformer.p_idle_kw, range: {start: 5, stop: 25, step: 10}}
      - {path: topology_specification.storage_control.a_split, random: {low: 0, high: 1, n: 4, seed: 1}}
    combine: grid                       # grid (every combination) or zip (axes side by side)
    indicators: [energy_pantograph_net_kwh, wh_per_km]

A path starts with the document it changes: ``train``, ``topology``, ``track`` (rows by index,
``track.rows[3].speed_limit_kmh``), or a scenario section (``general_inputs``,
``topology_specification``); ``plan_options.X`` sets a planner option.

Every chunk of variants is written as its own Parquet part, under a temporary name then renamed, so
a stopped sweep loses at most the chunks in flight; ``resume`` skips the chunks already written.
Results do not depend on the number of workers: each variant is computed on its own.
"""

from __future__ import annotations

import copy
import itertools
import json
import math
import re
import sys
import time
from pathlib import Path

from . import _core, library
from .errors import SpecError
from .io.documents import read_document, to_json

DEFAULT_INDICATORS = [
    "energy_pantograph_net_kwh", "energy_pantograph_consumed_kwh", "energy_pantograph_regenerated_kwh",
    "energy_wheel_traction_kwh", "energy_rheostat_kwh", "energy_auxiliary_kwh", "losses_total_kwh",
    "energy_unserved_kwh", "energy_storage_charged_kwh", "energy_storage_discharged_kwh", "soc_end", "wh_per_km",
    "wh_per_tkm", "duration_s", "distance_km", "peak_pantograph_power_kw", "energy_balance_residual",
]
DOCS = ("train", "topology", "track", "general_inputs", "topology_specification", "plan_options")


def load_sweep(path_or_dict) -> tuple[dict, str]:
    if isinstance(path_or_dict, dict):
        doc, src = copy.deepcopy(path_or_dict), "<sweep dict>"
    else:
        doc, src = read_document(Path(path_or_dict)), str(path_or_dict)
    issues = []
    for k in doc:
        if k not in ("name", "description", "base", "axes", "combine", "indicators", "chunk"):
            issues.append((src, k, "unknown field (known: name, base, axes, combine, indicators, chunk)"))
    axes = doc.get("axes") or []
    if not isinstance(axes, list) or not axes:
        issues.append((src, "axes", "give a list of axes, each with a path and values, a range or random"))
        axes = []
    for i, ax in enumerate(axes):
        p = f"axes[{i}]"
        if not isinstance(ax, dict) or "path" not in ax:
            issues.append((src, p, "an axis needs a path"))
            continue
        if str(ax["path"]).split(".")[0].split("[")[0] not in DOCS:
            issues.append((src, f"{p}.path", f"must start with one of {', '.join(DOCS)}"))
        kinds = [k for k in ("values", "range", "random") if k in ax]
        if len(kinds) != 1:
            issues.append((src, p, "give exactly one of values, range, random"))
    if doc.get("combine", "grid") not in ("grid", "zip"):
        issues.append((src, "combine", "grid or zip"))
    if issues:
        raise SpecError(issues)
    return doc, src


def axis_values(ax: dict, where: str) -> list:
    if "values" in ax:
        return list(ax["values"])
    if "range" in ax:
        r = ax["range"]
        try:
            start, stop, step = float(r["start"]), float(r["stop"]), float(r["step"])
        except (KeyError, TypeError, ValueError):
            raise SpecError([(where, "range", "needs numbers start, stop and step")]) from None
        if step <= 0:
            raise SpecError([(where, "range.step", "must be positive")])
        n = int(math.floor((stop - start) / step + 1e-9)) + 1
        return [round(start + i * step, 12) for i in range(n)]
    r = ax["random"]
    import numpy as np

    rng = np.random.default_rng(int(r.get("seed", 0)))
    return [float(x) for x in rng.uniform(float(r["low"]), float(r["high"]), int(r["n"]))]


def expand(sweep: dict, src: str) -> tuple[list[str], list[tuple]]:
    axes = sweep["axes"]
    names = [ax["path"] for ax in axes]
    values = [axis_values(ax, f"{src}: axes[{i}]") for i, ax in enumerate(axes)]
    if sweep.get("combine", "grid") == "zip":
        n = {len(v) for v in values}
        if len(n) != 1:
            raise SpecError([(src, "axes", f"zip needs axes of one length, found {sorted(n)}")])
        combos = list(zip(*values))
    else:
        combos = list(itertools.product(*values))
    return names, combos


_TOKEN = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def set_path(doc, path: str, value, where: str) -> None:
    """Sets `path` (dots and [index]) in a nested document; the last key may be new."""
    tokens = [(m.group(1), m.group(2)) for m in _TOKEN.finditer(path)]
    node = doc
    for i, (key, idx) in enumerate(tokens):
        last = i == len(tokens) - 1
        if idx is not None:
            j = int(idx)
            if not isinstance(node, list) or j >= len(node):
                raise SpecError([(where, path, f"no element [{j}] here")])
            if last:
                node[j] = value
            else:
                node = node[j]
        else:
            if not isinstance(node, dict):
                raise SpecError([(where, path, f"'{key}' is not a field here")])
            if last:
                node[key] = value
            else:
                if node.get(key) is None:
                    node[key] = {}
                node = node[key]


class _Docs:
    """Library documents read once per process, kept as the JSON text the core takes (the core sets
    the fields that axes change)."""

    def __init__(self):
        self.cache = {}

    def text(self, kind, value, default) -> str:
        from .planning import _track
        from .simulation import _load

        if isinstance(value, dict):
            return to_json(value)
        key = (kind, value if value is not None else default)
        if key not in self.cache:
            doc = _track(value)[0] if kind == "tracks" else _load(kind, value, default)[0]
            self.cache[key] = to_json(doc)
        return self.cache[key]


_DOCS = _Docs()
_PREPARED = {}
# the scenario-level part of variants (general inputs, topology specification, planner options),
# per distinct set of values of the axes that change it
_SCENARIOS = {}
_SCENARIOS_MAX = 10_000


def _scenario_part(base: dict, axes, where: str):
    """(general inputs, topology specification, options JSON, planner options JSON) of a variant."""
    from .scenario import load_scenario
    from .simulation import sim_options

    # keyed on the base's identity, which the entry holds on to (so that it cannot be reused)
    key = (id(base), tuple((p, json.dumps(v, sort_keys=True, default=str)) for p, v in axes))
    hit = _SCENARIOS.get(key)
    if hit is not None and hit[0] is base:
        return hit[1]
    scen = copy.deepcopy(base)
    for path, value in axes:
        if path.startswith("plan_options"):
            scen["general_inputs"]["plan_options"] = dict(scen["general_inputs"].get("plan_options") or {})
            set_path(scen["general_inputs"]["plan_options"], path[len("plan_options."):], value, where)
        else:
            set_path(scen, path, value, where)
    scen, _ = load_scenario(scen)
    g, t = scen["general_inputs"], scen["topology_specification"]
    opts = sim_options(g["season"], "none" if g["profile"] is None else "auto", g["partial_switch_off"],
                       g["load_distribution"], t["storage"], t["storage_control"], t["auxiliary_connection"])
    part = (g, t, to_json(opts), to_json({**(g["plan_options"] or {}), "mode": g["trajectory_mode"]}))
    if len(_SCENARIOS) >= _SCENARIOS_MAX:
        _SCENARIOS.clear()
    _SCENARIOS[key] = (base, part)
    return part


def _prepared(sweep: dict, src: str):
    """The base scenario and the expansion of a sweep, once per process."""
    key = json.dumps(sweep, sort_keys=True, default=str)
    if key not in _PREPARED:
        from .scenario import load_scenario

        base, _ = load_scenario(sweep.get("base"))
        _PREPARED[key] = (base, *expand(sweep, src))
    return _PREPARED[key]


def variant_docs(base: dict, names, combo, docs: _Docs, where: str) -> dict:
    """The documents of one variant, as the core's batch takes them: each document its base JSON
    text with the ``(path, JSON value)`` pairs its axes set (the core sets them), the options as
    text, and the profile's columns. What the axes do not change is made once per process and
    reused: the scenario part per distinct set of its axes' values, the documents as their text."""
    scen_axes, doc_axes = [], {}
    for path, value in zip(names, combo):
        head = path.split(".")[0].split("[")[0]
        if head in ("general_inputs", "topology_specification", "plan_options"):
            scen_axes.append((path, value))
        else:
            doc_axes.setdefault(head, []).append((path[len(head) + 1:], to_json(value)))
    g, _, opts_json, plan_json = _scenario_part(base, scen_axes, where)

    def doc(head, kind):
        return docs.text(*kind), doc_axes.get(head, [])

    v = {"train": doc("train", ("trains", g["train"], library.DEFAULT_TRAIN))}
    axes = dict(zip(names, combo))
    train_topology = axes["train.topology"] if "train.topology" in axes else _train_topology(v["train"][0])
    topo_name = g["topology"] or train_topology or library.DEFAULT_TOPOLOGY
    v["topology"] = doc("topology", ("topologies", topo_name, library.DEFAULT_TOPOLOGY))
    if g["profile"] is None:
        v["track"] = doc("track", ("tracks", g["track"], library.DEFAULT_TRACK))
        v["profile"] = None
    elif "track" in doc_axes:
        raise SpecError([(where, "track", "this scenario simulates a profile: there is no track to change")])
    else:
        v["track"] = None
        v["profile"] = _profile_bytes(g["profile"])
    v["options"], v["plan_options"] = opts_json, plan_json
    return v


_TRAIN_TOPOLOGY = {}


def _train_topology(train_text: str):
    """The topology a train names (its JSON text parsed once)."""
    if train_text not in _TRAIN_TOPOLOGY:
        _TRAIN_TOPOLOGY[train_text] = json.loads(train_text).get("topology")
    return _TRAIN_TOPOLOGY[train_text]


_PROFILES = {}


def _profile_bytes(profile):
    """The profile's columns as the core takes them, read once per process."""
    from .simulation import profile_columns, _profile

    if isinstance(profile, dict):
        return profile_columns(_profile(profile)[0])
    key = str(profile)
    if key not in _PROFILES:
        _PROFILES[key] = profile_columns(_profile(profile)[0])
    return _PROFILES[key]


def run_chunk(chunk_id: int, sweep: dict, src: str, ids, indicators, threads: int = 1) -> dict:
    """Runs one chunk in the core: its table as columns, a row per variant (an error row with its
    message when it fails). The variants are described here, so that workers share that work too."""
    batch, failed = describe_chunk(sweep, src, ids)
    return chunk_table(chunk_id, ids, failed, _core.batch(*batch, list(indicators), threads), indicators)


def describe_chunk(sweep: dict, src: str, ids):
    """The core's batch arguments for these variants (each distinct document once, as text; each
    variant as references to them with the fields its axes set), and the variants that failed here
    with their message."""
    base, names, combos = _prepared(sweep, src)
    texts, text_index, profiles, profile_index = [], {}, [], {}

    def text(t):
        i = text_index.get(t)
        if i is None:
            i = text_index[t] = len(texts)
            texts.append(t)
        return i

    def profile(p):
        i = profile_index.get(id(p))
        if i is None:
            i = profile_index[id(p)] = len(profiles)
            profiles.append(p)
        return i

    def ref(d):
        return text(d[0]), d[1]

    variants, failed = [], {}
    for vid in ids:
        try:
            v = variant_docs(base, names, combos[vid], _DOCS, f"{src}: variant {vid}")
        except SpecError as e:
            failed[vid] = str(e)
            continue
        variants.append((ref(v["train"]), ref(v["topology"]), None if v["track"] is None else ref(v["track"]),
                         None if v["profile"] is None else profile(v["profile"]),
                         (text(v["plan_options"]), []), (text(v["options"]), [])))
    return (texts, profiles, variants), failed


def chunk_table(chunk_id: int, ids, failed: dict, result, indicators) -> dict:
    """A chunk's table as columns, from the core's result for the variants not in `failed`."""
    import numpy as np

    errors, values, durations = result
    values = np.frombuffer(values, dtype="<f8").reshape(len(errors), len(indicators))
    n = len(ids)
    status, error = [], []
    table = np.full((n, len(indicators)), np.nan)
    plan = np.full(n, np.nan)
    k = 0
    for row, vid in enumerate(ids):
        if vid in failed:
            status.append("error")
            error.append(failed[vid])
            continue
        e = errors[k]
        status.append("ok" if e is None else "error")
        error.append("" if e is None else e)
        table[row] = values[k]
        if durations[k] is not None:
            plan[row] = durations[k]
        k += 1
    cols = {"variant": list(ids), "chunk": [chunk_id] * n, "status": status, "error": error}
    for j, name in enumerate(indicators):
        cols[name] = table[:, j]
    if any(d is not None for d in durations):
        cols["plan_duration_s"] = plan
    return cols


def _write_part(out: Path, chunk_id: int, columns: dict, names, combos_by_id) -> None:
    import pandas as pd

    from .report.writer import atomic

    df = pd.DataFrame(columns)
    for j, name in enumerate(names):
        df.insert(1 + j, name, [_plain(combos_by_id[v][j]) for v in df["variant"]])
    atomic(out / "parts" / f"part-{chunk_id:06d}.parquet", lambda p: df.to_parquet(p, index=False))


def _plain(v):
    return v if isinstance(v, (int, float, str, bool)) or v is None else json.dumps(v)


def run_sweep(sweep, out_dir, workers: int = 2, scheduler: str | None = None, in_process: bool = False,
              resume: bool = False, chunk: int | None = None, progress=None, on_chunk=None):
    """Runs a sweep into ``out_dir`` and returns the results table (a row per variant, in order).

    ``in_process``: in this process, `workers` threads; else on Dask: the cluster at ``scheduler``, or
    a local cluster of ``workers`` processes. ``on_chunk(chunk_id)`` is called after each chunk is
    written (a test hook)."""
    import pandas as pd

    doc, src = load_sweep(sweep)
    out = Path(out_dir)
    parts = out / "parts"
    if parts.exists() and any(parts.glob("part-*.parquet")) and not resume:
        raise SpecError([(str(out), "", "holds results of a sweep already: use --resume to go on, or another folder")])
    parts.mkdir(parents=True, exist_ok=True)
    base, names, combos = _prepared(doc, src)
    indicators = doc.get("indicators") or DEFAULT_INDICATORS
    size = int(chunk or doc.get("chunk") or 32)
    chunks = [list(range(i, min(i + size, len(combos)))) for i in range(0, len(combos), size)]
    done = {int(p.stem.split("-")[1]) for p in parts.glob("part-*.parquet")}
    todo = [c for c in range(len(chunks)) if c not in done]
    say = progress or (lambda msg: None)
    total = sum(len(chunks[c]) for c in todo)
    t0 = time.perf_counter()
    finished = 0

    def report(n):
        nonlocal finished
        finished += n
        el = time.perf_counter() - t0
        rate = finished / el if el > 0 else 0.0
        eta = (total - finished) / rate if rate > 0 else float("inf")
        say(f"{finished}/{total} variants, {rate:.0f}/s, ETA {eta:.0f} s")

    combos_by_id = dict(enumerate(combos))
    if in_process:
        # one thread runs the core (GIL released, `workers` threads) on one chunk while this one
        # describes the next and writes the last, so that the core does not wait for Python; parts
        # are written in order, by this thread only
        from concurrent.futures import ThreadPoolExecutor

        def finish(c, failed, fut):
            _write_part(out, c, chunk_table(c, chunks[c], failed, fut.result(), indicators), names, combos_by_id)
            report(len(chunks[c]))
            if on_chunk:
                on_chunk(c)

        with ThreadPoolExecutor(max_workers=1) as ex:
            pending = None  # (chunk, its failed variants, the core's future)
            try:
                for c in todo:
                    batch, failed = describe_chunk(doc, src, chunks[c])
                    done, pending = pending, (c, failed, ex.submit(_core.batch, *batch, list(indicators), max(1, workers)))
                    if done:
                        finish(*done)
                done, pending = pending, None
                if done:
                    finish(*done)
            finally:
                if pending:
                    pending[2].cancel()
    else:
        from distributed import Client, LocalCluster, as_completed

        cluster = None
        if scheduler:
            client = Client(scheduler)
        else:
            cluster = LocalCluster(n_workers=max(1, workers), threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        try:
            futures = {}
            for c in todo:
                futures[client.submit(run_chunk, c, doc, src, chunks[c], indicators, 1, pure=False, retries=3)] = c
            for fut in as_completed(list(futures)):
                c = futures[fut]
                cols = fut.result()
                _write_part(out, c, cols, names, combos_by_id)
                report(len(chunks[c]))
                if on_chunk:
                    on_chunk(c, client)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    table = pd.concat([pd.read_parquet(p) for p in sorted(parts.glob("part-*.parquet"))], ignore_index=True)
    table = table.sort_values("variant", kind="stable").reset_index(drop=True)
    from .report.writer import atomic

    atomic(out / "results.parquet", lambda p: table.to_parquet(p, index=False))
    atomic(out / "results.csv", lambda p: table.to_csv(p, index=False))
    return table


def plot_sweep(table, names, out_dir, indicators=("energy_pantograph_net_kwh", "wh_per_km")) -> list[Path]:
    """One PNG per numeric axis: the indicators against it (other axes as separate points)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from .report.writer import atomic

    files = []
    ok = table[table["status"] == "ok"]
    for name in names:
        x = pd.to_numeric(ok[name], errors="coerce")
        if x.isna().all():
            continue
        fig, axs = plt.subplots(1, len(indicators), figsize=(5 * len(indicators), 3.6), dpi=120)
        for ax, ind in zip(axs if len(indicators) > 1 else [axs], indicators):
            ax.plot(x, ok[ind], "o", ms=3)
            ax.set_xlabel(name)
            ax.set_ylabel(ind)
            ax.grid(alpha=0.3)
        fig.tight_layout()
        safe = re.sub(r"[^A-Za-z0-9_.-]", "_", name)
        files.append(atomic(Path(out_dir) / f"sweep_{safe}.png", lambda p: fig.savefig(p, format="png")))
        plt.close(fig)
    return files
