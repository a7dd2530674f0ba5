"""PNG plots for papers (matplotlib, no display needed, 300 dpi): the speed over the line with its
limit and stations, the power flows over time, the energy flows and, where there is storage, the
state of charge; each titled, with labelled axes and units, from the same data as the HTML report."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

from .tables import energy_flows, planned_track, speed_limit_trace, stations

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
        fig, ax = plt.subplots(figsize=(10, 4))
        # the speeds at the steps' ends (the step means would start above zero)
        km = [*(ts["position_m"] / 1e3), (ts["position_m"].iloc[-1] + ts["distance_m"].iloc[-1]) / 1e3]
        kmh = [*ts["speed_start_kmh"], ts["speed_end_kmh"].iloc[-1]]
        ax.plot(km, kmh, lw=1, label="speed")
        xs, ys = speed_limit_trace(track)
        if xs:
            ax.plot(xs, ys, lw=0.8, ls="--", color="grey", label="speed limit")
        stops = stations(track)
        for x, _ in stops:
            ax.axvline(x, color="0.8", lw=0.6, zorder=0)
        if stops:
            top = ax.secondary_xaxis("top")
            top.set_xticks([x for x, _ in stops], [name for _, name in stops], rotation=90, fontsize=6)
        ax.set_xlabel("position [km]")
        ax.set_ylabel("speed [km/h]")
        ax.set_title(f"Speed over the line: {what}")
        ax.legend(fontsize=8, loc="lower right")
        ax.grid(alpha=0.3)
        save(fig, path)

    def power(path: str) -> None:
        fig, ax = plt.subplots(figsize=(10, 4))
        for c, name in (
            ("pantograph_kw", "pantograph (+ drawn)"),
            ("power_wheel_kw", "wheel (+ traction)"),
            ("auxiliary_kw", "auxiliaries"),
            ("rheostat_kw", "rheostat"),
        ):
            ax.step(ts["time_s"], ts[c], where="post", lw=0.8, label=name)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("power [kW]")
        ax.set_title(f"Power flows over time: {what}")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        save(fig, path)

    def flows(path: str) -> None:
        rows = energy_flows(s)
        fig, ax = plt.subplots(figsize=(10, 0.3 * len(rows) + 1.5))
        labels = [f"{a} -> {b}" for a, b, _ in rows]
        ax.barh(labels, [v for _, _, v in rows], color="#4c72b0")
        for i, (_, _, v) in enumerate(rows):
            ax.annotate(f"{v:.1f}", (v, i), xytext=(3, 0), textcoords="offset points", va="center", fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel("energy [kWh]")
        ax.set_title(f"Energy flows: {what}\nnet at the pantograph {s['energy_pantograph_net_kwh']:.1f} kWh")
        ax.margins(x=0.12)
        ax.tick_params(axis="y", labelsize=7)
        ax.grid(alpha=0.3, axis="x")
        save(fig, path)

    def soc(path: str) -> None:
        fig, ax = plt.subplots(figsize=(10, 3.5))
        for u in s["storage"]:
            ax.plot(ts["time_s"], ts[f"{u['id']}_soc"], lw=1, label=u["id"])
        ax.set_xlabel("time [s]")
        ax.set_ylabel("state of charge [-]")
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
