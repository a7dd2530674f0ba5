"""A service day on the embedded metro network: 18 h at 1 s, metro trains both ways, every
90 s in the two peaks (about 40 on the line), every 5 min between them. Prints train-steps/s,
network solves/s, the time in planning and in the run, and peak memory; never fails on them.
Build in release first (./dev.sh bench does)."""

import argparse
import copy
import resource
import time

from railwatt import network


def service_day(headway_peak: float, headway_off: float) -> dict:
    """The day's services: 5:00-7:00 off-peak, 7:00-9:00 peak, 9:00-17:00 off-peak, 17:00-19:00
    peak, 19:00-23:00 off-peak, both ways."""
    base = network.load_network_scenario().document
    periods = [
        (5, 7, headway_off),
        (7, 9, headway_peak),
        (9, 17, headway_off),
        (17, 19, headway_peak),
        (19, 23, headway_off),
    ]
    services = []
    for start_h, end_h, h in periods:
        count = int((end_h - start_h) * 3600 // h)
        for way, track, direction, offset in (("up", "up", "forward", 0.0), ("down", "down", "backward", h / 2)):
            services.append(
                {
                    "name": f"{way}-{start_h:02d}h",
                    "train": "metro_750v",
                    "track": track,
                    "direction": direction,
                    "first_departure": start_h * 3600 + round(offset),
                    "headway": h,
                    "count": count,
                }
            )
    doc = copy.deepcopy(base)
    doc["name"] = "yizhuang_service_day"
    doc["services"] = services
    return doc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--peak", type=float, default=90.0, help="peak headway, s")
    ap.add_argument("--off-peak", type=float, default=300.0, help="off-peak headway, s")
    a = ap.parse_args()
    doc = service_day(a.peak, a.off_peak)
    scen = network.load_network_scenario(doc)
    # planning alone: one train each way
    one = copy.copy(scen)
    one.trains = [next(t for t in scen.trains if t.direction == d) for d in ("forward", "backward")]
    t0 = time.perf_counter()
    network.run(one, timeseries=False)
    t_plan = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = network.run(scen, timeseries=False)
    t_run = time.perf_counter() - t0
    s = res.summary
    train_steps = sum(round(t["arrival_s"] - t["departure_s"]) for t in s["trains"]) / s["time_step_s"]
    peak_on_line = max(
        sum(1 for t in s["trains"] if t["departure_s"] <= x < t["arrival_s"])
        for x in range(int(s["start_s"]), int(s["end_s"]), 60)
    )
    loop = max(t_run - t_plan, 1e-9)
    print(f"service day on {s['network']}: {s['trains_count']} trains, at most {peak_on_line} on the line")
    print(
        f"  {s['steps']} steps of {s['time_step_s']:g} s, {train_steps:.0f} train-steps, {s['network_solves']} network solves"
    )
    print(
        f"  {s['newton_iterations']} Newton iterations ({s['newton_iterations'] / s['network_solves']:.1f} per solve)"
    )
    print(f"  planning (one train each way): {t_plan:.2f} s")
    print(f"  whole run: {t_run:.2f} s; the time loop about {loop:.2f} s")
    print(f"  {train_steps / loop:,.0f} train-steps/s, {s['network_solves'] / loop:,.0f} network solves/s")
    print(f"  peak memory {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB")
    print(
        f"  substations {s['energy_substations_kwh']:.0f} kWh, trains {s['energy_trains_pantograph_net_kwh']:.0f} kWh,"
        f" regenerated {s['energy_regenerated_kwh']:.0f} kWh (curtailed {s['energy_regeneration_curtailed_kwh']:.0f} kWh),"
        f" residual {s['network_balance_residual']:.1e}"
    )


if __name__ == "__main__":
    main()
