"""Low-load losses as stated, in a run: a block energised whatever its load never draws less than
its model's no-load loss from its supply side, and never loses less than it while regenerating (the
maps are checked at 1 % load in the core's tests/low_load.rs)."""

from __future__ import annotations

import numpy as np
import pytest

import railwatt

# the regional EMU's stated no-load losses, per unit of rated power (the `source` of each component)
NO_LOAD = {"transformer": 0.008, "line_converter": 0.003, "auxiliary_converter": 0.01}


@pytest.mark.parametrize("block", sorted(NO_LOAD))
def test_no_block_loses_less_than_its_no_load_loss(block):
    train = railwatt.load_train("regional_emu_15kv")
    c = train["components"][block]
    ts = railwatt.simulate(train=train).timeseries
    p_in, loss = ts[f"{block}_p_in_kw"].to_numpy(), ts[f"{block}_loss_kw"].to_numpy()
    no_load = NO_LOAD[block] * c["p_max_kw"] * c["n"] * (1 - 1e-12)
    assert np.all(np.where(p_in >= 0, p_in + loss, loss) >= no_load)


def test_the_transformer_loses_its_no_load_loss_at_standstill():
    ts = railwatt.simulate(train="regional_emu_15kv").timeseries
    standstill = ts["speed_kmh"].to_numpy() == 0
    assert standstill.sum() > 100
    # 0.8 % of 3200 kW, plus the copper loss of the auxiliaries' load
    assert ts["transformer_loss_kw"].to_numpy()[standstill].min() >= 25.6
