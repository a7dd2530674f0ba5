"""A self-contained HTML report of a run (plotly.js embedded, nothing fetched when it is opened):
headline cards, the inputs, the speed over the line with its limit, stations, height profile and
the stretches without power, the power over time, the state of charge, the energy flows along the
chain in traction and in braking, the summary and the sections. Every header and label comes from
the label table (``railwatt.labels``)."""

from __future__ import annotations

import datetime
import html as _html
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..labels import label, unit
from .flows import PHASES, chain_flows, node_label
from .tables import height_profile, planned_track, speed_limit_trace, stations, unpowered_stretches

if TYPE_CHECKING:
    import pandas as pd

    from ..results import PlanResult, SimulationResult

#: the Sections table in three tables that fit a page, each in groups of columns:
#: (title, [(group, [columns])])
SECTION_TABLES: tuple[tuple[str, tuple[tuple[str, tuple[str, ...]], ...]], ...] = (
    (
        "Running times",
        (
            ("Section", ("section", "start_km", "distance_km")),
            ("Time", ("running_s", "dwell_s", "scheduled_s", "achieved_s", "deviation_s", "mode")),
        ),
    ),
    (
        "Energy",
        (
            ("Section", ("section",)),
            (
                "At the pantograph",
                (
                    "energy_pantograph_consumed_kwh",
                    "energy_pantograph_regenerated_kwh",
                    "energy_pantograph_net_kwh",
                    "wh_per_km",
                    "peak_pantograph_power_kw",
                ),
            ),
            (
                "At the wheel",
                ("energy_wheel_traction_kwh", "energy_electrodynamic_brake_kwh", "energy_friction_brake_kwh"),
            ),
            ("In the chain", ("energy_auxiliary_kwh", "energy_rheostat_kwh", "energy_unserved_kwh", "losses_kwh")),
        ),
    ),
)


def _esc(x: Any) -> str:
    return _html.escape(str(x))


def _fmt(v: Any, digits: int = 1) -> str:
    """A number as people read it: grouped thousands, ``digits`` decimals, no "-0.0", and small
    figures (a balance residual) in scientific notation."""
    if isinstance(v, (float, np.floating, int)) and not isinstance(v, bool):
        v = float(v)
        if v != 0 and abs(v) < 1e-3 and abs(v) < 0.5 * 10.0**-digits:
            return f"{v:.1e}"
        text = f"{v:,.{digits}f}"
        return text[1:] if text.startswith("-") and not text.strip("-0.,") else text
    return _esc(v)


def line_name(result: SimulationResult) -> str:
    """The line or profile a run drove, by name: a file's stem (``regional_140``)."""
    from pathlib import Path

    src = result.inputs.sources.get("profile", "")
    path = src.removeprefix("the plan of ")
    return Path(path).stem if path and not path.startswith("<") else src


def headline(result: SimulationResult, plan: PlanResult | None) -> list[tuple[str, str, str]]:
    """The headline cards: (label, value, unit)."""
    from ..results import derived_figures

    s = {**result.summary, **derived_figures(result.summary)}
    net_key = "energy_pantograph_net_corrected_kwh" if s["storage"] else "energy_pantograph_net_kwh"
    cards = [
        (label(net_key), _fmt(s[net_key]), unit(net_key)),
        (label("wh_per_km"), _fmt(s["wh_per_km"]), unit("wh_per_km")),
        (label("wh_per_tkm"), _fmt(s["wh_per_tkm"]), unit("wh_per_tkm")),
        (label("regenerated_share"), _fmt(100.0 * s["regenerated_share"]), "%"),
    ]
    if plan is not None:
        ach, sched = float(plan.sections["achieved_s"].sum()), float(plan.sections["scheduled_s"].sum())
        cards.append((label("achieved_vs_scheduled_s"), f"{ach:,.0f} / {sched:,.0f}", "s"))
    else:
        cards.append((label("duration_s"), _fmt(s["duration_s"], 0), "s"))
    cards.append((label("peak_pantograph_power_kw"), _fmt(s["peak_pantograph_power_kw"], 0), "kW"))
    return cards


def inputs_panel(result: SimulationResult, plan: PlanResult | None) -> list[tuple[str, str]]:
    """(what, value) rows of the inputs the run used."""
    from .. import __version__
    from ..library.catalogue import train_figures

    s, src = result.summary, result.inputs.sources
    fig = train_figures(result.inputs.train)
    track = planned_track(result)
    power = fig.get("traction_power_kw")
    train = f"{s['train']}: {fig.get('mass_t')} t"
    if power:
        train += f", {power:,.0f} kW at the wheel"
    rows = [("Train", train), ("Train file", src.get("train", "")), ("Topology", f"{s['topology']}")]
    line = f"{s['distance_km']:.1f} km"
    if track is not None:
        line += f", {len(stations(track))} stations"
    rows += [("Line", f"{src.get('profile', '')} ({line})")]
    rows += [("Trajectory", f"planned, {plan.summary['mode']}" if plan is not None else "the profile as given")]
    rows += [("Season", s["season"]), ("railwatt", __version__)]
    rows += [("Date", datetime.datetime.now().astimezone().isoformat(timespec="minutes"))]
    return rows


def figures(result: SimulationResult, plan: PlanResult | None = None) -> list[tuple[str, Any]]:
    from ..extras import require

    go = require("plotly.graph_objects", "the HTML report")
    subplots = require("plotly.subplots", "the HTML report")
    ts = result.timeseries
    s = result.summary
    track = planned_track(result)
    figs = []
    f = subplots.make_subplots(rows=2, cols=1, shared_xaxes=True, row_heights=[0.72, 0.28], vertical_spacing=0.04)
    km_end = [*(ts["position_m"] / 1e3), (ts["position_m"].iloc[-1] + ts["distance_m"].iloc[-1]) / 1e3]
    kmh_end = [*ts["speed_start_kmh"], ts["speed_end_kmh"].iloc[-1]]
    f.add_scatter(x=km_end, y=kmh_end, name=label("speed_kmh").split(" (")[0], mode="lines", row=1, col=1)
    xs, ys = speed_limit_trace(track)
    if xs:
        f.add_scatter(
            x=xs, y=ys, name="Speed limit", mode="lines", line={"dash": "dash", "color": "grey"}, row=1, col=1
        )
    hx, hy = height_profile(ts)
    f.add_scatter(x=hx, y=hy, name="Height", mode="lines", line={"color": "#8c6d31"}, row=2, col=1)
    for a, b, what in unpowered_stretches(ts):
        f.add_vrect(
            x0=a, x1=b, fillcolor="#f4a582" if what == "off the wire" else "#bbbbbb", opacity=0.35, line_width=0
        )
    for x, name in stations(track):
        f.add_vline(x=x, line={"color": "#cccccc", "width": 1})
        f.add_annotation(x=x, y=1.0, yref="paper", text=_esc(name), textangle=-60, showarrow=False, yanchor="bottom")
    f.update_yaxes(title_text="Speed [km/h]", row=1, col=1)
    f.update_yaxes(title_text="Height [m]", row=2, col=1)
    f.update_xaxes(title_text="Position [km]", row=2, col=1)
    f.update_layout(title="Speed over the line", height=560, margin={"t": 140})
    figs.append(("speed", f))
    f = go.Figure()
    for c in ("pantograph_kw", "power_wheel_kw", "auxiliary_kw", "rheostat_kw"):
        f.add_scatter(x=ts["time_s"], y=ts[c], name=label(c), mode="lines", line={"shape": "hv"})
    for u in s["storage"]:
        c = f"{u['id']}_power_kw"
        f.add_scatter(x=ts["time_s"], y=ts[c], name=label(c), mode="lines", line={"shape": "hv"})
    f.update_layout(title="Power over time", xaxis_title="Time [s]", yaxis_title="Power [kW]")
    figs.append(("power", f))
    if s["storage"]:
        f = go.Figure()
        for u in s["storage"]:
            c = f"{u['id']}_soc"
            f.add_scatter(x=ts["time_s"], y=ts[c], name=label(c), mode="lines")
        f.update_layout(title="State of charge", xaxis_title="Time [s]", yaxis_title="State of charge [-]")
        figs.append(("soc", f))
    flows = chain_flows(ts, s["chain"])
    for phase in PHASES:
        if flows[phase]:
            title = f"Energy flows along the chain in {phase}, kWh"
            figs.append((f"sankey-{phase}", sankey_figure(flows[phase], title, labels=node_label)))
    return figs


def sankey_figure(flows: Sequence[tuple[str, str, float]], title: str, digits: int = 2, labels: Any = None) -> Any:
    """A Sankey diagram of (source, target, kWh) flows, its nodes in the order they first appear;
    ``labels`` turns a node into its label (default: the node as it is)."""
    from ..extras import require

    go = require("plotly.graph_objects", "the HTML report")
    nodes: list[str] = []
    for a, b, _ in flows:
        for x in (a, b):
            if x not in nodes:
                nodes.append(x)
    name = labels or (lambda n: n)
    f = go.Figure(
        go.Sankey(
            valueformat=f".{digits}f",
            valuesuffix=" kWh",
            node={
                "label": [name(n) for n in nodes],
                "pad": 18,
                "color": ["#d6604d" if n.startswith("loss:") else "#4393c3" for n in nodes],
            },
            link={
                "source": [nodes.index(a) for a, _, _ in flows],
                "target": [nodes.index(b) for _, b, _ in flows],
                "value": [v for _, _, v in flows],
            },
        )
    )
    f.update_layout(title=title, height=520)
    return f


def section_tables(sections: pd.DataFrame) -> str:
    """The Sections as tables with grouped headings, the losses per block in a table of their own."""
    out = []
    losses = [c for c in sections.columns if c.startswith("loss_")]
    tables = [*SECTION_TABLES, ("Losses per block", (("Section", ("section",)), ("Losses", tuple(losses))))]
    for title, groups in tables:
        groups = tuple((g, tuple(c for c in cols if c in sections.columns)) for g, cols in groups)
        groups = tuple((g, cols) for g, cols in groups if cols)
        cols = [c for _, cs in groups for c in cs]
        top = "".join(f'<th colspan="{len(cs)}" class="group">{_esc(g)}</th>' for g, cs in groups)
        sub = "".join(
            f"<th>{_esc(label(c).removeprefix('Loss: '))}"
            + (f"<br><span class=u>[{_esc(unit(c))}]</span>" if unit(c) else "")
            + "</th>"
            for c in cols
        )
        body = []
        for row in sections[cols].itertuples(index=False):
            cells = "".join(
                f'<td class="name">{_esc(v)}</td>'
                if c in ("section", "mode")
                else f"<td>{_fmt(v, 1 if c.endswith('_s') else 2)}</td>"
                for c, v in zip(cols, row)
            )
            body.append(f"<tr>{cells}</tr>")
        out.append(
            f"<h3>{_esc(title)}</h3><table class=sections><thead><tr>{top}</tr><tr>{sub}</tr></thead>"
            f"<tbody>{''.join(body)}</tbody></table>"
        )
    return "".join(out)


STYLE = """body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1320px;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:0.5em 0 1.5em}
th,td{padding:3px 8px;text-align:right;border-bottom:1px solid #ddd;font-variant-numeric:tabular-nums}
th{background:#f4f4f4;font-weight:600;vertical-align:bottom}
th.group{text-align:center;border-left:2px solid #fff}
td.name,th.q,td.q{text-align:left;white-space:nowrap}
table.sections{font-size:12px} span.u{font-weight:normal;color:#666}
.cards{display:flex;flex-wrap:wrap;gap:12px;margin:1em 0}
.card{border:1px solid #ddd;border-radius:6px;padding:10px 14px;min-width:180px;flex:1}
.card .v{font-size:26px;font-weight:600} .card .l{font-size:13px;color:#555}
table.inputs th{text-align:left;background:none} table.inputs td{text-align:left}
ul.warnings{background:#fff4e5;border:1px solid #f0c36d;padding:8px 8px 8px 28px}
.js-plotly-plot,.plotly-graph-div{max-width:100%}"""


def write_html(
    path: str, result: SimulationResult, plan: PlanResult | None, summary: pd.DataFrame, sections: pd.DataFrame
) -> None:
    """The report; ``summary`` and ``sections`` are the run's tables (``report.tables``)."""
    s = result.summary
    parts = []
    for i, (name, fig) in enumerate(figures(result, plan)):
        fig.update_layout(autosize=True)
        html_fig = fig.to_html(full_html=False, include_plotlyjs=(i == 0), default_width="100%")
        parts.append(f'<section id="{name}">{html_fig}</section>')
    cards = "".join(
        f'<div class="card"><div class="v">{v} <span class=u>{_esc(u)}</span></div><div class="l">{_esc(lab)}</div></div>'
        for lab, v, u in headline(result, plan)
    )
    inputs = "".join(f"<tr><th>{_esc(k)}</th><td>{_esc(v)}</td></tr>" for k, v in inputs_panel(result, plan))
    facts = "".join(
        f"<tr><td class=q>{_esc(q)}</td><td>{_fmt(v, 3) if not isinstance(v, str) else _esc(v)}</td>"
        f"<td class=q>{_esc(u)}</td></tr>"
        for q, v, u, k in summary.itertuples(index=False)
        if k not in ("warnings", "train", "topology", "season", "mode")
    )
    warn = "".join(f"<li>{_esc(w)}</li>" for w in s["warnings"])
    title = _esc(f"{s['train']} on {line_name(result)}: {s['topology']}, {s['season']}")
    doc = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width">
<title>railwatt: {title}</title><style>{STYLE}</style></head><body>
<h1>railwatt: {title}</h1>
<div class="cards">{cards}</div>
{'<ul class="warnings">' + warn + "</ul>" if warn else ""}
<h2>Inputs</h2>
<table class="inputs">{inputs}</table>
{"".join(parts)}
<h2>Summary</h2>
<table class="summary"><thead><tr><th class=q>Quantity</th><th>Value</th><th class=q>Unit</th></tr></thead>
<tbody>{facts}</tbody></table>
<h2>Sections</h2>
{section_tables(sections)}
</body></html>
"""
    with open(path, "w", encoding="utf-8") as f:
        f.write(doc)
