"""What a run gives: the simulation's time series and summary, the plan's steps and sections, and
the inputs as used. Units are in the column and key names; power and energy are positive toward the
wheel (drawn from the catenary, delivered as traction) and negative back toward the supply."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np
import pandas as pd

#: the codes of a planned step's driving regime (railwatt_core::planner::section::Drive)
DRIVES = ("standstill", "accelerate", "cruise", "coast", "brake")

#: a table as the core returns it: column names and one block of little-endian float64, column after column
CoreTable = tuple[list[str], bytes]


@dataclass
class Inputs:
    """The inputs of a run as used (train, topology and options after every change), and where
    each came from (``sources``: document -> file or description)."""

    train: dict[str, Any]
    topology: dict[str, Any]
    profile: dict[str, Any]
    options: dict[str, Any]
    sources: dict[str, str] = field(default_factory=dict)


@dataclass
class SimulationResult:
    """``timeseries``: a row per time step, a column per signal (``time_s``, ``speed_kmh``,
    ``pantograph_kw`` drawn positive and regenerated negative, one ``*_loss_kw`` per block...).
    ``summary``: totals in kWh and indicators (``energy_pantograph_net_kwh``, ``losses_kwh`` per
    block, ``wh_per_km``, ``warnings``...), as a dict. ``timeseries`` is empty when the run was
    made with ``timeseries=False``."""

    timeseries: pd.DataFrame
    summary: dict[str, Any]
    inputs: Inputs


@dataclass
class PlanResult:
    """``steps``: the constant-acceleration steps (``time_s``, ``position_m``, speeds in m/s and
    km/h, ``acceleration_mps2``, ``drive``, track attributes). ``sections``: scheduled against
    achieved running time per section, s, with the traction energy at the wheel, kWh. ``summary``:
    ``duration_s``, ``distance_km``, ``energy_wheel_traction_kwh``, ``sections``, ``warnings``.
    ``samples``: the trajectory every ``sample_s`` seconds (the manual's Table 2, with the track's
    gradient, curve, tunnel, neutral-section and electrification flags: a profile the simulation
    reads back), when asked for."""

    steps: pd.DataFrame
    sections: pd.DataFrame
    summary: dict[str, Any]
    samples: Optional[pd.DataFrame] = None


@dataclass
class RunResult:
    """A complete run: the plan (None when a profile was simulated as given) and its simulation."""

    plan: Optional[PlanResult]
    simulation: SimulationResult


def table(names: list[str], data: bytes, drive_col: str | None = None) -> pd.DataFrame:
    """A DataFrame over the core's block of columns, without a copy (empty without columns)."""
    if not names:
        empty: pd.DataFrame = pd.DataFrame()
        return empty
    block = np.frombuffer(data, dtype="<f8").reshape(len(names), -1)
    df: pd.DataFrame = pd.DataFrame(block.T, columns=names, copy=False)
    if drive_col and drive_col in df:
        codes = df[drive_col].to_numpy().astype(int)
        df[drive_col] = pd.Categorical.from_codes(codes, categories=list(DRIVES))  # type: ignore[call-overload]
    return df


def plan_result(
    steps: CoreTable, summary_json: str, samples: CoreTable | None = None, warnings: list[str] | None = None
) -> PlanResult:
    """A plan from the core's steps, summary and samples."""
    summary = json.loads(summary_json)
    summary["warnings"] = list(warnings or [])
    st = table(*steps, drive_col="drive")
    st["speed_start_kmh"] = st["speed_start_mps"] * 3.6
    st["speed_end_kmh"] = st["speed_end_mps"] * 3.6
    sm = None
    if samples is not None:
        sm = table(*samples, drive_col="drive")
        sm.insert(3, "speed_kmh", sm["speed_mps"] * 3.6)
    return PlanResult(st, pd.DataFrame(summary["sections"]), summary, sm)


def derived_figures(summary: dict[str, Any]) -> dict[str, Any]:
    """Figures the reports and comparisons add to a run's summary, from it: ``regenerated_share``,
    the energy fed back at the pantograph over the energy drawn there."""
    drawn = summary["energy_pantograph_consumed_kwh"]
    return {"regenerated_share": summary["energy_pantograph_regenerated_kwh"] / drawn if drawn > 0 else 0.0}
