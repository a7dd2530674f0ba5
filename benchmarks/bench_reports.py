"""How long the run's files take to write: the workbook on the 1 s grid and at the native steps,
and the other formats, for the embedded default (Regional 140, coasting) and the high-speed line
planned energy-optimal. Prints ms per file and its size."""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import railwatt
from railwatt.report import section_table, summary_table
from railwatt.report.writer import write_outputs
from railwatt.report.xlsx import write_workbook

CASES = {
    "default (regional_140, coasting)": {},
    "high_speed_line, energy-optimal": {
        "train": "high_speed_25kv",
        "track": "high_speed_line",
        "mode": "energy-optimal",
    },
}


def main() -> None:
    print(f"{'run':<36} {'steps':>7} {'file':<22} {'ms':>8} {'MB':>7}")
    for name, kw in CASES.items():
        r = railwatt.run(**kw)
        sim, plan = r.simulation, r.plan
        summary, sections = summary_table(sim, plan), section_table(sim, plan)
        inputs = {"railwatt_version": railwatt.__version__, "train": sim.inputs.train, "options": sim.inputs.options}
        with tempfile.TemporaryDirectory() as d:
            for step, what in ((1.0, "results.xlsx, 1 s"), (0.0, "results.xlsx, steps")):
                path = Path(d) / f"r{step}.xlsx"
                t = time.perf_counter()
                write_workbook(str(path), sim, plan, summary, sections, inputs, time_step_s=step)
                ms = (time.perf_counter() - t) * 1e3
                print(f"{name:<36} {sim.summary['steps']:>7} {what:<22} {ms:8.0f} {path.stat().st_size / 1e6:7.2f}")
            for fmt in ("html", "csv", "png"):
                out = Path(d) / fmt
                t = time.perf_counter()
                files = write_outputs(out, [fmt], sim, plan)
                ms = (time.perf_counter() - t) * 1e3
                size = sum(f.stat().st_size for f in files) / 1e6
                print(f"{name:<36} {sim.summary['steps']:>7} {fmt:<22} {ms:8.0f} {size:7.2f}")


if __name__ == "__main__":
    main()
