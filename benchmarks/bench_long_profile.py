"""Peak memory and time of `railwatt simulate --json` on a long profile: 10 M samples at 0.05 s
(5.8 days of the Regional 140 example trip, repeated), as a user would run it. Prints figures;
never fails on them. Build in release first (./dev.sh bench does)."""

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from railwatt import library


def write_profile(path: Path, rows: int, dt: float) -> None:
    """The example trip repeated (with a minute at each end) and sampled every `dt` seconds."""
    trip = pd.read_csv(library.resolve("profiles", library.DEFAULT_PROFILE))
    t0, v0 = trip["time_s"].to_numpy(), trip["speed_kmh"].to_numpy()
    t = np.arange(rows) * dt
    v = np.interp(t % (t0[-1] + 60.0), t0, v0)
    with path.open("w") as f:
        f.write("time_s,speed_kmh\n")
        np.savetxt(f, np.column_stack([t, v]), fmt=["%.2f", "%.4f"], delimiter=",")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--rows", type=int, default=10_000_000)
    ap.add_argument("--dt", type=float, default=0.05)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "long.csv"
        write_profile(path, a.rows, a.dt)
        size = path.stat().st_size / 2**20
        t0 = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-m", "railwatt", "simulate", "--profile", str(path), "--json"],
            capture_output=True,
            text=True,
        )
        wall = time.perf_counter() - t0
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 2**10  # kB -> MB
    if done.returncode != 0:
        print(done.stderr, file=sys.stderr)
        sys.exit(done.returncode)
    print(f"long profile: {a.rows:,} samples at {a.dt} s ({size:.0f} MB of CSV), railwatt simulate --json")
    print(f"  wall time {wall:8.2f} s   = {a.rows / wall / 1e6:.2f} M samples/s (read, check, simulate)")
    print(f"  peak RSS  {peak:8.0f} MB")


if __name__ == "__main__":
    main()
