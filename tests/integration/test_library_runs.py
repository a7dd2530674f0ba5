"""Every library train on a library track of its category, in every trajectory mode; each run's
summary the same to the bit as the one kept in tests/data/golden_summaries.json."""

import json
from pathlib import Path

import pytest
from golden_cases import LIBRARY_CASES, MODES, SIMULATED, key

import railwatt

GOLDEN = json.loads((Path(__file__).resolve().parents[1] / "data" / "golden_summaries.json").read_text())


def assert_same(got: dict, want: dict, where: str) -> None:
    """Every key of the kept summary, with the same value (floats to the bit)."""
    for k, v in want.items():
        assert k in got, f"{where}: {k} is missing"
        if isinstance(v, dict) and k != "smoothing":
            assert_same(got[k], v, f"{where}: {k}")
        else:
            assert got[k] == v, f"{where}: {k}: {got[k]!r} != {v!r}"


@pytest.mark.parametrize("train,track,band", LIBRARY_CASES)
@pytest.mark.parametrize("mode", MODES)
def test_library_train_runs(train, track, band, mode):
    r = railwatt.run(train=train, track=track, mode=mode)
    s = r.simulation.summary
    golden = GOLDEN[key("run", train, track, mode)]
    assert_same(s, golden["simulation"], f"{train} on {track} ({mode})")
    assert_same(r.plan.summary, golden["plan"], f"plan of {train} on {track} ({mode})")
    assert s["energy_balance_residual"] <= 1e-9 and s["vehicle_balance_residual"] <= 1e-9
    assert s["traction_limit_exceeded_steps"] == 0
    lo, hi = band
    assert lo <= s["wh_per_tkm"] <= hi, f"{train} on {track} ({mode}): {s['wh_per_tkm']:.1f} Wh/tkm"
    for sec in r.plan.summary["sections"]:
        if mode != "all-out" and sec["all_out_s"] < sec["scheduled_s"]:
            assert abs(sec["achieved_s"] - sec["scheduled_s"]) <= 1.0


def test_every_library_item_is_valid():
    import subprocess
    import sys

    from railwatt import library

    for kind in ("trains", "topologies", "tracks", "scenarios"):
        for name, path in library.items(kind).items():
            r = subprocess.run(
                [sys.executable, "-m", "railwatt", "validate", str(path)], capture_output=True, text=True, timeout=60
            )
            assert r.returncode == 0, (name, r.stdout, r.stderr)


@pytest.mark.parametrize(
    "train,switches", SIMULATED, ids=[f"{t}-{json.dumps(s, sort_keys=True)}" for t, s in SIMULATED]
)
def test_simulations_are_unchanged_to_the_bit(train, switches):
    s = railwatt.simulate(train=train, **switches).summary
    assert_same(s, GOLDEN[key("simulate", train, json.dumps(switches, sort_keys=True))]["simulation"], train)
