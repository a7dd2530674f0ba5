"""Time of one complete run of the default scenario (Regional 140 example, 70 km, ~4300 steps) from
Python: reading the inputs, the simulation in the core and the DataFrame. Prints figures; never fails
on timing. Build in release first (./dev.sh bench does)."""

import statistics
import time

import railwatt
from railwatt import case, library


def timed(fn, repeat):
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out) * 1e3, min(out) * 1e3


def prepare() -> case.Case:
    return case.build(profile=library.DEFAULT_PROFILE)


def main():
    inputs = prepare()
    steps = case.run(inputs).simulation.summary["steps"]
    prep_med, prep_min = timed(prepare, 20)
    run_med, run_min = timed(lambda: case.run(inputs), 50)
    full_med, full_min = timed(railwatt.simulate, 20)
    print(f"default scenario: {steps} steps")
    print(f"  read and resolve the inputs      {prep_med:8.2f} ms (median)  {prep_min:8.2f} ms (best)")
    print(
        f"  simulate + DataFrame             {run_med:8.2f} ms (median)  {run_min:8.2f} ms (best)"
        f"   = {steps / run_med * 1e3 / 1e6:.2f} M steps/s"
    )
    print(f"  railwatt.simulate() end to end   {full_med:8.2f} ms (median)  {full_min:8.2f} ms (best)")


if __name__ == "__main__":
    main()
