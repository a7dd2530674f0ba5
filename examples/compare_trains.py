"""Compare two trains (an example): the embedded regional EMU with its 16.7 Hz transformer against
the same train with a medium-frequency e-transformer, on the embedded line. Prints the headline
deltas and where the difference comes from; writes the comparison's files.

    python examples/compare_trains.py [OUT_DIR]
"""

import sys

import railwatt

out = sys.argv[1] if len(sys.argv) > 1 else "compare_trains"
c = railwatt.compare(
    [
        {"name": "transformer", "train": "regional_emu_15kv"},
        {"name": "e-transformer", "train": "regional_emu_15kv_etransformer"},
    ]
)
d = c.to_dict()
v = d["variants"][1]
print(f"{v['name']} against {d['baseline']}:")
for key in ("energy_pantograph_net_kwh", "wh_per_km", "losses_total_kwh", "peak_pantograph_power_kw", "duration_s"):
    print(f"  {key:<28} {v['delta'][key]:+10.2f}  ({v['delta_percent'][key]:+.2f} %)")
print("where the difference of the net pantograph energy comes from, kWh:")
for term, kwh in sorted(v["breakdown_kwh"].items(), key=lambda kv: -abs(kv[1])):
    if abs(kwh) >= 0.005:
        print(f"  {term:<28} {kwh:+10.2f}")
print(f"  {'sum':<28} {sum(v['breakdown_kwh'].values()):+10.2f}")
files = c.write(out)
print(f"wrote {len(files)} files to {out}")
