"""An oracle that does not share the simulation's bookkeeping: the work of the gradient force over a
run equals M g (h_end - h_start) from the track file's own heights. A gradient read with the wrong
sign or scale (per cent for per mille, grade for sine) fails it."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from golden_cases import LIBRARY_CASES

import railwatt

G = 9.80665
TRACKS = Path(railwatt.__file__).parent / "library" / "tracks"


@pytest.mark.parametrize("train,track", sorted({(t, k) for t, k, _ in LIBRARY_CASES}))
def test_gradient_work_is_the_height_difference(train, track):
    rows = list(csv.DictReader((TRACKS / f"{track}.csv").open()))
    heights = [float(r["height_m"]) for r in rows]
    mass_kg = railwatt.load_train(train)["vehicle"]["mass_t"] * 1e3
    ts = railwatt.run(train=train, track=track).simulation.timeseries
    work_j = float(np.sum(ts["force_gradient_kn"].to_numpy() * 1e3 * ts["distance_m"].to_numpy()))
    want_j = mass_kg * G * (heights[-1] - heights[0])
    scale = mass_kg * G * sum(abs(b - a) for a, b in zip(heights, heights[1:]))
    assert abs(work_j - want_j) <= 1e-9 * max(scale, 1.0), f"{work_j / 3.6e6:.6f} kWh vs {want_j / 3.6e6:.6f} kWh"
