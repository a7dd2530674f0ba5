"""A network run's plots as PNG (matplotlib, no display needed, at the papers' resolution): the time-distance graph, the
voltage map of each track, the voltage envelope along the line and the substations' 15-minute
mean power; each with a title, labelled axes and units."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable

from .network import POWER_COLORS, VOLTAGE_LIMITS, clock, power_bound, time_distance_points, voltage_envelope
from .plots import save_png

if TYPE_CHECKING:
    from ..network import NetworkRunResult

#: the most points of the time-distance graph
TIME_DISTANCE_POINTS = 200_000


def network_pngs(result: NetworkRunResult) -> list[tuple[str, Callable[[str], None]]]:
    """(file name, writer) pairs; each writer draws to the path it is given."""
    from ..extras import matplotlib_pyplot

    plt = matplotlib_pyplot("PNG plots")
    from matplotlib.colors import LinearSegmentedColormap
    from matplotlib.ticker import FuncFormatter, MultipleLocator

    s = result.summary
    hours = FuncFormatter(lambda t, _: clock(t)[:-3])
    span = s["end_s"] - s["start_s"]
    tick = next((t for t in (300, 600, 900, 1800, 3600, 7200) if span / t <= 10), 14400)
    power_map = LinearSegmentedColormap.from_list("power", POWER_COLORS)

    def time_axis(ax: Any) -> None:
        ax.xaxis.set_major_locator(MultipleLocator(tick))
        ax.xaxis.set_major_formatter(hours)
        ax.set_xlabel("time of day")

    title = f"{result.scenario.name} on {s['network']}"

    def save(fig: Any, path: str) -> None:
        save_png(plt, fig, path)

    def time_distance(path: str) -> None:
        pts = time_distance_points(result.trains, s["start_s"], s["time_step_s"], TIME_DISTANCE_POINTS)
        bound = power_bound(pts)
        fig, ax = plt.subplots(figsize=(12, 5))
        sc = ax.scatter(
            pts["time_s"], pts["position_km"], c=pts["accepted_kw"], s=0.5, cmap=power_map, vmin=-bound, vmax=bound
        )
        fig.colorbar(sc, ax=ax, label="power at the pantograph [kW] (+ drawn, - fed back)")
        time_axis(ax)
        ax.set_ylabel("position [km]")
        ax.set_title(f"Trains over time and distance: {title}")
        save(fig, path)

    def voltage_map(path: str) -> None:
        vmap = result.voltage_map
        tracks = list(vmap["track"].cat.categories)
        fig, axs = plt.subplots(len(tracks), 1, figsize=(12, 3.2 * len(tracks)), squeeze=False)
        for ax, track in zip(axs[:, 0], tracks):
            grid = vmap[vmap["track"] == track].pivot(index="position_km", columns="time_s", values="voltage_min_v")
            mesh = ax.pcolormesh(
                grid.columns,
                grid.index,
                grid.to_numpy(),
                vmin=s["min_voltage_v"],
                vmax=s["max_voltage_v"],
                shading="nearest",
            )
            fig.colorbar(mesh, ax=ax, label="lowest voltage [V]")
            time_axis(ax)
            ax.set_ylabel("position [km]")
            ax.set_title(f"Track {track}: lowest voltage along the line")
        fig.suptitle(f"Voltage between contact line and rail: {title}")
        save(fig, path)

    def envelope(path: str) -> None:
        env = voltage_envelope(result.voltage_map)
        fig, ax = plt.subplots(figsize=(12, 4.5))
        for track, part in env.groupby("track", observed=True):
            line = ax.plot(part["position_km"], part["voltage_min_v"], lw=1.2, label=f"{track}: lowest")[0]
            ax.plot(
                part["position_km"],
                part["voltage_max_v"],
                lw=1.2,
                ls="--",
                color=line.get_color(),
                label=f"{track}: highest",
            )
        for key, label in VOLTAGE_LIMITS:
            ax.axhline(s[key], color="grey", lw=0.8, ls=":")
            ax.annotate(
                f"{label} {s[key]:.0f} V", (0.005, s[key]), xycoords=("axes fraction", "data"), fontsize=7, va="bottom"
            )
        ax.set_xlabel("position [km]")
        ax.set_ylabel("voltage [V]")
        ax.set_title(f"Voltage along the line, the lowest and highest of the run: {title}")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        save(fig, path)

    def substation_power(path: str) -> None:
        net = result.network
        fig, ax = plt.subplots(figsize=(12, 5))
        for sub in s["substations"]:
            ax.plot(
                net["time_s"],
                net[f"power_{sub['name']}_15min_kw"],
                lw=1.2,
                label=f"{sub['name']} (peak {sub['peak_power_15min_kw']:.0f} kW)",
            )
        time_axis(ax)
        ax.set_ylabel("power from the grid [kW]")
        ax.set_title(f"Substations: mean power over the last 15 minutes: {title}")
        ax.legend(fontsize=7, ncol=2)
        ax.grid(alpha=0.3)
        save(fig, path)

    files: list[tuple[str, Callable[[str], None]]] = [("time_distance.png", time_distance)]
    if len(result.voltage_map):
        files += [("voltage_map.png", voltage_map), ("voltage_envelope.png", envelope)]
    if len(result.network):
        files.append(("substation_power.png", substation_power))
    return files
