"""The Python API: a run from what the user names (library names, files, dicts), with any option of
the simulation or the planner by its name (see :mod:`railwatt.options`) and any field of any
document changed by ``overrides`` (``"train.vehicle.mass_t=140"``, ``("general_inputs.season",
"winter")``). Every function builds one case and hands it to the core (:mod:`railwatt.case`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from . import case as _case
from . import library
from .io.inputs import load_profile as _load_profile
from .io.inputs import load_topology as _load_topology
from .io.inputs import load_track as _load_track
from .io.inputs import load_train as _load_train
from .options import Override
from .options import overrides as _option_overrides
from .results import PlanResult, RunResult, SimulationResult

if TYPE_CHECKING:
    from .comparison import Comparison

Sets = Sequence["str | Override | tuple[str, Any]"]


def _build(train: Any, topology: Any, track: Any, profile: Any, options: dict[str, Any], overrides: Sets) -> _case.Case:
    return _case.build(
        train=train,
        topology=topology,
        track=track,
        profile=profile,
        overrides=[*_option_overrides(options), *_case.parse_sets(overrides, origin="overrides")],
    )


def simulate(
    train: Any = None,
    profile: Any = None,
    topology: Any = None,
    *,
    overrides: Sets = (),
    timeseries: bool = True,
    **options: Any,
) -> SimulationResult:
    """Backward energy simulation of a speed profile through a train's traction chain.

    ``train``: library name, path or dict (default: the embedded regional EMU on 15 kV 16.7 Hz).
    ``profile``: library name, CSV/XLSX path, DataFrame or dict (default: the embedded example).
    ``topology``: ``T01``/``T02``/``T03``, a path or a dict (default: the train's own).
    ``options``: any simulation option by name: ``season`` (``summer``, ``winter``,
    ``autumn-spring``), ``smoothing`` (``auto``, ``none`` or a window in s), ``partial_switch_off``,
    ``load_distribution``, ``storage`` (``auto``, ``none``, ``battery``, ``dlc``, ``both``),
    ``storage_control`` or its fields (``charge_sustaining``, ``a_split``, ``t_split``,
    ``priority``, ``charge_target_soc``, ``charge_max_power_kw``), ``auxiliary_connection``.
    ``timeseries=False``: the summary only, no time series (for long profiles: a 10 M-step trace
    then needs a fraction of the memory)."""
    prof = profile if profile is not None else library.DEFAULT_PROFILE
    return _case.run(_build(train, topology, None, prof, options, overrides), timeseries).simulation


def plan(
    train: Any = None,
    track: Any = None,
    *,
    topology: Any = None,
    sample_s: float | None = None,
    overrides: Sets = (),
    **options: Any,
) -> PlanResult:
    """Plans a speed profile for ``track`` (library name, CSV/XLSX/YAML path or dict; default
    Regional 140) with ``train``. ``options``: any planner option by name (``mode``: ``all-out``,
    ``reduced-speed``, ``coasting`` (default) or ``energy-optimal``; ``objective``: ``wheel`` or
    ``pantograph``; ``total_time_s``; ``time_margin_percent``; ``max_step_m``...), and the
    simulation options the pantograph objective plans through. ``sample_s``: also sample the
    trajectory at this interval (``samples``)."""
    trk = track if track is not None else library.DEFAULT_TRACK
    return _case.plan(_build(train, topology, trk, None, options, overrides), sample_s)


def run(
    train: Any = None,
    track: Any = None,
    *,
    topology: Any = None,
    overrides: Sets = (),
    timeseries: bool = True,
    **options: Any,
) -> RunResult:
    """Plans ``track`` and simulates the planned trajectory through the train's traction chain.
    Without arguments: the embedded default train on Regional 140 in coasting mode. ``options``:
    those of :func:`plan` and :func:`simulate`; ``timeseries`` as there."""
    trk = track if track is not None else library.DEFAULT_TRACK
    return _case.run(_build(train, topology, trk, None, options, overrides), timeseries)


def compare(variants: Sequence[str | Path | Mapping[str, Any]]) -> Comparison:
    """Runs the variants and compares them with the first (the baseline). A variant is a scenario
    (library name or file) or a dict of what :func:`run` takes (``train``, ``track``, ``topology``,
    ``overrides``, any option by name), with an optional ``name`` (default: the scenario's name,
    else the train's, else ``variant N``). ``.to_dict()`` gives the deltas and the breakdown,
    ``.write(folder)`` the files."""
    from .comparison import run_variants
    from .scenario import load_scenario

    named = []
    for i, v in enumerate(variants):
        if isinstance(v, Mapping):
            kw = dict(v)
            name = str(kw.pop("name", None) or kw.get("train") or f"variant {i + 1}")
            sets = kw.pop("overrides", ())
            trk = kw.pop("track", None)
            args = (kw.pop("train", None), kw.pop("topology", None), trk if trk is not None else library.DEFAULT_TRACK)
            named.append((name, _build(*args, None, kw, sets)))
        else:
            scen = load_scenario(v)
            named.append((scen.name, scen.case()))
    return run_variants(named)


def load_train(train: Any = None) -> dict[str, Any]:
    """A train document from a library name, a path or a dict (efficiency workbooks read in)."""
    return _load_train(train).doc


def load_topology(topology: Any) -> dict[str, Any]:
    """A topology document from ``T01``/``T02``/``T03``, a path or a dict."""
    return _load_topology(topology).doc


def load_track(track: Any = None) -> dict[str, Any]:
    """A track document from a library name, a CSV/XLSX/YAML path or a dict."""
    return _load_track(track).doc


def load_profile(profile: Any = None) -> dict[str, Any]:
    """A profile (columns, speeds in m/s) from a library name, a CSV/XLSX path, a DataFrame or a dict."""
    return _load_profile(profile).doc
