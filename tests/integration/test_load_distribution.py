"""Partial switch-off and load distribution from Python and the command line."""

import json
import subprocess
import sys

import railwatt
from conftest import assert_balanced


def test_switches_lower_traction_losses_on_the_default_run():
    base = railwatt.run().simulation.summary
    off = railwatt.run(partial_switch_off=True).simulation
    opt = railwatt.run(partial_switch_off=True, load_distribution=True).simulation
    for r in (off, opt):
        assert_balanced(r.summary)
    assert off.summary["traction_losses_kwh"] < base["traction_losses_kwh"]
    assert opt.summary["traction_losses_kwh"] <= off.summary["traction_losses_kwh"] + 1e-12
    assert (
        abs(off.summary["traction_losses_all_on_kwh"] - base["traction_losses_kwh"])
        < 1e-9 * base["traction_losses_kwh"]
    )
    ts = opt.timeseries
    assert {"active_motors", "group_1_power_kw", "group_2_power_kw"} <= set(ts.columns)
    # group powers add up to the motors' shaft power
    total = ts["group_1_power_kw"] + ts["group_2_power_kw"]
    assert ((total - ts["motor_p_in_kw"]).abs() < 1e-6).all()
    assert set(ts["active_motors"].unique()) <= {0.0, 2.0, 4.0}


def test_cli_switches():
    r = subprocess.run(
        [sys.executable, "-m", "railwatt", "run", "--partial-switch-off", "--load-distribution", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["traction_loss_saving_kwh"] > 0


def test_drive_options_save_what_they_say_on_every_library_train():
    """Load distribution (alone) chooses among every number of active groups, zero included, so it
    never loses more than partial switch-off; and no demand (a planned coasting step carries a few
    nW of rounding) switches every group off."""
    for train, track in (
        ("regional_emu_15kv", "regional_140"),
        ("metro_750v", "yizhuang_metro"),
        ("high_speed_25kv", "high_speed_line"),
    ):
        off = railwatt.run(train=train, track=track, partial_switch_off=True).simulation
        dist = railwatt.run(train=train, track=track, load_distribution=True).simulation
        for r in (off, dist):
            assert_balanced(r.summary)
            ts = r.timeseries
            idle = ts["motor_p_in_kw"].abs() < 1e-6
            assert idle.any() and (ts.loc[idle, "active_motors"] == 0.0).all(), train
        assert dist.summary["traction_losses_kwh"] <= off.summary["traction_losses_kwh"] + 1e-9, train
        assert off.summary["traction_loss_saving_kwh"] > 0, train
