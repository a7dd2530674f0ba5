"""The Rust core (railwatt-core through thin PyO3 bindings): JSON text and float64 bytes in and out."""

from typing import Callable, Optional

__all__ = [
    "DOCUMENT_SCHEMA_KINDS",
    "GRAVITY_MPS2",
    "SimulationError",
    "SpecError",
    "__version__",
    "batch",
    "document_schema",
    "indicator_names",
    "load_flow",
    "network_run",
    "option_schemas",
    "output_schema",
    "override_target",
    "plan_case",
    "run_case",
    "signal_dictionary",
    "validate",
    "validate_case",
]

__version__: str
#: the document kinds whose schema the core derives (``document_schema``)
DOCUMENT_SCHEMA_KINDS: list[str]
#: the gravity the core computes with (weights, gradients, adhesion), m/s2
GRAVITY_MPS2: float

class SpecError(ValueError):
    """An input is invalid; ``args[1]`` lists (document, path, message)."""

class SimulationError(RuntimeError):
    """A valid input could not be simulated."""

#: a table: column names and one block of little-endian float64, column after column
_Table = tuple[list[str], bytes]

def run_case(
    case: str, profile: Optional[dict[str, bytes]] = None, record: bool = True
) -> tuple[Optional[_Table], Optional[str], list[str], bytes, str, str]:
    """run_case(case_json, profile=None, record=True) -> (steps, plan_summary_json, names, data, summary_json, used_json)"""

def plan_case(case: str, sample_s: Optional[float] = None) -> tuple[_Table, Optional[_Table], str, list[str]]:
    """plan_case(case_json, sample_s=None) -> (steps, samples, summary_json, warnings)"""

def validate_case(case: str, profile: Optional[dict[str, bytes]] = None) -> list[tuple[str, str, str]]:
    """validate_case(case_json, profile=None) -> [(document, path, message)]"""

def validate(kind: str, json: str, train: Optional[str] = None) -> list[tuple[str, str, str]]:
    """validate(kind, json, train_json=None) -> [(document, path, message)]"""

def load_flow(network: str, injections: list[tuple[str, float, float]]) -> str:
    """load_flow(network_json, [(track, position_km, power_kw)]) -> JSON text of the snapshot"""

def network_run(
    spec: str, progress: Optional[Callable[[int, int], object]] = None
) -> tuple[str, tuple[list[str], bytes], tuple[list[str], bytes], tuple[list[str], bytes]]:
    """network_run(spec_json, progress=None) -> (summary_json, network_table, trains_table,
    voltage_map_table); the progress callable gets (steps done, steps in all) now and then."""

def document_schema(kind: str) -> Optional[str]:
    """document_schema(kind) -> JSON text of the schema of a document kind (train, topology, track,
    network), or None when it has none."""

def output_schema(kind: str) -> Optional[str]:
    """output_schema(kind) -> JSON text of the schema of an output (summary, network_summary), with
    each key's meaning, or None."""

def signal_dictionary() -> list[tuple[str, str]]:
    """signal_dictionary() -> [(name template, meaning)]: every signal a run records; ``{block}``,
    ``{dc_link}``, ``{load}``, ``{storage}`` and ``{group}`` stand for ids of the chain."""

def option_schemas() -> str:
    """The JSON schemas of the simulation options (``options``) and of the planner options (``plan_options``)."""

def indicator_names() -> list[str]:
    """The summary fields a batch gives as numbers."""

def override_target(path: str) -> tuple[str, str]:
    """What an override path changes: (document, path within it)."""

def batch(
    texts: list[str],
    sources: list[str],
    profiles: list[dict[str, bytes]],
    variants: list[dict[str, object]],
    indicators: list[str],
    threads: int,
) -> tuple[list[Optional[str]], bytes, list[Optional[float]]]:
    """batch(texts, sources, profiles, variants, indicators, threads) -> (errors, values, plan_durations)"""
