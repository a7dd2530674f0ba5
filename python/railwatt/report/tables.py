"""The Summary and Sections tables, and what the reports draw, computed from a simulation result.

A section runs from the departure at one station to the departure at the next, so the dwell at a
station belongs to the section that arrives there; every step belongs to exactly one section and the
totals are the sums of the section rows.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from ..results import PlanResult, SimulationResult

import numpy as np
import pandas as pd

KWH = 1.0 / 3600.0


def _energy(ts: pd.DataFrame, col: str, sign: str | None = None) -> np.ndarray:
    """Energy of every step, kWh: of the power, of its positive part (``+``) or of its negative part (``-``)."""
    p = ts[col].to_numpy(dtype=float)
    if sign == "+":
        p = np.where(p > 0, p, 0.0)
    elif sign == "-":
        p = np.where(p < 0, -p, 0.0)
    return np.asarray(p * ts["duration_s"].to_numpy(dtype=float) * KWH, dtype=float)


def section_ids(ts: pd.DataFrame, plan: PlanResult | None = None) -> np.ndarray:
    """Section index of every step: with a plan, from where its sections end (a dwell belongs to
    the section it ends, and a stop without dwell still ends one); else from the standstills."""
    if plan is not None:
        ends = plan.sections["end_km"].to_numpy()[:-1] * 1e3
        step_end = ts["position_m"].to_numpy() + ts["distance_m"].to_numpy()
        return np.asarray(np.searchsorted(ends + 1e-3, step_end, side="left"))
    moving = (ts["speed_start_kmh"].to_numpy() > 0) | (ts["speed_end_kmh"].to_numpy() > 0)
    prev = np.concatenate(([False], moving[:-1]))
    departures = moving & ~prev
    return np.asarray(np.clip(np.cumsum(departures) - 1, 0, None))


def per_step_energies(ts: pd.DataFrame, storage_ids: Sequence[str] = ()) -> pd.DataFrame:
    """Energies of every step, kWh (the columns the Sections table sums)."""
    standing = (ts["speed_start_kmh"].to_numpy() == 0) & (ts["speed_end_kmh"].to_numpy() == 0)
    duration = ts["duration_s"].to_numpy()
    e = {
        "distance_km": ts["distance_m"].to_numpy() / 1e3,
        "duration_s": duration,
        "running_s": np.where(standing, 0.0, duration),
        "dwell_s": np.where(standing, duration, 0.0),
        "energy_pantograph_consumed_kwh": _energy(ts, "pantograph_kw", "+"),
        "energy_pantograph_regenerated_kwh": _energy(ts, "pantograph_kw", "-"),
        "energy_wheel_traction_kwh": _energy(ts, "power_wheel_kw", "+"),
        "energy_wheel_braking_kwh": _energy(ts, "power_wheel_kw", "-"),
        "energy_electrodynamic_brake_kwh": _energy(ts, "power_electrodynamic_kw", "-"),
        "energy_friction_brake_kwh": _energy(ts, "power_friction_brake_kw", "-"),
        "energy_rheostat_kwh": _energy(ts, "rheostat_kw"),
        "energy_auxiliary_kwh": _energy(ts, "auxiliary_kw"),
        "energy_unserved_kwh": _energy(ts, "unserved_kw"),
    }
    e["energy_pantograph_net_kwh"] = e["energy_pantograph_consumed_kwh"] - e["energy_pantograph_regenerated_kwh"]
    losses = [c for c in ts.columns if c.endswith("_loss_kw") and not c.endswith("_internal_loss_kw")]
    e["losses_kwh"] = sum((_energy(ts, c) for c in losses), np.zeros(len(ts)))
    for c in losses:
        e[f"loss_{c[: -len('_loss_kw')]}_kwh"] = _energy(ts, c)
    storage = [f"{i}_power_kw" for i in storage_ids]
    if storage:
        e["energy_storage_charged_kwh"] = sum((_energy(ts, c, "+") for c in storage), np.zeros(len(ts)))
        e["energy_storage_discharged_kwh"] = sum((_energy(ts, c, "-") for c in storage), np.zeros(len(ts)))
    out: pd.DataFrame = pd.DataFrame(e)
    return out


def section_table(result: SimulationResult, plan: PlanResult | None = None) -> pd.DataFrame:
    """One row per station-to-station section, and indicators; with a plan, the station names and
    the scheduled against achieved running times."""
    ts = result.timeseries
    e = per_step_energies(ts, [u["id"] for u in result.summary["storage"]])
    ids = section_ids(ts, plan)
    rows = e.groupby(ids).sum()
    first = pd.Series(ts["position_m"].to_numpy()).groupby(ids).first() / 1e3
    rows.insert(0, "start_km", first.to_numpy())
    peak = pd.Series(ts["pantograph_kw"].to_numpy()).groupby(ids).max()
    rows["peak_pantograph_power_kw"] = peak.to_numpy()
    rows["wh_per_km"] = np.where(
        rows["distance_km"] > 0, rows["energy_pantograph_net_kwh"] * 1e3 / rows["distance_km"], 0.0
    )
    names = [f"section {i + 1}" for i in range(len(rows))]
    rows.insert(0, "section", names)
    if plan is not None:
        s = plan.sections
        rows.insert(1, "from", s["from"].to_numpy())
        rows.insert(2, "to", s["to"].to_numpy())
        rows["scheduled_s"] = s["scheduled_s"].to_numpy()
        rows["achieved_s"] = s["achieved_s"].to_numpy()
        rows["deviation_s"] = rows["achieved_s"] - rows["scheduled_s"]
        rows["mode"] = s["mode"].to_numpy()
        rows["section"] = [f"{a} - {b}" for a, b in zip(s["from"], s["to"])]
    table: pd.DataFrame = rows.reset_index(drop=True)
    return table


def planned_track(result: SimulationResult) -> dict[str, Any] | None:
    """The track a run was planned on (None for a given profile)."""
    profile = result.inputs.profile
    track = profile.get("track") if isinstance(profile, dict) else None
    return track if isinstance(track, dict) else None


def speed_limit_trace(track: dict[str, Any] | None) -> tuple[list[float], list[float]]:
    """The speed limit as steps over position: (km, km/h) pairs, each row's limit to the next."""
    rows = (track or {}).get("rows") or []
    xs, ys = [], []
    for a, b in zip(rows, rows[1:]):
        xs += [a["distance_km"], b["distance_km"]]
        ys += [a["speed_limit_kmh"]] * 2
    return xs, ys


def height_profile(ts: pd.DataFrame) -> tuple[list[float], list[float]]:
    """The height over position that the run's gradients give, from 0 at its start: (km, m) at the
    steps' ends (gradient in per mille of height per track length)."""
    dh = ts["gradient_permille"].to_numpy(dtype=float) / 1e3 * ts["distance_m"].to_numpy(dtype=float)
    km = np.concatenate(([ts["position_m"].iloc[0]], ts["position_m"].to_numpy() + ts["distance_m"].to_numpy())) / 1e3
    return km.tolist(), np.concatenate(([0.0], np.cumsum(dh))).tolist()


def unpowered_stretches(ts: pd.DataFrame) -> list[tuple[float, float, str]]:
    """The stretches the train passes without power from the catenary: (start km, end km, what),
    ``what`` "neutral section" or "off the wire"."""
    start = ts["position_m"].to_numpy(dtype=float) / 1e3
    end = start + ts["distance_m"].to_numpy(dtype=float) / 1e3
    out: list[tuple[float, float, str]] = []
    kinds = [("neutral section", ts["neutral_section"].to_numpy() > 0)]
    if "electrified" in ts:
        kinds.append(("off the wire", ts["electrified"].to_numpy() == 0))
    for what, flag in kinds:
        moving = flag & (end > start)
        edges = np.flatnonzero(np.diff(np.concatenate(([0], moving.astype(int), [0]))))
        for a, b in zip(edges[::2], edges[1::2]):
            out.append((float(start[a]), float(end[b - 1]), what))
    return out


def stations(track: dict[str, Any] | None) -> list[tuple[float, str]]:
    """The stations of a track: (km, name)."""
    rows = (track or {}).get("rows") or []
    return [(r["distance_km"], str(r["stop"]).strip()) for r in rows if r.get("stop") and str(r["stop"]).strip()]


#: the Summary's figures, in order (each once); ``None`` values are left out
SUMMARY_KEYS = (
    "distance_km",
    "duration_s",
    "energy_pantograph_net_kwh",
    "energy_pantograph_net_corrected_kwh",
    "energy_storage_change_kwh",
    "energy_pantograph_consumed_kwh",
    "energy_pantograph_regenerated_kwh",
    "regenerated_share",
    "energy_wheel_traction_kwh",
    "energy_wheel_braking_kwh",
    "energy_electrodynamic_brake_kwh",
    "energy_friction_brake_kwh",
    "energy_rheostat_kwh",
    "energy_auxiliary_kwh",
    "energy_auxiliary_base_kwh",
    "energy_cooling_kwh",
    "energy_onboard_battery_kwh",
    "energy_unserved_kwh",
    "energy_unserved_unelectrified_kwh",
    "energy_storage_charged_kwh",
    "energy_storage_discharged_kwh",
    "storage_losses_kwh",
    "losses_total_kwh",
    "traction_losses_kwh",
    "traction_losses_all_on_kwh",
    "traction_loss_saving_kwh",
    "wh_per_km",
    "wh_per_tkm",
    "peak_pantograph_power_kw",
    "peak_regenerated_power_kw",
    "max_adhesion_utilisation",
    "soc_start",
    "soc_end",
    "soc_min",
    "energy_balance_residual",
    "vehicle_balance_residual",
)


def summary_table(result: SimulationResult, plan: PlanResult | None = None) -> pd.DataFrame:
    """The Summary: quantity, value, unit, each figure once, labelled from the label table; the
    key of each row in ``key``."""
    from ..labels import label, unit
    from ..results import derived_figures

    s = {**result.summary, **derived_figures(result.summary)}
    rows = []

    def add(key: str, name: str, value: Any, u: str) -> None:
        rows.append((name, value, u, key))

    for k in ("train", "topology", "season"):
        add(k, label(k), s[k], "")
    if plan is not None:
        add("mode", label("mode"), plan.summary["mode"], "")
    for k in SUMMARY_KEYS:
        if s.get(k) is None:
            continue
        if k == "regenerated_share":
            add(k, label(k), 100.0 * s[k], "%")
        else:
            add(k, label(k), s[k], unit(k))
        if k == "duration_s" and plan is not None:
            sched = float(plan.sections["scheduled_s"].sum())
            ach = float(plan.sections["achieved_s"].sum())
            add("scheduled_s", label("scheduled_s") + " (sum of sections)", sched, "s")
            add("achieved_s", label("achieved_s") + " (sum of sections)", ach, "s")
            add("deviation_s", label("deviation_s"), ach - sched, "s")
        if k == "losses_total_kwh":
            for b, v in sorted(s["losses_kwh"].items()):
                add(f"losses_kwh.{b}", label(f"loss_{b}_kwh"), v, "kWh")
    # EN 50591: traction (with the auxiliaries it needs) against comfort functions; the data gives the
    # comfort loads as the season's base auxiliary load, at the loads
    comfort = s["energy_auxiliary_base_kwh"]
    add("en50591_comfort_kwh", "EN 50591 comfort functions (base auxiliary load, at the loads)", comfort, "kWh")
    net = s["energy_pantograph_net_corrected_kwh"]
    net = s["energy_pantograph_net_kwh"] if net is None else net
    add(
        "en50591_traction_kwh",
        "EN 50591 traction with its auxiliaries (net energy, storage brought back, less comfort)",
        net - comfort,
        "kWh",
    )
    for w in s["warnings"]:
        add("warnings", label("warnings"), w, "")
    table: pd.DataFrame = pd.DataFrame(rows, columns=["quantity", "value", "unit", "key"])
    return table


#: flags held from the step an interval starts in (the motion's signals are integrated, states of
#: charge interpolated; every other signal is a rate given as the interval's mean)
_HELD = ("tunnel", "neutral_section", "electrified", "active_motors", "gradient_permille", "curve_radius_m")


def _held(col: str) -> bool:
    return col in _HELD or col.endswith("_limit")


def _state(col: str) -> bool:
    return col.endswith("_soc") or col.endswith("_soc_by_energy")


def on_time_grid(ts: pd.DataFrame, step_s: float) -> pd.DataFrame:
    """The time series on a grid of ``step_s`` seconds from its start (the original tool's 1 s
    layout), exactly: the steps have constant acceleration and constant powers, so positions and
    speeds are those at the instants, every rate is its mean over the interval (energies are kept
    to rounding; ``speed_kmh`` is the interval's mean speed, as it is a step's), flags are those of
    the step each interval starts in, and states of charge are interpolated between the steps'
    ends. The last interval ends with the run."""
    t0 = ts["time_s"].to_numpy(dtype=float)
    dur = ts["duration_s"].to_numpy(dtype=float)
    bounds = np.concatenate((t0, [t0[-1] + dur[-1]]))
    grid = np.arange(bounds[0], bounds[-1], step_s)
    ends = np.concatenate((grid[1:], [bounds[-1]]))
    # the step each instant falls in, and the time into it
    i = np.clip(np.searchsorted(t0, grid, side="right") - 1, 0, len(t0) - 1)
    a = ts["acceleration_mps2"].to_numpy(dtype=float)
    v0 = ts["speed_start_kmh"].to_numpy(dtype=float) / 3.6
    x0 = ts["position_m"].to_numpy(dtype=float)

    def at(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        j = np.clip(np.searchsorted(t0, t, side="right") - 1, 0, len(t0) - 1)
        s = np.minimum(t - t0[j], dur[j])
        return x0[j] + v0[j] * s + 0.5 * a[j] * s * s, v0[j] + a[j] * s

    x_start, v_start = at(grid)
    x_end, v_end = at(ends)
    out: dict[str, np.ndarray] = {
        "time_s": grid,
        "duration_s": ends - grid,
        "position_m": x_start,
        "distance_m": x_end - x_start,
        "speed_start_kmh": v_start * 3.6,
        "speed_end_kmh": v_end * 3.6,
        "speed_kmh": (x_end - x_start) / (ends - grid) * 3.6,  # the interval's mean, as a step's
    }
    for col in ts.columns:
        if col in out:
            continue
        y = ts[col].to_numpy(dtype=float)
        if _held(col):
            out[col] = y[i]
        elif _state(col):
            # a state at each step's end: at the run's start, the first step's (no earlier one)
            out[col] = np.interp(grid, bounds, np.concatenate(([y[0]], y)))
        else:
            # the cumulative integral is linear within a step: its values at the grid's instants
            cum = np.concatenate(([0.0], np.cumsum(y * dur)))
            out[col] = np.diff(np.interp(np.concatenate((grid, [bounds[-1]])), bounds, cum)) / (ends - grid)
    grid_ts: pd.DataFrame = pd.DataFrame({c: out[c] for c in ts.columns})
    return grid_ts
