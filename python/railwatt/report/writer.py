"""Writing a run's outputs into a folder. Every file is written beside its target under a temporary
name and renamed into place when complete, so an interrupted or failed run never leaves a half-written
file where a good one was, nor a partial file that looks complete."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..errors import SpecError
from ..io.atomic import atomic

if TYPE_CHECKING:
    from ..results import PlanResult, SimulationResult
    from ..scenario import Scenario

FORMATS = ("xlsx", "html", "csv", "parquet", "json", "png")


def write_outputs(
    out_dir: str | Path,
    formats: Sequence[str],
    result: SimulationResult,
    plan: PlanResult | None = None,
    scenario: Scenario | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[Path]:
    """Writes the requested formats; returns the files written."""
    from .. import __version__
    from .tables import section_table, summary_table

    out = Path(out_dir)
    say = progress or (lambda msg: None)
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise SpecError([("--format", unknown[0], f"unknown format (use {', '.join(FORMATS)})")])
    summary = summary_table(result, plan)
    sections = section_table(result, plan)
    inputs = {
        "railwatt_version": __version__,
        "scenario": scenario.document if scenario else None,
        "train": result.inputs.train,
        "topology": result.inputs.topology,
        "track_or_profile": result.inputs.sources.get("profile"),
        "options": result.inputs.options,
    }
    standard = scenario.output.get("standard_output") if scenario else None

    def summary_json(p: str) -> None:
        doc = dict(result.summary)
        if plan is not None:
            doc["plan"] = plan.summary
        doc["sections"] = json.loads(sections.to_json(orient="records"))
        Path(p).write_text(json.dumps(doc, indent=2))

    def workbook(p: str) -> None:
        from .xlsx import write_workbook

        write_workbook(p, result, plan, summary, sections, inputs, standard)

    written = []
    for fmt in formats:
        say(f"writing {fmt}")
        if fmt == "json":
            written.append(atomic(out / "summary.json", summary_json))
        elif fmt == "csv":
            written.append(atomic(out / "timeseries.csv", lambda p: result.timeseries.to_csv(p, index=False)))
            written.append(atomic(out / "sections.csv", lambda p: sections.to_csv(p, index=False)))
        elif fmt == "parquet":
            written.append(atomic(out / "timeseries.parquet", lambda p: result.timeseries.to_parquet(p, index=False)))
        elif fmt == "xlsx":
            written.append(atomic(out / "results.xlsx", workbook))
        elif fmt == "html":
            from .html import write_html

            written.append(atomic(out / "report.html", lambda p: write_html(p, result, plan, sections)))
        elif fmt == "png":
            from .plots import write_pngs

            for name, draw in write_pngs(result, plan):
                written.append(atomic(out / name, draw))
    return written
