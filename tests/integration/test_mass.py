"""Mass that acts: the library trains' rolling resistance grows with their mass."""

from __future__ import annotations

import numpy as np
import pytest
from golden_cases import LIBRARY_CASES

import railwatt


def test_rolling_resistance_is_per_tonne_and_the_air_term_is_not():
    train = railwatt.load_train("regional_emu_15kv")
    r = train["vehicle"]["resistance"]
    assert r["form"] == "mass_separated" and r["k0_kn"] == r["k1_kn_per_kmh"] == r["k5_kn_per_t_kmh2"] == 0.0
    m = train["vehicle"]["mass_t"]
    runs = {
        mass: railwatt.simulate(train=train, overrides=[("train.vehicle.mass_t", mass)]).timeseries
        for mass in (m, m + 30)
    }
    v = runs[m]["speed_kmh"].to_numpy()  # the mean speed of each step, km/h
    # outside tunnels, moving (a standing train is held by its brakes: no resistance)
    sel = (runs[m]["tunnel"].to_numpy() == 0) & (v > 0)
    # by hand: 30 t more adds (k2 + k3 v) x 30 t, and the air term does not change
    want = (r["k2_kn_per_t"] + r["k3_kn_per_t_kmh"] * v) * 30.0
    got = runs[m + 30]["force_resistance_kn"].to_numpy() - runs[m]["force_resistance_kn"].to_numpy()
    assert sel.sum() > 1000
    assert got[sel] == pytest.approx(want[sel], rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("train,track,band", LIBRARY_CASES)
def test_net_energy_grows_with_mass_on_every_library_line(train, track, band):
    m = railwatt.load_train(train)["vehicle"]["mass_t"]

    def net(mass: float) -> float:
        s = railwatt.run(train=train, track=track, overrides=[("train.vehicle.mass_t", mass)]).simulation.summary
        c = s["energy_pantograph_net_corrected_kwh"]
        return float(s["energy_pantograph_net_kwh"] if c is None else c)

    energies = [net(m * f) for f in (0.9, 1.0, 1.2)]
    assert np.all(np.diff(energies) > 0), energies
