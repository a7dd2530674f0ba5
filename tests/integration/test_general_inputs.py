"""The adhesion of the manual's General_Inputs (m_trac, mu_trac, mu_brake) set from a scenario."""

from __future__ import annotations

import numpy as np
import pytest

from railwatt import SpecError, case
from railwatt.scenario import load_scenario

G = 9.80665


def test_adhesion_from_general_inputs_reaches_the_train_and_the_utilisation(tmp_path):
    path = tmp_path / "scenario.yaml"
    path.write_text("general_inputs: {traction_mass_t: 40, traction_mu: 0.2, braking_mu: 0.15}\n")
    sim = case.run(load_scenario(path).case()).simulation
    v = sim.inputs.train["vehicle"]
    assert (v["traction_mass_t"], v["adhesion"]) == (40.0, {"traction_mu": 0.2, "braking_mu": 0.15})
    ts = sim.timeseries
    f = ts["force_electrodynamic_kn"].to_numpy() * 1e3
    # by hand: the electrodynamic force over mu m_trac g, traction and braking apart
    want = np.where(f >= 0, f / (0.2 * 40e3 * G), -f / (0.15 * 40e3 * G))
    assert ts["adhesion_utilisation"].to_numpy() == pytest.approx(want, rel=1e-12, abs=1e-12)
    assert sim.summary["max_adhesion_utilisation"] <= 1.0 + 1e-9


def test_a_bad_adhesion_is_named_in_the_scenario(tmp_path):
    path = tmp_path / "scenario.yaml"
    path.write_text("general_inputs: {traction_mu: -1}\n")
    with pytest.raises(SpecError, match=r"scenario.yaml: general_inputs.traction_mu: -1 is outside \[0, 1\]"):
        case.run(load_scenario(path).case())
