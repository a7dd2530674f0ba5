"""A parameter sweep with a plot of its own (an example): the embedded scenario over the train's
mass in summer and in winter, run in this process; the net energy per km against the mass, one
line per season. Needs railwatt[sweep].

    python examples/sweep_plot.py [OUT_DIR]
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from railwatt.sweep import run_sweep  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "sweep_plot")
sweep = {
    "base": "default",
    "axes": [
        {"path": "train.vehicle.mass_t", "range": {"start": 110, "stop": 150, "step": 10}},
        {"path": "general_inputs.season", "values": ["summer", "winter"]},
    ],
    "indicators": ["energy_pantograph_net_kwh", "wh_per_km"],
}
table = run_sweep(sweep, out, in_process=True, workers=2)
fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
for season, rows in table.groupby("general_inputs.season"):
    ax.plot(rows["train.vehicle.mass_t"], rows["wh_per_km"], "o-", label=season)
ax.set_xlabel("train mass [t]")
ax.set_ylabel("net energy at the pantograph [Wh/km]")
ax.set_title("Regional 140, coasting: energy per km against the mass")
ax.legend()
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(out / "wh_per_km.png")
print(table[["train.vehicle.mass_t", "general_inputs.season", "wh_per_km"]].to_string(index=False))
print(f"wrote {out / 'wh_per_km.png'}")
