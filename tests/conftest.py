import os

import pytest
from hypothesis import settings

import railwatt

# Property tests draw the same examples on every run, CI included, so that a run's outcome depends
# on the code only; RAILWATT_RANDOM_TESTS=1 draws new ones.
settings.register_profile("railwatt", derandomize=not os.environ.get("RAILWATT_RANDOM_TESTS"), database=None)
settings.load_profile("railwatt")


@pytest.fixture(scope="session")
def default_result():
    return railwatt.simulate()


def assert_balanced(summary):
    assert summary["energy_balance_residual"] <= 1e-9, summary["energy_balance_residual"]
    assert summary["vehicle_balance_residual"] <= 1e-9, summary["vehicle_balance_residual"]


def edited_track(folder, column, value, name="regional_140"):
    """A copy of a library track in ``folder`` with ``column`` (added if missing) set in every row
    to ``value(row)``, the row a dict of its cells; its path."""
    import csv
    from pathlib import Path

    source = Path(railwatt.__file__).parent / "library" / "tracks" / f"{name}.csv"
    rows = list(csv.DictReader(source.open()))
    path = Path(folder) / f"{name}_{column}.csv"
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, list(dict.fromkeys([*rows[0].keys(), column])))
        w.writeheader()
        w.writerows({**r, column: value(r)} for r in rows)
    return path
