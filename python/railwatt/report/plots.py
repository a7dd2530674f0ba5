"""PNG plots for papers (matplotlib, no display needed, 300 dpi): the speed over the line with its
limit and stations, the power flows over time, the energy flows and, where there is storage, the
state of charge; each titled, with labelled axes and units, from the same data as the HTML report."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

from ..labels import label
from .flows import PHASES, chain_flows, node_label
from .tables import height_profile, planned_track, speed_limit_trace, stations, unpowered_stretches

if TYPE_CHECKING:
    from ..results import PlanResult, SimulationResult

DPI = 300


def save_png(plt: Any, fig: Any, path: str) -> None:
    """Lays a figure out, writes it as PNG at ``DPI`` and frees it."""
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=DPI)
    plt.close(fig)


def write_pngs(result: SimulationResult, plan: PlanResult | None = None) -> list[tuple[str, Callable[[str], None]]]:
    """(file name, writer) pairs; each writer draws to the path it is given."""
    from ..extras import matplotlib_pyplot

    plt = matplotlib_pyplot("PNG plots")
    ts = result.timeseries
    s = result.summary
    track = planned_track(result)
    what = f"{s['train']} ({s['topology']}, {s['season']})"

    def save(fig: Any, path: str) -> None:
        save_png(plt, fig, path)

    def speed(path: str) -> None:
        fig, (ax, hax) = plt.subplots(2, 1, figsize=(10, 5.2), sharex=True, height_ratios=[3, 1])
        # the speeds at the steps' ends (the step means would start above zero)
        km = [*(ts["position_m"] / 1e3), (ts["position_m"].iloc[-1] + ts["distance_m"].iloc[-1]) / 1e3]
        kmh = [*ts["speed_start_kmh"], ts["speed_end_kmh"].iloc[-1]]
        ax.plot(km, kmh, lw=1, label="Speed")
        xs, ys = speed_limit_trace(track)
        if xs:
            ax.plot(xs, ys, lw=0.8, ls="--", color="grey", label="Speed limit")
        stops = stations(track)
        for x, _ in stops:
            ax.axvline(x, color="0.8", lw=0.6, zorder=0)
        if stops:
            top = ax.secondary_xaxis("top")
            top.set_xticks([x for x, _ in stops], [name for _, name in stops], rotation=90, fontsize=6)
        for a, b, kind in unpowered_stretches(ts):
            for axis in (ax, hax):
                axis.axvspan(a, b, color="#f4a582" if kind == "off the wire" else "#bbbbbb", alpha=0.4, lw=0)
        hx, hy = height_profile(ts)
        hax.plot(hx, hy, lw=0.9, color="#8c6d31")
        hax.set_xlabel("Position [km]")
        hax.set_ylabel("Height [m]")
        hax.grid(alpha=0.3)
        ax.set_ylabel("Speed [km/h]")
        ax.set_title(f"Speed over the line: {what}")
        ax.legend(fontsize=8, loc="lower right")
        ax.grid(alpha=0.3)
        save(fig, path)

    def power(path: str) -> None:
        fig, ax = plt.subplots(figsize=(10, 4))
        for c in ("pantograph_kw", "power_wheel_kw", "auxiliary_kw", "rheostat_kw"):
            ax.step(ts["time_s"], ts[c], where="post", lw=0.8, label=label(c))
        ax.set_xlabel("Time [s]")
        ax.set_ylabel("Power [kW]")
        ax.set_title(f"Power flows over time: {what}")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        save(fig, path)

    def flows(path: str) -> None:
        by_phase = chain_flows(ts, s["chain"])
        rows = [(phase, a, b, v) for phase in PHASES for a, b, v in by_phase[phase]]
        fig, ax = plt.subplots(figsize=(10, 0.28 * len(rows) + 1.8))
        names = [f"{phase}: {node_label(a)} -> {node_label(b)}" for phase, a, b, _ in rows]
        colours = [
            "#d6604d" if b.startswith("loss:") else ("#4393c3" if p == "traction" else "#5aae61") for p, _, b, _ in rows
        ]
        ax.barh(names, [v for *_, v in rows], color=colours)
        for i, (*_, v) in enumerate(rows):
            ax.annotate(f"{v:.1f}", (v, i), xytext=(3, 0), textcoords="offset points", va="center", fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel("Energy [kWh]")
        ax.set_title(
            f"Energy flows along the chain: {what}\nnet at the pantograph {s['energy_pantograph_net_kwh']:.1f} kWh "
            "(blue: traction, green: braking, red: losses)"
        )
        ax.margins(x=0.12)
        ax.tick_params(axis="y", labelsize=6)
        ax.grid(alpha=0.3, axis="x")
        save(fig, path)

    def soc(path: str) -> None:
        fig, ax = plt.subplots(figsize=(10, 3.5))
        for u in s["storage"]:
            ax.plot(ts["time_s"], ts[f"{u['id']}_soc"], lw=1, label=label(f"{u['id']}_soc"))
        ax.set_xlabel("Time [s]")
        ax.set_ylabel("State of charge [-]")
        ax.set_title(f"State of charge: {what}")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        save(fig, path)

    files: list[tuple[str, Callable[[str], None]]] = [
        ("speed_over_position.png", speed),
        ("power_over_time.png", power),
        ("energy_flows.png", flows),
    ]
    if s["storage"]:
        files.append(("state_of_charge.png", soc))
    return files
