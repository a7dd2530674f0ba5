"""A self-contained HTML report: plotly.js is embedded, nothing is fetched when it is opened."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

    from ..results import PlanResult, SimulationResult

import html as _html

from .tables import energy_flows, planned_track, speed_limit_trace


def figures(result: SimulationResult, plan: PlanResult | None = None) -> list[tuple[str, Any]]:
    from ..extras import require

    go = require("plotly.graph_objects", "the HTML report")
    ts = result.timeseries
    s = result.summary
    figs = []
    f = go.Figure()
    f.add_scatter(x=ts["position_m"] / 1e3, y=ts["speed_kmh"], name="speed", mode="lines")
    xs, ys = speed_limit_trace(planned_track(result))
    if xs:
        f.add_scatter(x=xs, y=ys, name="speed limit", mode="lines", line={"dash": "dash"})
    f.update_layout(title="Speed over position", xaxis_title="position [km]", yaxis_title="speed [km/h]")
    figs.append(("speed", f))
    f = go.Figure()
    for c, name in (
        ("pantograph_kw", "pantograph"),
        ("power_wheel_kw", "wheel"),
        ("auxiliary_kw", "auxiliaries"),
        ("rheostat_kw", "rheostat"),
    ):
        f.add_scatter(x=ts["time_s"], y=ts[c], name=name, mode="lines", line={"shape": "hv"})
    for u in s["storage"]:
        f.add_scatter(
            x=ts["time_s"],
            y=ts[f"{u['id']}_power_kw"],
            name=f"{u['id']} (+ charging)",
            mode="lines",
            line={"shape": "hv"},
        )
    f.update_layout(title="Power flows over time", xaxis_title="time [s]", yaxis_title="power [kW]")
    figs.append(("power", f))
    title = f"Energy flows, kWh (net at the pantograph {s['energy_pantograph_net_kwh']:.1f} kWh)"
    figs.append(("sankey", sankey_figure(energy_flows(s), title)))
    if s["storage"]:
        f = go.Figure()
        for u in s["storage"]:
            f.add_scatter(x=ts["time_s"], y=ts[f"{u['id']}_soc"], name=u["id"], mode="lines")
        f.update_layout(title="State of charge", xaxis_title="time [s]", yaxis_title="SoC [-]")
        figs.append(("soc", f))
    return figs


def sankey_figure(flows: list[tuple[str, str, float]], title: str, digits: int = 2) -> Any:
    """A Sankey diagram of (source, target, kWh) flows, its nodes in the order they first appear."""
    from ..extras import require

    go = require("plotly.graph_objects", "the HTML report")
    labels: list[str] = []
    for a, b, _ in flows:
        for x in (a, b):
            if x not in labels:
                labels.append(x)
    f = go.Figure(
        go.Sankey(
            valueformat=f".{digits}f",
            valuesuffix=" kWh",
            node={"label": labels, "pad": 18},
            link={
                "source": [labels.index(a) for a, _, _ in flows],
                "target": [labels.index(b) for _, b, _ in flows],
                "value": [v for _, _, v in flows],
            },
        )
    )
    f.update_layout(title=title)
    return f


def write_html(path: str, result: SimulationResult, plan: PlanResult | None, sections: pd.DataFrame) -> None:
    s = result.summary
    parts = []
    for i, (name, fig) in enumerate(figures(result, plan)):
        parts.append(f'<section id="{name}">' + fig.to_html(full_html=False, include_plotlyjs=(i == 0)) + "</section>")
    key = [
        "distance_km",
        "duration_s",
        "energy_pantograph_net_kwh",
        "energy_pantograph_net_corrected_kwh",
        "energy_storage_change_kwh",
        "energy_pantograph_consumed_kwh",
        "energy_pantograph_regenerated_kwh",
        "energy_wheel_traction_kwh",
        "energy_auxiliary_kwh",
        "losses_total_kwh",
        "energy_rheostat_kwh",
        "energy_friction_brake_kwh",
        "energy_unserved_kwh",
        "wh_per_km",
    ]
    facts = "".join(f"<tr><th>{_html.escape(k)}</th><td>{s[k]:.3f}</td></tr>" for k in key if s[k] is not None)
    table = sections.to_html(index=False, float_format=lambda x: f"{x:.3f}", classes="sections", border=0)
    warn = "".join(f"<li>{_html.escape(w)}</li>" for w in s["warnings"])
    src = result.inputs.sources
    used = [
        ("train", f"{s['train']} ({src.get('train', '')})"),
        ("topology", f"{s['topology']} ({src.get('topology', '')})"),
        ("track or profile", src.get("profile", "")),
        ("season", s["season"]),
        ("trajectory mode", plan.summary["mode"] if plan is not None else "the profile as given"),
    ]
    inputs = "".join(f"<tr><th>{_html.escape(k)}</th><td>{_html.escape(str(v))}</td></tr>" for k, v in used)
    title = _html.escape(f"railwatt: {s['train']} ({s['topology']}, {s['season']})")
    doc = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1400px}} table{{border-collapse:collapse}}
th,td{{padding:2px 8px;text-align:right;border-bottom:1px solid #ddd}} table.sections{{font-size:12px}}</style>
</head><body>
<h1>{title}</h1>
<h2>Inputs</h2>
<table class="inputs">{inputs}</table>
{'<ul class="warnings">' + warn + "</ul>" if warn else ""}
<h2>Summary</h2>
<table class="summary">{facts}</table>
{"".join(parts)}
<h2>Sections</h2>
{table}
</body></html>
"""
    with open(path, "w", encoding="utf-8") as f:
        f.write(doc)
