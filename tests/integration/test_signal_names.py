"""Names that mean what they hold: torque per motor, state of charge as a fraction, every loss
counted once."""

from __future__ import annotations

import math

import numpy as np
import pytest

import railwatt


def test_motor_torque_is_per_motor():
    train = railwatt.load_train("regional_emu_15kv")
    n = train["components"]["motor"]["n"]
    ts = railwatt.simulate(train=train).timeseries
    w = ts["motor_speed_rpm"].to_numpy() * math.pi / 30
    moving = w > 0
    shaft_w = ts["motor_p_in_kw"].to_numpy()[moving] * 1e3
    assert ts["motor_torque_nm"].to_numpy()[moving] == pytest.approx(shaft_w / (n * w[moving]), rel=1e-12)
    # within the motor's own limit (the vehicle's effort curve stays under it here)
    assert ts["motor_torque_nm"].abs().max() <= train["components"]["motor"]["torque_max_nm"]


def test_storage_signals_and_losses_are_named_once():
    r = railwatt.run(train="battery_emu_15kv", charge_sustaining=False).simulation
    ts, s = r.timeseries, r.summary
    for c in ("battery_soc", "battery_soc_by_energy"):
        assert ts[c].between(0.0, 1.0).all(), c
    dt = ts["duration_s"].to_numpy() / 3600

    def kwh(c: str) -> float:
        return float(np.sum(ts[c].to_numpy() * dt))

    # the battery's own losses, and its converter's among the chain's blocks, not both in one
    assert s["storage_losses_kwh"] == pytest.approx(kwh("battery_internal_loss_kw"), rel=1e-9)
    assert s["losses_kwh"]["battery_converter"] == pytest.approx(kwh("battery_converter_loss_kw"), rel=1e-9)
