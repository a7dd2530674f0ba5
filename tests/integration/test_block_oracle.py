"""An oracle for every block of every library train, written apart from the core: each logged
input -> output is evaluated again here from the train file's own maps with eqs. (1)-(2) and the
idle rule of report 2.4 (per unit: motoring max(p / eta, P_idle), generating max(p eta, p + P_idle)),
with its own interpolation. A block that used another map, another unit count, a wrong sign or a
stale input would fail it."""

from __future__ import annotations

import numpy as np
import pytest
from golden_cases import LIBRARY_CASES

import railwatt


def efficiency(spec, p_pu: np.ndarray, w_pu: np.ndarray) -> np.ndarray:
    """The map at (load, speed), linear between points and held beyond the ends."""
    if isinstance(spec, (int, float)):
        return np.full_like(p_pu, float(spec))
    x = np.asarray(spec["power_pu"], dtype=float)
    if "speed_pu" not in spec:
        return np.interp(p_pu, x, np.asarray(spec["values"], dtype=float))
    y = np.asarray(spec["speed_pu"], dtype=float)
    z = np.asarray(spec["values"], dtype=float)  # z[i][j]: power i, speed j
    # along the speed at every power point, then along the power
    at_speed = np.stack([np.interp(w_pu, y, z[i]) for i in range(len(x))])
    cols = np.arange(p_pu.size)
    i = np.clip(np.searchsorted(x, p_pu, side="right") - 1, 0, len(x) - 2)
    t = np.clip((p_pu - x[i]) / (x[i + 1] - x[i]), 0.0, 1.0)
    return at_speed[i, cols] * (1 - t) + at_speed[i + 1, cols] * t


@pytest.mark.parametrize("train,track", sorted({(t, k) for t, k, _ in LIBRARY_CASES}))
def test_every_block_follows_its_map_and_the_idle_rule(train, track):
    doc = railwatt.load_train(train)
    ts = railwatt.run(train=train, track=track).simulation.timeseries
    w_pu = ts["motor_speed_rpm"].to_numpy() / doc["components"]["motor"]["speed_max_rpm"]
    off_wire = ts["neutral_section"].to_numpy() > 0
    if "electrified" in ts:
        off_wire |= ts["electrified"].to_numpy() == 0
    checked = 0
    for name, c in doc["components"].items():
        if "efficiency" not in c or "p_max_kw" not in c or f"{name}_p_in_kw" not in ts:
            continue
        n, p_max, idle = c.get("n", 1), c["p_max_kw"], c.get("p_idle_kw", 0.0)
        p = ts[f"{name}_p_in_kw"].to_numpy() / n
        eta = efficiency(c["efficiency"], np.abs(p) / p_max, w_pu)
        want = np.where(p >= 0, np.maximum(p / eta, idle), np.maximum(p * eta, p + idle)) * n
        got = ts[f"{name}_p_out_kw"].to_numpy()
        # without catenary the path to the pantograph is de-energised: nothing in, nothing out
        live = ~(off_wire & (p == 0) & (got == 0))
        assert got[live] == pytest.approx(want[live], rel=1e-9, abs=1e-9), name
        checked += 1
    assert checked >= 4
