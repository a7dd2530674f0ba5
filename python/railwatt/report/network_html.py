"""A network run's report as one self-contained HTML page: the inputs and headline figures, the
time-distance graph of the trains coloured by their power, the voltage along each track over time
(a heat map of its lowest value and the envelope of the run), the substations' power with its
15-minute means, and the energy flows of the whole system. plotly.js is embedded."""

from __future__ import annotations

import html
from typing import TYPE_CHECKING, Any

from .html import sankey_figure
from .network import (
    POWER_COLORS,
    VOLTAGE_LIMITS,
    clock,
    energy_flows,
    headline_rows,
    power_bound,
    time_distance_points,
    voltage_envelope,
)

if TYPE_CHECKING:
    import pandas as pd

    from ..network import NetworkRunResult

#: the most points drawn: of the time-distance graph, and per substation's power trace
TIME_DISTANCE_POINTS = 60_000
POWER_POINTS = 3_000


def _times(seconds: Any) -> Any:
    """Times of day as plotly's date axes take them, ms as numbers (sent as binary, far smaller
    than dates as text); the axis then reads in hours and minutes."""
    import numpy as np

    return np.asarray(seconds, dtype="float64") * 1e3


def _limits(fig: Any, s: dict[str, Any]) -> None:
    """The network's voltage limits as labelled lines."""
    for key, label in VOLTAGE_LIMITS:
        fig.add_hline(y=s[key], line_dash="dot", line_width=1, annotation_text=f"{label} {s[key]:.0f} V")


def figures(result: NetworkRunResult) -> list[tuple[str, Any]]:
    """(id, plotly figure) of the report, in its order."""
    from ..extras import require

    go = require("plotly.graph_objects", "the HTML report")
    s = result.summary
    figs: list[tuple[str, Any]] = []

    # who was where, drawing or feeding back
    pts = time_distance_points(result.trains, s["start_s"], s["time_step_s"], TIME_DISTANCE_POINTS)
    bound = power_bound(pts)
    f = go.Figure(
        go.Scattergl(
            x=_times(pts["time_s"]),
            # single precision is plenty to draw, and halves the page
            y=pts["position_km"].to_numpy("float32"),
            mode="markers",
            marker={
                "size": 3,
                "color": pts["accepted_kw"].to_numpy("float32"),
                "colorscale": [[i / 2, c] for i, c in enumerate(POWER_COLORS)],
                "cmin": -bound,
                "cmax": bound,
                "colorbar": {"title": "kW"},
            },
            text=pts["train"].astype(str),
            hovertemplate="%{text}<br>%{x|%H:%M:%S}, km %{y:.2f}<br>%{marker.color:.0f} kW<extra></extra>",
        )
    )
    f.update_layout(
        title="Trains over time and distance, coloured by their power at the pantograph (red drawn, blue fed back)",
        xaxis_title="time of day",
        yaxis_title="position [km]",
        xaxis={"type": "date", "tickformat": "%H:%M"},
    )
    figs.append(("time-distance", f))

    vmap = result.voltage_map
    for track in vmap["track"].cat.categories if len(vmap) else []:
        grid = vmap[vmap["track"] == track].pivot(index="position_km", columns="time_s", values="voltage_min_v")
        f = go.Figure(
            go.Heatmap(
                x=_times(grid.columns),
                y=grid.index,
                z=grid.to_numpy("float32"),
                zmin=s["min_voltage_v"],
                zmax=s["max_voltage_v"],
                colorscale="Viridis",
                colorbar={"title": "V"},
                hovertemplate="%{x|%H:%M:%S}, km %{y:.2f}: %{z:.0f} V<extra></extra>",
            )
        )
        f.update_layout(
            title=f"Lowest voltage along track {track} over time (contact line to rail)",
            xaxis_title="time of day",
            yaxis_title="position [km]",
            xaxis={"type": "date", "tickformat": "%H:%M"},
        )
        figs.append((f"voltage-map-{track}", f))
    if len(vmap):
        env = voltage_envelope(vmap)
        f = go.Figure()
        for track, part in env.groupby("track", observed=True):
            f.add_scatter(x=part["position_km"], y=part["voltage_min_v"], name=f"{track!s}: lowest", mode="lines")
            f.add_scatter(x=part["position_km"], y=part["voltage_max_v"], name=f"{track!s}: highest", mode="lines")
        _limits(f, s)
        f.update_layout(
            title="Voltage along the line: the lowest and highest of the whole run",
            xaxis_title="position [km]",
            yaxis_title="voltage [V]",
        )
        figs.append(("voltage-envelope", f))

    net = result.network
    if len(net):
        k = max(1, -(-len(net) // POWER_POINTS))
        # the step powers as means over k steps, so that what is drawn is still energy
        binned = net.groupby(net.index // k).mean(numeric_only=True)
        f = go.Figure()
        for i, sub in enumerate(s["substations"]):
            name = sub["name"]
            group = {"legendgroup": name, "line": {"color": _color(i)}}
            f.add_scatter(
                x=_times(binned["time_s"]),
                y=binned[f"power_{name}_kw"],
                name=f"{name}" + (f" (means of {k * s['time_step_s']:g} s)" if k > 1 else ""),
                mode="lines",
                opacity=0.5,
                # the step powers are there to be shown; the means are the picture
                visible="legendonly",
                **group,
            )
            means = net[f"power_{name}_15min_kw"].iloc[::k]
            f.add_scatter(
                x=_times(net["time_s"].iloc[::k]),
                y=means,
                name=f"{name}: 15-min mean (peak {sub['peak_power_15min_kw']:.0f} kW)",
                mode="lines",
                **group,
            )
        f.update_layout(
            title="Substations: power from the grid, and its mean over the last 15 minutes",
            xaxis_title="time of day",
            yaxis_title="power [kW]",
            xaxis={"type": "date", "tickformat": "%H:%M"},
        )
        figs.append(("substation-power", f))

    figs.append(("energy-flows", sankey_figure(energy_flows(s), "Energy flows of the whole system, kWh", 1)))
    return figs


def _color(i: int) -> str:
    # hues a golden angle apart: any number of substations, neighbours far apart
    return f"hsl({(i * 137.5) % 360:.0f},65%,40%)"


def _table(df: pd.DataFrame) -> str:
    df = df.copy()
    for c in ("departure_s", "arrival_s"):
        if c in df:
            df[c] = df[c].map(clock)
    body = df.to_html(index=False, float_format=lambda x: f"{x:.2f}", border=0, na_rep="")
    return f'<div class="wide">{body}</div>'


def _value(value: float, unit: str) -> str:
    return f"{value:,.1f}" if unit else f"{value:.1e}"


def write_network_html(path: str, result: NetworkRunResult) -> None:
    """Writes the report to ``path``."""
    from .. import __version__

    s = result.summary
    scen = result.scenario
    parts = []
    for i, (name, fig) in enumerate(figures(result)):
        parts.append(f'<section id="{name}">' + fig.to_html(full_html=False, include_plotlyjs=(i == 0)) + "</section>")
    used = [
        ("scenario", f"{scen.name} ({scen.source})"),
        ("network", f"{s['network']} ({scen.network.source})"),
        ("trains", f"{s['trains_count']}, stepped every {s['time_step_s']:g} s"),
        ("from, to", f"{clock(s['start_s'])} to {clock(s['end_s'])}"),
        ("solves", f"{s['network_solves']} load flows, {s['newton_iterations']} Newton iterations"),
        ("railwatt", __version__),
    ]
    inputs = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in used)
    head = "".join(
        f"<tr><th>{html.escape(label.strip())}</th><td>{_value(value, unit)}</td><td>{html.escape(unit)}</td></tr>"
        for _, label, value, unit in headline_rows(s)
    )
    warn = "".join(f"<li>{html.escape(w)}</li>" for w in s["warnings"])
    title = html.escape(f"railwatt network run: {scen.name}")
    doc = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1400px}} table{{border-collapse:collapse;font-size:13px}}
th,td{{padding:2px 8px;text-align:right;border-bottom:1px solid #ddd;white-space:nowrap}} th{{text-align:left}}
div.wide{{overflow-x:auto}}</style>
</head><body>
<h1>{title}</h1>
<h2>Inputs</h2>
<table class="inputs">{inputs}</table>
{'<ul class="warnings">' + warn + "</ul>" if warn else ""}
<h2>Energy and voltage</h2>
<table class="headline">{head}</table>
{"".join(parts)}
<h2>Substations</h2>
{_table(result.substations())}
<h2>Trains</h2>
{_table(result.train_table())}
</body></html>
"""
    with open(path, "w", encoding="utf-8") as f:
        f.write(doc)
