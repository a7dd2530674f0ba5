"""Writes tests/data/golden_summaries.json: the summaries of every library run that the regression
test compares to the bit (every library train on its track in every trajectory mode, and on the
example profile with each simulation switch).

Run it only on purpose, when a change of the physics is meant to change the results; the commit
that does so says why. The keys are those of the cases in tests/integration/test_library_runs.py.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import railwatt

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "integration"))
from golden_cases import PLANNED, SIMULATED, key  # noqa: E402


def main() -> None:
    out = {}
    for train, track, mode in PLANNED:
        r = railwatt.run(train=train, track=track, mode=mode)
        out[key("run", train, track, mode)] = {"simulation": r.simulation.summary, "plan": r.plan.summary}
        print(key("run", train, track, mode), file=sys.stderr)
    for train, switches in SIMULATED:
        s = railwatt.simulate(train=train, **switches)
        out[key("simulate", train, json.dumps(switches, sort_keys=True))] = {"simulation": s.summary}
    path = ROOT / "tests" / "data" / "golden_summaries.json"
    path.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")
    print(f"{len(out)} summaries written to {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
