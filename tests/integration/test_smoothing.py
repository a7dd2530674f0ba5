"""Smoothing that measures the trace: a planned trip, clean, rounded and noisy, with and without a
40-minute standstill; `auto` finds the rounding and the noise while moving, chooses its window from
them, and gives the clean trip's energy within 3 %."""

from __future__ import annotations

import numpy as np
import pytest

import railwatt

STANDSTILL_S = 2400


@pytest.fixture(scope="module")
def clean():
    p = railwatt.plan(track="regional_140", sample_s=1.0).samples
    return p["time_s"].to_numpy(), p["speed_kmh"].to_numpy()


def variant(t, v, kind, size, standstill, seed=7):
    if kind == "rounded":
        v = np.round(v / size) * size
    elif kind == "noise":
        rng = np.random.default_rng(seed)
        # a recorder reads 0 at standstill and never below
        v = np.where(v > 0, np.maximum(v + rng.normal(0.0, size, len(v)), 0.0), 0.0)
    if standstill:
        t = np.concatenate([np.arange(STANDSTILL_S, dtype=float), t + STANDSTILL_S])
        v = np.concatenate([np.zeros(STANDSTILL_S), v])
    return {"time_s": t, "speed_kmh": v}


def net(profile, smoothing="auto", train=None):
    s = railwatt.simulate(train=train, profile=profile, smoothing=smoothing).summary
    return s["energy_pantograph_net_kwh"], s


FAMILY = [("clean", 0.0)] + [("rounded", q) for q in (0.5, 1.0, 2.0)] + [("noise", s) for s in (0.3, 1.0, 2.0)]


@pytest.mark.parametrize("standstill", [False, True])
@pytest.mark.parametrize("kind,size", FAMILY)
def test_auto_gives_the_clean_energy_within_3_percent(clean, kind, size, standstill):
    want, _ = net(variant(*clean, "clean", 0.0, standstill), "none")
    raw, _ = net(variant(*clean, kind, size, standstill), "none")
    got, s = net(variant(*clean, kind, size, standstill))
    sm = s["smoothing"]
    assert abs(got / want - 1) <= 0.03, f"{kind} {size}: {100 * (got / want - 1):+.2f} % with {sm}"
    if kind == "clean":
        assert not sm["applied"] and got == want
        return
    # unsmoothed, the noise costs far more than 3 %
    assert raw / want - 1 > 0.05
    assert sm["applied"] and sm["window_s"] > 0 and sm["noise_excess_percent"] > 0
    if kind == "rounded":
        assert sm["quantisation_kmh"] == pytest.approx(size, rel=1e-6)
        assert sm["window_s"] == pytest.approx(size / 3.6 / 0.01, rel=1e-6)
    else:
        assert sm["quantisation_kmh"] == 0.0
        assert sm["noise_estimate_kmh"] == pytest.approx(size, rel=0.15)


def test_a_smoothing_that_takes_real_accelerations_says_so():
    # the metro accelerates hard and coasts at once: a 40 s window cuts its peaks
    p = railwatt.plan(train="metro_750v", track="yizhuang_metro", sample_s=1.0).samples
    profile = variant(p["time_s"].to_numpy(), p["speed_kmh"].to_numpy(), "noise", 1.0, False)
    _, s = net(profile, train="metro_750v")
    assert s["smoothing"]["estimated_bias_percent"] < -3
    assert any("estimated_bias_percent" in w and "underestimated" in w for w in s["warnings"])
