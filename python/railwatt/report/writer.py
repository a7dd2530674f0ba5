"""Writing a run's outputs into a folder. Every file is written beside its target under a temporary
name and renamed into place when complete, so an interrupted or failed run never leaves a half-written
file where a good one was, nor a partial file that looks complete."""

from __future__ import annotations

import datetime
import json
import os
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from ..errors import SpecError, did_you_mean
from ..extras import check_formats
from ..io.atomic import atomic

if TYPE_CHECKING:
    from ..results import PlanResult, SimulationResult
    from ..scenario import Scenario

FORMATS = ("xlsx", "html", "csv", "parquet", "json", "png")
#: what `railwatt run --out` writes when neither the command nor the scenario says
DEFAULT_FORMATS = ("xlsx", "html", "csv", "json")


def write_outputs(
    out_dir: str | Path,
    formats: Sequence[str],
    result: SimulationResult,
    plan: PlanResult | None = None,
    scenario: Scenario | None = None,
    progress: Callable[[str], None] | None = None,
    xlsx_time_step_s: float | None = None,
) -> list[Path]:
    """Writes the requested formats; returns the files written. ``xlsx_time_step_s``: the time
    series' grid in the workbook (the command's, else the scenario's ``output_specification``, else
    1 s; 0: the steps themselves). The files are made in a hidden
    staging folder inside ``out_dir``; only when all are complete are the files of the run that
    wrote the folder before (named by its manifest) removed and the new ones moved in, the manifest
    naming them last. An interrupted run leaves the previous run whole (and its staging folder,
    removed by the next run); a folder never holds the files of two runs."""
    from .. import __version__
    from .tables import section_table, summary_table

    out = Path(out_dir)
    say = progress or (lambda msg: None)
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise SpecError([("--format", unknown[0], f"unknown format (use {', '.join(FORMATS)})")])
    check_formats(formats)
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
    step = xlsx_step(xlsx_time_step_s, scenario)
    if scenario is not None and standard:
        signals = list(result.timeseries.columns)
        missing = [
            (
                scenario.source,
                f"output_specification.standard_output[{j}]",
                f"'{c}' is not a signal of this run{did_you_mean(c, signals)}",
            )
            for j, c in enumerate(standard)
            if c not in signals
        ]
        if missing:
            raise SpecError(missing)

    def summary_json(p: str) -> None:
        doc = dict(result.summary)
        if plan is not None:
            doc["plan"] = plan.summary
        doc["sections"] = json.loads(sections.to_json(orient="records"))
        Path(p).write_text(json.dumps(doc, indent=2))

    def workbook(p: str) -> None:
        from .xlsx import write_workbook

        write_workbook(p, result, plan, summary, sections, inputs, standard, step, say)

    files: list[tuple[str, Callable[[str], object]]] = []
    for fmt in formats:
        if fmt == "json":
            files.append(("summary.json", summary_json))
        elif fmt == "csv":
            files.append(("timeseries.csv", lambda p: result.timeseries.to_csv(p, index=False)))
            files.append(("sections.csv", lambda p: sections.to_csv(p, index=False)))
        elif fmt == "parquet":
            files.append(("timeseries.parquet", lambda p: result.timeseries.to_parquet(p, index=False)))
        elif fmt == "xlsx":
            files.append(("results.xlsx", workbook))
        elif fmt == "html":
            from .html import write_html

            files.append(("report.html", lambda p: write_html(p, result, plan, summary, sections)))
        elif fmt == "png":
            from .plots import write_pngs

            files += list(write_pngs(result, plan))
    return publish(out, files, result.inputs.sources, say)


#: the workbook's time grid when neither the command nor the scenario gives one, s
XLSX_TIME_STEP_S = 1.0


def xlsx_step(given: float | None, scenario: Scenario | None) -> float:
    """The workbook's time grid: as given, else the scenario's, else ``XLSX_TIME_STEP_S``; checked."""
    where, value = "--xlsx-time-step", given
    if value is None and scenario is not None and scenario.output.get("xlsx_time_step_s") is not None:
        where, value = f"{scenario.source}: output_specification.xlsx_time_step_s", scenario.output["xlsx_time_step_s"]
    if value is None:
        return XLSX_TIME_STEP_S
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= 0 or value == float("inf"):
        raise SpecError([(where, "", f"{value!r}: give a time step in seconds (0: the steps themselves)")])
    return float(value)


def publish(
    out_dir: str | Path,
    files: Sequence[tuple[str, Callable[[str], object]]],
    sources: dict[str, str],
    say: Callable[[str], None],
) -> list[Path]:
    """Writes each (name, writer) into a hidden staging folder inside ``out_dir``; when all are
    complete, removes the files of the run that wrote the folder before (named by its manifest),
    moves the new ones in and writes the manifest naming them, last."""
    from .. import __version__

    final = Path(out_dir)
    for left in final.glob(".railwatt-run.partial-*") if final.is_dir() else ():
        shutil.rmtree(left, ignore_errors=True)
    stage = final / f".railwatt-run.partial-{os.getpid()}"
    written = []
    for name, write in files:
        say(f"writing {Path(name).suffix.lstrip('.')} ({name})")
        written.append(atomic(stage / name, write))
    clear_previous_run(final)
    moved = []
    for f in written:
        os.replace(f, final / f.name)
        moved.append(final / f.name)
    shutil.rmtree(stage, ignore_errors=True)
    manifest = {
        "railwatt_version": __version__,
        "written_at": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "inputs": sources,
        "files": [{"name": f.name, "bytes": f.stat().st_size} for f in moved],
    }
    atomic(final / MANIFEST, lambda p: Path(p).write_text(json.dumps(manifest, indent=2) + "\n"))
    return moved


#: the file that names every file of the run that wrote a folder; written last
MANIFEST = "manifest.json"


def clear_previous_run(out: Path) -> None:
    """Removes the files of the run named by the folder's manifest (the manifest first) and the
    temporary files an interrupted run left."""
    if not out.is_dir():
        return
    manifest = out / MANIFEST
    names: list[str] = []
    if manifest.is_file():
        try:
            names = [str(f["name"]) for f in json.loads(manifest.read_text())["files"]]
        except (ValueError, KeyError, TypeError):
            names = []
        manifest.unlink()
    for name in names:
        if "/" not in name and name not in (".", ".."):
            (out / name).unlink(missing_ok=True)
    for tmp in out.glob(".*.part*"):
        if tmp.is_file():
            tmp.unlink(missing_ok=True)
