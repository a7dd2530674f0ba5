"""Receptivity along the line: a track column `receptivity_kw` (the report's P_max,cat) holds from
its row on; empty rows take the train's."""

from __future__ import annotations

import numpy as np

import railwatt
from conftest import edited_track


def test_the_track_column_reaches_the_chain_and_the_trajectory_files(tmp_path):
    # not receptive up to Station H (km 35), the train's own (unlimited) after it
    path = edited_track(tmp_path, "receptivity_kw", lambda r: 0 if float(r["distance_km"]) < 35 else "")
    r = railwatt.run(track=str(path))
    ts = r.simulation.timeseries
    x, pant, rheo = (ts[c].to_numpy() for c in ("position_m", "pantograph_kw", "rheostat_kw"))
    first = x + ts["distance_m"].to_numpy() <= 35e3
    assert np.all(pant[first] >= -1e-9) and rheo[first].max() > 100.0
    assert pant[~first].min() < -100.0 and np.all(rheo[~first] == 0.0)
    # the plan's 1 s trajectory carries the column, and reads back with it
    samples = railwatt.plan(track=str(path), sample_s=1.0).samples
    assert set(np.unique(samples["receptivity_kw"].fillna(-1.0))) == {0.0, -1.0}
    traj = tmp_path / "traj.csv"
    samples.to_csv(traj, index=False)
    back = railwatt.simulate(profile=str(traj)).summary
    assert abs(back["energy_rheostat_kwh"] / r.simulation.summary["energy_rheostat_kwh"] - 1) < 0.02
