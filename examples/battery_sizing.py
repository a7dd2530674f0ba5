"""Size a battery for a gap in the catenary (an example): the embedded line without catenary
between km 18 and km 26, the library's battery EMU with fewer or more cells in parallel. For each
size: the lowest state of charge, the demand that could not be served off the wire, and what
limited it: the battery's energy (it reached its lowest allowed state of charge) or the power its
path can give (charge left, but not fast enough).

    python examples/battery_sizing.py
"""

import railwatt

track = railwatt.load_track("regional_140")
for row in track["rows"]:
    if 18.0 <= row["distance_km"] < 26.0:
        row["electrified"] = 0
floor = railwatt.load_train("battery_emu_15kv")["components"]["battery"]["soc_min"]

print(f"{'cells in parallel':>18} {'lowest SoC':>11} {'unserved kWh':>13} {'net kWh':>9}  limited by")
for cells in (2, 4, 6, 8, 12):
    s = railwatt.run(
        train="battery_emu_15kv",
        track=track,
        overrides=[f"train.components.battery.n_parallel={cells}"],
        timeseries=False,
    ).simulation.summary
    unserved = s["energy_unserved_unelectrified_kwh"]
    why = "-" if unserved < 1e-6 else "energy" if s["soc_min"] <= floor + 1e-3 else "power"
    print(f"{cells:>18} {s['soc_min']:>11.3f} {unserved:>13.2f} {s['energy_pantograph_net_kwh']:>9.1f}  {why}")
