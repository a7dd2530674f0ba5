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

A path is that of ``--set``: it starts with the document it changes: ``train``, ``topology``,
``track`` (rows by index, ``track.rows[3].speed_limit_kmh``), ``options`` (any simulation option),
``plan_options`` (any planner option), or a scenario section (``general_inputs``,
``topology_specification``). An axis over ``general_inputs.train`` (``.topology``, ``.track``,
``.profile``) names the documents themselves: each train then runs with its own topology unless the
base scenario names one.

A sweep with ``kind: network`` varies a network scenario instead (see ``railwatt.network_sweep``):
the same axes, combinations, folders and resume, each variant a run of many trains on the network.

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
import time
from collections.abc import Sequence
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Optional

from . import _core, library
from . import case as _case
from .errors import SpecError, did_you_mean
from .io.atomic import atomic
from .io.documents import read_document, to_json
from .io.inputs import profile_columns
from .options import Override
from .scenario import Scenario, load_scenario

if TYPE_CHECKING:
    from concurrent.futures import Future

    import pandas as pd

#: the values of one variant, one per axis
Combo = tuple[Any, ...]
#: the core batch's texts, their sources, its profiles and its variants
BatchArgs = tuple[list[str], list[str], list[dict[str, bytes]], list[dict[str, Any]]]
#: what the core's batch gives: per variant its error, its indicators (float64 rows), its plan's time
BatchOut = tuple[list[Optional[str]], bytes, list[Optional[float]]]

DEFAULT_INDICATORS = [
    "energy_pantograph_net_kwh",
    "energy_pantograph_consumed_kwh",
    "energy_pantograph_regenerated_kwh",
    "energy_wheel_traction_kwh",
    "energy_rheostat_kwh",
    "energy_auxiliary_kwh",
    "losses_total_kwh",
    "energy_unserved_kwh",
    "energy_storage_charged_kwh",
    "energy_storage_discharged_kwh",
    "soc_end",
    "wh_per_km",
    "wh_per_tkm",
    "duration_s",
    "distance_km",
    "peak_pantograph_power_kw",
    "energy_balance_residual",
]


FIELDS = ("name", "description", "kind", "base", "axes", "combine", "indicators", "chunk")
#: what a sweep varies: a scenario of one train (``train``, the default) or a network scenario
KINDS = ("train", "network")
AXIS_FIELDS = ("path", "values", "range", "random")
#: the most variants a sweep runs without ``force``
MAX_VARIANTS = 10_000_000


def load_sweep(path_or_dict: str | Path | dict[str, Any], force: bool = False) -> tuple[dict[str, Any], str]:
    """A sweep file (or dict), checked in full before any variant runs: every field, every axis
    (its path, its values, range or random samples), the indicators and the number of variants
    (more than ``MAX_VARIANTS`` only with ``force``)."""
    if isinstance(path_or_dict, dict):
        doc, src = copy.deepcopy(path_or_dict), "<sweep dict>"
    else:
        doc, src = read_document(Path(path_or_dict)), str(path_or_dict)
    issues: list[tuple[str, str, str]] = []
    for k in doc:
        if k not in FIELDS:
            issues.append((src, k, f"unknown field (known: {', '.join(FIELDS)})"))
    for k in ("name", "description"):
        if k in doc and not isinstance(doc[k], str):
            issues.append((src, k, "expected text"))
    if "base" in doc and not isinstance(doc["base"], (str, dict)):
        issues.append((src, "base", "expected a scenario: a library name, a file or a mapping"))
    kind = doc.get("kind", "train")
    if kind not in KINDS:
        issues.append((src, "kind", f"{kind!r}: one of {', '.join(KINDS)}"))
    network = kind == "network"
    if network:
        from . import network_sweep
    axes = doc.get("axes")
    if not isinstance(axes, list) or not axes:
        issues.append((src, "axes", "give a list of axes, each with a path and values, a range or random"))
        axes = []
    counts = []
    for i, ax in enumerate(axes):
        p = f"axes[{i}]"
        if not isinstance(ax, dict) or "path" not in ax or not isinstance(ax["path"], str):
            issues.append((src, p, "an axis is a mapping with a path (text) and values, a range or random"))
            continue
        for k in ax:
            if k not in AXIS_FIELDS:
                issues.append((src, f"{p}.{k}", f"unknown field (known: {', '.join(AXIS_FIELDS)})"))
        path = ax["path"]
        if network:
            problem = network_sweep.path_problem(path)
            if problem:
                issues.append((src, f"{p}.path", problem))
        elif not _case.is_reference(path):
            try:
                _core.override_target(path)
            except _core.SpecError as e:
                issues.append((src, f"{p}.path", e.args[1][0][2]))
        kinds = [k for k in ("values", "range", "random") if k in ax]
        if len(kinds) != 1:
            issues.append((src, p, "give exactly one of values, range, random"))
            continue
        try:
            counts.append(axis_count(ax, f"{src}: {p}"))
        except SpecError as e:
            issues += e.issues
    if doc.get("combine", "grid") not in ("grid", "zip"):
        issues.append((src, "combine", "grid or zip"))
    chunk = doc.get("chunk")
    if chunk is not None and (not isinstance(chunk, int) or isinstance(chunk, bool) or not 1 <= chunk <= 100_000):
        issues.append((src, "chunk", f"{chunk!r}: a number of variants per task, 1 to 100000"))
    indicators = doc.get("indicators")
    if indicators is not None:
        known = list(network_sweep.INDICATORS) if network else _core.indicator_names()
        if not isinstance(indicators, list) or not indicators or not all(isinstance(x, str) for x in indicators):
            issues.append((src, "indicators", "expected a list of summary fields"))
        else:
            for j, name in enumerate(indicators):
                if name not in known:
                    hint = did_you_mean(name, known)
                    issues.append((src, f"indicators[{j}]", f"'{name}' is not a numeric field of the summary{hint}"))
    if counts and len(counts) == len(axes) and not issues:
        if doc.get("combine", "grid") == "zip" and len(set(counts)) != 1:
            issues.append((src, "axes", f"zip needs axes of one length, found {sorted(set(counts))}"))
        total = counts[0] if doc.get("combine", "grid") == "zip" else math.prod(counts)
        if total > MAX_VARIANTS and not force:
            issues.append((src, "axes", f"{total:,} variants: more than {MAX_VARIANTS:,} run only with --force"))
    if issues:
        raise SpecError(issues)
    return doc, src


def axis_count(ax: dict[str, Any], where: str) -> int:
    """The number of values of an axis, checked without making them."""
    if "values" in ax:
        v = ax["values"]
        if not isinstance(v, list) or not v:
            raise SpecError([(where, "values", "expected a list of at least one value")])
        return len(v)
    if "range" in ax:
        r = ax["range"]
        if not isinstance(r, dict) or set(r) - {"start", "stop", "step"}:
            raise SpecError([(where, "range", "expected {start, stop, step}")])
        try:
            start, stop, step = float(r["start"]), float(r["stop"]), float(r["step"])
        except (KeyError, TypeError, ValueError):
            raise SpecError([(where, "range", "needs numbers start, stop and step")]) from None
        if not all(map(math.isfinite, (start, stop, step))):
            raise SpecError([(where, "range", "start, stop and step must be finite numbers")])
        if step <= 0:
            raise SpecError([(where, "range.step", "must be positive")])
        if stop < start:
            raise SpecError([(where, "range.stop", f"{stop:g} is below the start {start:g}")])
        return int(math.floor((stop - start) / step + 1e-9)) + 1
    r = ax["random"]
    if not isinstance(r, dict) or set(r) - {"low", "high", "n", "seed"}:
        raise SpecError([(where, "random", "expected {low, high, n, seed}")])
    try:
        low, high, n = float(r["low"]), float(r["high"]), r["n"]
        seed = r.get("seed", 0)
    except (KeyError, TypeError, ValueError):
        raise SpecError([(where, "random", "needs numbers low and high and a count n")]) from None
    if not (math.isfinite(low) and math.isfinite(high)) or high < low:
        raise SpecError([(where, "random", "low and high must be finite, low at most high")])
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise SpecError([(where, "random.n", f"{n!r}: a whole number of samples, at least 1")])
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise SpecError([(where, "random.seed", f"{seed!r}: a whole number, at least 0")])
    return n


def axis_values(ax: dict[str, Any], where: str) -> list[Any]:
    """The values of one axis (checked by :func:`axis_count`): its list, its range or its seeded
    random samples."""
    n = axis_count(ax, where)
    if "values" in ax:
        return list(ax["values"])
    if "range" in ax:
        r = ax["range"]
        start, step = float(r["start"]), float(r["step"])
        return [round(start + i * step, 12) for i in range(n)]
    r = ax["random"]
    import numpy as np

    rng = np.random.default_rng(int(r.get("seed", 0)))
    return [float(x) for x in rng.uniform(float(r["low"]), float(r["high"]), n)]


def expand(sweep: dict[str, Any], src: str) -> tuple[list[str], list[Combo]]:
    """The axes' paths and every variant's values (a grid, or the axes side by side)."""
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


_PREPARED: dict[str, tuple[Scenario, list[str], list[Combo], list[Override]]] = {}
# the documents of a set of references, as texts with their sources, read once per process
_DOCUMENTS: dict[str, dict[str, tuple[str, str] | None]] = {}
_DOCUMENTS_MAX = 1_000
_PROFILES: dict[str, dict[str, bytes]] = {}


def _prepared(sweep: dict[str, Any], src: str) -> tuple[Scenario, list[str], list[Combo], list[Override]]:
    """The base scenario, the expansion of a sweep, and the base's overrides as the core takes them
    (values as JSON text), once per process."""
    key = json.dumps(sweep, sort_keys=True, default=str)
    if key not in _PREPARED:
        base = load_scenario(sweep.get("base"))
        names, combos = expand(sweep, src)
        _PREPARED[key] = (base, names, combos, [(p, to_json(v), o) for p, v, o in base.overrides])
    return _PREPARED[key]


def _documents(refs: dict[str, Any], own: Any) -> dict[str, tuple[str, str] | None]:
    """The texts (and sources) of a variant's documents, read through the one front door."""
    key = json.dumps([refs, own], sort_keys=True, default=str)
    hit = _DOCUMENTS.get(key)
    if hit is None:
        c = _case.read(refs, own)
        docs = {"train": c.train, "topology": c.topology, "train_topology": c.train_topology, "track": c.track}
        hit = {k: None if d is None else (to_json(d.doc), d.source) for k, d in docs.items()}
        if c.profile is not None:
            _PROFILES.setdefault(key, profile_columns(c.profile.doc, c.profile.source))
            hit["profile"] = (key, c.profile.source)
        else:
            hit["profile"] = None
        if len(_DOCUMENTS) >= _DOCUMENTS_MAX:
            _DOCUMENTS.clear()
        _DOCUMENTS[key] = hit
    return hit


def variant(
    base: Scenario, base_overrides: list[Override], names: list[str], combo: Combo, where: str
) -> dict[str, Any]:
    """One variant as the core's batch takes it: its documents (texts with their sources, a
    profile key) and its overrides (the base scenario's, then its axes', values as JSON text)."""
    axes = [(path, value, f"{where}: axes[{i}]") for i, (path, value) in enumerate(zip(names, combo))]
    refs, kept = _case.references(base.references, axes)
    if refs.get("track") is None and refs.get("profile") is None:
        refs["track"] = library.DEFAULT_TRACK
    docs = _documents(refs, _case.own_topology([*base.overrides, *kept]))
    try:
        axis_overrides = [(p, to_json(v), o) for p, v, o in kept]
    except (TypeError, ValueError) as e:
        raise SpecError([(where, "axes", f"a value a document cannot hold: {e}")]) from None
    return {"docs": docs, "overrides": [*base_overrides, *axis_overrides]}


def run_chunk(
    chunk_id: int, sweep: dict[str, Any], src: str, ids: list[int], indicators: list[str], threads: int = 1
) -> dict[str, Any]:
    """Runs one chunk in the core: its table as columns, a row per variant (an error row with its
    message when it fails). The variants are described here, so that workers share that work too."""
    batch, failed = describe_chunk(sweep, src, ids)
    return chunk_table(chunk_id, ids, failed, _core.batch(*batch, list(indicators), threads), indicators)


def describe_chunk(sweep: dict[str, Any], src: str, ids: list[int]) -> tuple[BatchArgs, dict[int, str]]:
    """The core's batch arguments for these variants (each distinct document once, as text with its
    source; each variant as references to them with the overrides its axes set), and the variants
    that failed here with their message."""
    base, names, combos, base_overrides = _prepared(sweep, src)
    texts: list[str] = []
    sources: list[str] = []
    text_index: dict[str, int] = {}
    profiles: list[dict[str, bytes]] = []
    profile_index: dict[str, int] = {}

    def text(d: tuple[str, str] | None) -> int | None:
        if d is None:
            return None
        i = text_index.get(d[0])
        if i is None:
            i = text_index[d[0]] = len(texts)
            texts.append(d[0])
            sources.append(d[1])
        return i

    def profile(d: tuple[str, str] | None) -> int | None:
        if d is None:
            return None
        i = profile_index.get(d[0])
        if i is None:
            i = profile_index[d[0]] = len(profiles)
            profiles.append(_PROFILES[d[0]])
        return i

    variants, failed = [], {}
    for vid in ids:
        try:
            v = variant(base, base_overrides, names, combos[vid], f"{src}: variant {vid}")
        except SpecError as e:
            failed[vid] = str(e)
            continue
        d = v["docs"]
        variants.append(
            {
                "train": text(d["train"]),
                "topology": text(d["topology"]),
                "train_topology": text(d["train_topology"]),
                "track": text(d["track"]),
                "profile": profile(d["profile"]),
                "options": None,
                "plan_options": None,
                "overrides": v["overrides"],
            }
        )
    return (texts, sources, profiles, variants), failed


def chunk_table(
    chunk_id: int, ids: list[int], failed: dict[int, str], result: BatchOut, indicators: list[str]
) -> dict[str, Any]:
    """A chunk's table as columns, from the core's result for the variants not in `failed`."""
    import numpy as np

    errors, data, durations = result
    values = np.frombuffer(data, dtype="<f8").reshape(len(errors), len(indicators))
    n = len(ids)
    status: list[str] = []
    error: list[str] = []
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
    cols: dict[str, Any] = {"variant": list(ids), "chunk": [chunk_id] * n, "status": status, "error": error}
    for j, name in enumerate(indicators):
        cols[name] = table[:, j]
    if any(d is not None for d in durations):
        cols["plan_duration_s"] = plan
    return cols


def fingerprint(sweep: dict[str, Any], base: Scenario, chunk: int, indicators: list[str]) -> str:
    """What the parts of a sweep depend on: its definition, its chunking and indicators, and the
    base scenario's documents as read."""
    import hashlib

    refs = dict(base.references)
    if refs.get("track") is None and refs.get("profile") is None:
        refs["track"] = library.DEFAULT_TRACK
    docs = _documents(refs, _case.own_topology(base.overrides))
    text = json.dumps(
        {"sweep": sweep, "chunk": chunk, "indicators": indicators, "base": base.overrides, "documents": docs},
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(text.encode()).hexdigest()


def _check_fingerprint(out: Path, print_: str) -> None:
    """Keeps the fingerprint in the folder; refuses to add parts to another sweep's."""
    f = out / "sweep.fingerprint"
    if f.exists():
        if f.read_text().strip() != print_:
            raise SpecError(
                [
                    (
                        str(out),
                        "",
                        "holds parts of another sweep (its definition or its inputs changed): "
                        "use another folder, or remove this one to start again",
                    )
                ]
            )
        return
    if (out / "parts").exists() and any((out / "parts").glob("part-*.parquet")):
        raise SpecError(
            [(str(out), "", "holds parts without a fingerprint: they cannot be checked; use another folder")]
        )
    atomic(f, lambda p: Path(p).write_text(print_ + "\n"))


def _write_part(
    out: Path, chunk_id: int, columns: dict[str, Any], names: list[str], combos_by_id: dict[int, Combo]
) -> None:
    import pandas as pd

    df = pd.DataFrame(columns)
    for j, name in enumerate(names):
        df.insert(1 + j, name, [_plain(combos_by_id[v][j]) for v in df["variant"]])
    atomic(out / "parts" / f"part-{chunk_id:06d}.parquet", lambda p: df.to_parquet(p, index=False))


def _plain(v: Any) -> Any:
    return v if isinstance(v, (int, float, str, bool)) or v is None else json.dumps(v)


def run_sweep(
    sweep: str | Path | dict[str, Any],
    out_dir: str | Path,
    workers: int = 2,
    scheduler: str | None = None,
    in_process: bool = False,
    resume: bool = False,
    chunk: int | None = None,
    progress: Callable[[str], None] | None = None,
    on_chunk: Callable[..., None] | None = None,
    force: bool = False,
) -> pd.DataFrame:
    """Runs a sweep into ``out_dir`` and returns the results table (a row per variant, in order).

    ``in_process``: in this process, `workers` threads; else on Dask: the cluster at ``scheduler``, or
    a local cluster of ``workers`` processes. ``on_chunk(chunk_id)`` is called after each chunk is
    written (a test hook). ``force``: run more than ``MAX_VARIANTS`` variants. The folder keeps a
    fingerprint of the sweep and its base documents: ``resume`` refuses parts written for another."""
    import pandas as pd

    from .extras import require

    doc, src = load_sweep(sweep, force=force)
    # before any variant: the parts are Parquet files
    require("pyarrow", "a sweep's results (Parquet parts)", extra="sweep")
    out = Path(out_dir)
    parts = out / "parts"
    if parts.exists() and any(parts.glob("part-*.parquet")) and not resume:
        raise SpecError([(str(out), "", "holds results of a sweep already: use --resume to go on, or another folder")])
    network = doc.get("kind", "train") == "network"
    if network:
        from . import network_sweep

        _, names, combos = network_sweep.prepared(doc, src)
        indicators = doc.get("indicators") or network_sweep.DEFAULT_INDICATORS
        # a network variant runs for seconds: one per task unless told
        size = int(chunk or doc.get("chunk") or 1)
        _check_fingerprint(out, network_sweep.fingerprint(doc, src, size, indicators))
        runner: Callable[..., dict[str, Any]] = network_sweep.run_chunk
    else:
        base, names, combos, _ = _prepared(doc, src)
        indicators = doc.get("indicators") or DEFAULT_INDICATORS
        size = int(chunk or doc.get("chunk") or 32)
        _check_fingerprint(out, fingerprint(doc, base, size, indicators))
        runner = run_chunk
    parts.mkdir(parents=True, exist_ok=True)
    chunks = [list(range(i, min(i + size, len(combos)))) for i in range(0, len(combos), size)]
    done = {int(p.stem.split("-")[1]) for p in parts.glob("part-*.parquet")}
    todo = [c for c in range(len(chunks)) if c not in done]
    say = progress or (lambda msg: None)
    total = sum(len(chunks[c]) for c in todo)
    t0 = time.perf_counter()
    finished = 0

    def report(n: int) -> None:
        nonlocal finished
        finished += n
        el = time.perf_counter() - t0
        rate = finished / el if el > 0 else 0.0
        eta = (total - finished) / rate if rate > 0 else float("inf")
        say(f"{finished}/{total} variants, {rate:.0f}/s, ETA {eta:.0f} s")

    combos_by_id = dict(enumerate(combos))
    if in_process and network:
        # each variant's run releases the GIL: `workers` threads run chunks side by side, and this
        # one writes each part as it comes
        from concurrent.futures import ThreadPoolExecutor, as_completed

        with ThreadPoolExecutor(max_workers=max(1, workers)) as ex:
            running = {ex.submit(runner, c, doc, src, chunks[c], indicators): c for c in todo}
            try:
                for fut in as_completed(running):
                    c = running[fut]
                    _write_part(out, c, fut.result(), names, combos_by_id)
                    report(len(chunks[c]))
                    if on_chunk:
                        on_chunk(c)
            finally:
                for fut in running:
                    fut.cancel()
    elif in_process:
        # one thread runs the core (GIL released, `workers` threads) on one chunk while this one
        # describes the next and writes the last, so that the core does not wait for Python; parts
        # are written in order, by this thread only
        from concurrent.futures import ThreadPoolExecutor

        def finish(c: int, failed: dict[int, str], fut: Future[BatchOut]) -> None:
            _write_part(out, c, chunk_table(c, chunks[c], failed, fut.result(), indicators), names, combos_by_id)
            report(len(chunks[c]))
            if on_chunk:
                on_chunk(c)

        with ThreadPoolExecutor(max_workers=1) as ex:
            pending: tuple[int, dict[int, str], Future[BatchOut]] | None = (
                None  # chunk, failed variants, the core's run
            )
            try:
                for c in todo:
                    batch, failed = describe_chunk(doc, src, chunks[c])
                    ready, pending = (
                        pending,
                        (c, failed, ex.submit(_core.batch, *batch, list(indicators), max(1, workers))),
                    )
                    if ready:
                        finish(*ready)
                ready, pending = pending, None
                if ready:
                    finish(*ready)
            finally:
                if pending:
                    pending[2].cancel()
    else:
        from .extras import require

        dist = require("distributed", "a sweep on Dask (or run it in this process: --in-process)")
        Client, LocalCluster, as_completed = dist.Client, dist.LocalCluster, dist.as_completed

        cluster = None
        if scheduler:
            client = Client(scheduler)
        else:
            cluster = LocalCluster(
                n_workers=max(1, workers), threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
            )
            client = Client(cluster)
        try:
            futures = {}
            for c in todo:
                futures[client.submit(runner, c, doc, src, chunks[c], indicators, 1, pure=False, retries=3)] = c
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
    table: pd.DataFrame = pd.concat(
        [pd.read_parquet(p) for p in sorted(parts.glob("part-*.parquet"))], ignore_index=True
    )
    table = table.sort_values("variant", kind="stable").reset_index(drop=True)
    atomic(out / "results.parquet", lambda p: table.to_parquet(p, index=False))
    atomic(out / "results.csv", lambda p: table.to_csv(p, index=False))
    return table


#: what a sweep's plots show unless its file names indicators
PLOTTED = {
    "train": ("energy_pantograph_net_kwh", "wh_per_km"),
    "network": ("energy_substations_kwh", "peak_power_15min_kw"),
}


def plotted(sweep: dict[str, Any]) -> Sequence[str]:
    """The indicators a sweep's plots show: those it names, else its kind's (the plots draw the
    first two)."""
    named: Sequence[str] = sweep.get("indicators") or PLOTTED[sweep.get("kind", "train")]
    return named


#: the most lines a sweep plot labels in a legend
LEGEND_MOST = 12


def plot_sweep(
    table: pd.DataFrame,
    names: list[str],
    out_dir: str | Path,
    indicators: Sequence[str] = ("energy_pantograph_net_kwh", "wh_per_km"),
) -> list[Path]:
    """One PNG per numeric axis: the indicators against it, one line per combination of the other
    axes, labelled with their values (without a legend past ``LEGEND_MOST`` lines)."""
    import pandas as pd

    from .extras import matplotlib_pyplot

    plt = matplotlib_pyplot("the sweep's plots", extra="sweep")

    files: list[Path] = []
    indicators = [i for i in indicators if i in table][:2]
    ok = table[table["status"] == "ok"]
    if not indicators:
        return files
    for name in names:
        x = pd.to_numeric(ok[name], errors="coerce")
        if x.isna().all():
            continue
        others = [n for n in names if n != name]
        groups = list(ok.groupby(others, sort=True, dropna=False)) if others else [((), ok)]
        fig, axs = plt.subplots(1, len(indicators), figsize=(5.5 * len(indicators), 3.8), dpi=120)
        for ax, ind in zip(axs if len(indicators) > 1 else [axs], indicators):
            for key, part in groups:
                values = key if isinstance(key, tuple) else (key,)
                label = ", ".join(f"{n} = {v}" for n, v in zip(others, values))
                order = x[part.index].sort_values().index
                ax.plot(x[order], part.loc[order, ind], "o-", ms=3, lw=1, label=label or None)
            ax.set_xlabel(name)
            ax.set_ylabel(ind)
            ax.grid(alpha=0.3)
            if others and len(groups) <= LEGEND_MOST:
                ax.legend(fontsize=7)
        fig.tight_layout()
        safe = re.sub(r"[^A-Za-z0-9_.-]", "_", name)
        files.append(atomic(Path(out_dir) / f"sweep_{safe}.png", partial(fig.savefig, format="png")))
        plt.close(fig)
    return files
