"""The Summary and Sections tables and the energy flows, computed from a simulation result.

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
    e = {
        "distance_km": ts["distance_m"].to_numpy() / 1e3,
        "duration_s": ts["duration_s"].to_numpy(),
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


def stations(track: dict[str, Any] | None) -> list[tuple[float, str]]:
    """The stations of a track: (km, name)."""
    rows = (track or {}).get("rows") or []
    return [(r["distance_km"], str(r["stop"]).strip()) for r in rows if r.get("stop") and str(r["stop"]).strip()]


def energy_flows(summary: dict[str, Any]) -> list[tuple[str, str, float]]:
    """The energy flows (source, target, kWh) from the catenary and the braking wheel, through the
    chain, to the wheel, the losses of every block, the auxiliaries, the rheostat, the storage and
    back to the catenary. Inflows equal outflows; catenary in minus back to the catenary is the net
    pantograph energy."""
    s = summary
    hub = "traction chain"
    flows = [
        ("catenary", hub, s["energy_pantograph_consumed_kwh"]),
        ("electrodynamic braking", hub, s["energy_electrodynamic_brake_kwh"]),
        ("storage (discharge)", hub, s["energy_storage_discharged_kwh"]),
        ("unserved demand", hub, s["energy_unserved_kwh"]),
        (hub, "wheel (traction)", s["energy_wheel_traction_kwh"]),
        (hub, "auxiliaries", s["energy_auxiliary_kwh"]),
        (hub, "rheostat", s["energy_rheostat_kwh"]),
        (hub, "storage (charge)", s["energy_storage_charged_kwh"]),
        (hub, "back to the catenary", s["energy_pantograph_regenerated_kwh"]),
    ]
    flows += [(hub, f"losses: {k}", v) for k, v in sorted(s["losses_kwh"].items(), key=lambda kv: -kv[1])]
    return [f for f in flows if f[2] > 0]


def summary_table(result: SimulationResult, plan: PlanResult | None = None) -> pd.DataFrame:
    """The Summary sheet: quantity, value, unit."""
    s = result.summary
    rows = []

    def add(name: str, value: Any, unit: str = "") -> None:
        rows.append((name, value, unit))

    add("train", s["train"])
    add("topology", s["topology"])
    add("season", s["season"])
    add("distance", s["distance_km"], "km")
    add("running time", s["duration_s"], "s")
    if plan is not None:
        sched = float(plan.sections["scheduled_s"].sum())
        ach = float(plan.sections["achieved_s"].sum())
        add("scheduled running time (sum of sections)", sched, "s")
        add("deviation from the timetable", ach - sched, "s")
    for k, v in s.items():
        if k.startswith("energy_") or k in (
            "losses_total_kwh",
            "traction_losses_kwh",
            "traction_losses_all_on_kwh",
            "traction_loss_saving_kwh",
            "storage_losses_kwh",
        ):
            if v is None:
                continue
            add(k[:-4].replace("_", " ") if k.endswith("_kwh") else k, v, "kWh")
    for k, v in sorted(s["losses_kwh"].items()):
        add(f"losses {k}", v, "kWh")
    add("net consumption per km", s["wh_per_km"], "Wh/km")
    add("net consumption per tonne-km", s["wh_per_tkm"], "Wh/tkm")
    add("peak pantograph power", s["peak_pantograph_power_kw"], "kW")
    add("peak regenerated power", s["peak_regenerated_power_kw"], "kW")
    add("peak adhesion utilisation", s["max_adhesion_utilisation"], "")
    for k in ("soc_start", "soc_end", "soc_min"):
        if s.get(k) is not None:
            add(k.replace("_", " "), s[k], "")
    # EN 50591: traction (with the auxiliaries it needs) against comfort functions; the data gives the
    # comfort loads as the season's base auxiliary load, at the loads
    comfort = s["energy_auxiliary_base_kwh"]
    add("EN 50591 comfort functions (base auxiliary load, at the loads)", comfort, "kWh")
    net = s["energy_pantograph_net_corrected_kwh"]
    net = s["energy_pantograph_net_kwh"] if net is None else net
    add(
        "EN 50591 traction with its auxiliaries (net pantograph energy, storage brought back, less comfort)",
        net - comfort,
        "kWh",
    )
    add("energy balance residual (pantograph)", s["energy_balance_residual"], "")
    add("energy balance residual (vehicle)", s["vehicle_balance_residual"], "")
    for w in s["warnings"]:
        add("warning", w)
    table: pd.DataFrame = pd.DataFrame(rows, columns=["quantity", "value", "unit"])
    return table
