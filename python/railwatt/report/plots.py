"""PNG plots for papers (matplotlib, no display needed)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    from ..results import PlanResult, SimulationResult


def write_pngs(result: SimulationResult, plan: PlanResult | None = None) -> list[tuple[str, Callable[[str], None]]]:
    """(file name, writer) pairs; each writer draws to the path it is given."""
    from ..extras import matplotlib_pyplot

    plt = matplotlib_pyplot("PNG plots")
    ts = result.timeseries

    def speed(path: str) -> None:
        fig, ax = plt.subplots(figsize=(10, 4), dpi=150)
        ax.plot(ts["position_m"] / 1e3, ts["speed_kmh"], lw=1)
        ax.set_xlabel("position [km]")
        ax.set_ylabel("speed [km/h]")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(path, format="png")
        plt.close(fig)

    def power(path: str) -> None:
        fig, ax = plt.subplots(figsize=(10, 4), dpi=150)
        for c, name in (("pantograph_kw", "pantograph"), ("power_wheel_kw", "wheel"), ("auxiliary_kw", "auxiliaries")):
            ax.step(ts["time_s"], ts[c], where="post", lw=0.8, label=name)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("power [kW]")
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(path, format="png")
        plt.close(fig)

    return [("speed_over_position.png", speed), ("power_over_time.png", power)]
