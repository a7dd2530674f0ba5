"""Random inputs through the Python front end: a SpecError naming a field, or a balanced result;
never another exception."""

import math

from hypothesis import given, settings
from hypothesis import strategies as st

import railwatt

TRAIN = railwatt.load_train()

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**6), 10**6),
    st.text(max_size=4),
    st.none(),
    st.lists(st.floats(0, 1), max_size=3),
)
fields = st.sampled_from(
    [
        ("vehicle", "mass_t"),
        ("vehicle", "rotating_mass_factor"),
        ("vehicle", "wheel_diameter_m"),
        ("vehicle", "max_speed_kmh"),
        ("components", "gearbox"),
        ("components", "transformer"),
        ("infrastructure", "receptivity_kw"),
        ("vehicle", "adhesion"),
    ]
)


@settings(max_examples=60, deadline=None)
@given(field=fields, value=numbers)
def test_corrupted_trains(field, value):
    import copy

    t = copy.deepcopy(TRAIN)
    t[field[0]][field[1]] = value
    try:
        r = railwatt.simulate(train=t, profile={"time_s": [0.0, 5.0, 10.0], "speed_mps": [0.0, 3.0, 4.0]})
    except railwatt.SpecError as e:
        assert e.issues and all(len(i) == 3 and i[2] for i in e.issues)
    else:
        assert r.summary["energy_balance_residual"] <= 1e-9


@settings(max_examples=40, deadline=None)
@given(speeds=st.lists(st.floats(0, 60), min_size=2, max_size=40), dt=st.floats(0.1, 30), grad=st.floats(-30, 30))
def test_random_profiles_balance(speeds, dt, grad):
    n = len(speeds)
    prof = {"time_s": [i * dt for i in range(n)], "speed_mps": speeds, "gradient_permille": [grad] * n}
    r = railwatt.simulate(profile=prof)
    s = r.summary
    assert s["energy_balance_residual"] <= 1e-9 and s["vehicle_balance_residual"] <= 1e-9
    assert all(math.isfinite(v) for v in r.timeseries.to_numpy().ravel())
