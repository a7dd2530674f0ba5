"""Comparison of variants: what an innovation saves. Each variant is a case, run as ``run`` runs it;
the first is the baseline. Every figure of the summary is given with its difference to the baseline,
and the difference of the net pantograph energy is broken down term by term of the pantograph
balance (the wheel, each block's losses, the auxiliaries, the rheostat, unserved demand, the
storage), so that the terms add up to it within the runs' balance residuals."""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from . import case as _case
from .errors import SpecError
from .io.atomic import atomic
from .io.output import write_table
from .labels import heading, label, unit, words
from .results import RunResult, derived_figures

# the figures a comparison leads with (labels and units from the label table)
HEADLINE_KEYS = (
    "energy_pantograph_net_kwh",
    "energy_pantograph_net_corrected_kwh",
    "wh_per_km",
    "regenerated_share",
    "peak_pantograph_power_kw",
    "duration_s",
)
HEADLINE = tuple((k, label(k), unit(k)) for k in HEADLINE_KEYS)
FORMATS = ("json", "csv", "xlsx", "html")


@dataclass
class Variant:
    """One variant: its name and its run."""

    name: str
    result: RunResult

    @property
    def summary(self) -> dict[str, Any]:
        s = dict(self.result.simulation.summary)
        s.update(derived_figures(s))
        return s


def breakdown_kwh(s: Mapping[str, Any]) -> dict[str, float]:
    """The terms of the pantograph balance of one run, kWh: the net pantograph energy is their sum
    (within the run's balance residual). Traction at the wheel less what electrodynamic braking
    returns, each block's losses, the auxiliaries, the rheostat, less the demand left unserved, and
    what the storage took at its terminals (charged less discharged)."""
    terms = {
        "wheel traction": s["energy_wheel_traction_kwh"],
        "electrodynamic braking": -s["energy_electrodynamic_brake_kwh"],
    }
    terms.update({f"losses: {k}": v for k, v in sorted(s["losses_kwh"].items())})
    terms["auxiliaries"] = s["energy_auxiliary_kwh"]
    terms["rheostat"] = s["energy_rheostat_kwh"]
    terms["unserved demand"] = -s["energy_unserved_kwh"]
    terms["storage"] = s["energy_storage_charged_kwh"] - s["energy_storage_discharged_kwh"]
    return terms


def _delta(a: Any, b: Any) -> Any:
    """``b - a`` for numbers, key by key for mappings of numbers; ``None`` where either is not one."""
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        return {k: _delta(a.get(k, 0.0), b.get(k, 0.0)) for k in sorted(set(a) | set(b))}
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return b - a
    return None


def _percent(d: Any, a: Any) -> Any:
    if isinstance(d, Mapping):
        return {k: _percent(v, (a or {}).get(k)) for k, v in d.items()}
    if d is None or not isinstance(a, (int, float)) or a == 0:
        return None
    return 100.0 * d / abs(a)


@dataclass
class Comparison:
    """The variants, the first being the baseline."""

    variants: list[Variant]

    @property
    def baseline(self) -> Variant:
        return self.variants[0]

    def to_dict(self) -> dict[str, Any]:
        """``{"baseline": NAME, "variants": [{"name", "summary", "delta", "delta_percent",
        "breakdown_kwh"}]}``: ``delta`` maps each figure of the summary to variant less baseline,
        and ``breakdown_kwh`` gives the difference of each balance term (they add up to
        ``delta["energy_pantograph_net_kwh"]``)."""
        base = self.baseline.summary
        base_terms = breakdown_kwh(base)
        out = []
        for v in self.variants:
            s = v.summary
            delta = {k: _delta(base.get(k), x) for k, x in s.items() if _delta(base.get(k), x) is not None}
            terms = breakdown_kwh(s)
            out.append(
                {
                    "name": v.name,
                    "summary": s,
                    "delta": delta,
                    "delta_percent": {k: _percent(d, base.get(k)) for k, d in delta.items()},
                    "breakdown_kwh": {k: terms.get(k, 0.0) - base_terms.get(k, 0.0) for k in _terms(base_terms, terms)},
                }
            )
        return {"baseline": self.baseline.name, "variants": out}

    def headline(self) -> pd.DataFrame:
        """One row per headline figure: its value in each variant, and each variant's difference
        to the baseline, absolute and in per cent."""
        d = self.to_dict()
        rows = []
        for key, name, u in HEADLINE:
            row: dict[str, Any] = {"figure": name, "unit": u}
            for v in d["variants"]:
                row[v["name"]] = v["summary"].get(key)
            for v in d["variants"][1:]:
                row[f"{v['name']} - {d['baseline']}"] = v["delta"].get(key)
                row[f"{v['name']} - {d['baseline']} [%]"] = v["delta_percent"].get(key)
            rows.append(row)
        table: pd.DataFrame = pd.DataFrame(rows)
        return table

    def breakdown(self) -> pd.DataFrame:
        """Where the difference of the net pantograph energy comes from, kWh: one row per balance
        term, one column per variant against the baseline; the last row is their total."""
        d = self.to_dict()
        names = [v["name"] for v in d["variants"][1:]]
        keys = _terms(*(v["breakdown_kwh"] for v in d["variants"][1:]))
        rows = [
            {"term": _term_label(k), **{n: v["breakdown_kwh"].get(k, 0.0) for n, v in zip(names, d["variants"][1:])}}
            for k in keys
        ]
        rows.append(
            {"term": "Total", **{n: sum(v["breakdown_kwh"].values()) for n, v in zip(names, d["variants"][1:])}}
        )
        table: pd.DataFrame = pd.DataFrame(rows)
        return table

    def losses(self) -> pd.DataFrame:
        """Losses per block side by side, kWh, with each variant's difference to the baseline."""
        per = {v.name: v.summary["losses_kwh"] for v in self.variants}
        blocks = _keys(*per.values())
        base = self.baseline.name
        rows = []
        for b in blocks:
            row: dict[str, Any] = {"block": words(b), **{n: x.get(b, 0.0) for n, x in per.items()}}
            for n in list(per)[1:]:
                row[f"{n} - {base}"] = per[n].get(b, 0.0) - per[base].get(b, 0.0)
            rows.append(row)
        table: pd.DataFrame = pd.DataFrame(rows)
        return table

    def sections(self) -> pd.DataFrame:
        """The net pantograph energy per section side by side, kWh, with each variant's difference to
        the baseline; sections are matched by their place on the line (a variant on another line
        with another number of sections gets no column)."""
        from .report.tables import section_table

        tables = {v.name: section_table(v.result.simulation, v.result.plan) for v in self.variants}
        base = self.baseline.name
        rows: pd.DataFrame = tables[base][["section"]].rename(columns={"section": "Section"})
        key = "energy_pantograph_net_kwh"
        for n, t in tables.items():
            if len(t) == len(rows):
                rows[n] = t[key].to_numpy()
        for n in [n for n in tables if n != base and n in rows]:
            rows[f"{n} - {base}"] = rows[n] - rows[base]
        return rows

    def write(self, out_dir: str | Path, formats: Sequence[str] = FORMATS) -> list[Path]:
        """Writes the comparison into ``out_dir`` (each file atomically): ``comparison.json``,
        ``comparison.csv`` (the headline), ``comparison.xlsx`` (headline, breakdown, losses, sections) and
        ``comparison.html``."""
        check_formats(formats)
        out = Path(out_dir)
        written = []

        def text(body: str) -> Callable[[str], object]:
            return lambda tmp: Path(tmp).write_text(body)

        def workbook(tmp: str) -> None:
            sheets = {
                "Headline": self.headline(),
                "Breakdown": self.breakdown(),
                "Losses": self.losses(),
                "Sections": self.sections(),
            }
            with pd.ExcelWriter(tmp, engine="xlsxwriter") as xl:
                for name, df in sheets.items():
                    df.to_excel(xl, sheet_name=name, index=False)

        if "json" in formats:
            written.append(atomic(out / "comparison.json", text(json.dumps(self.to_dict(), indent=1))))
        if "csv" in formats:
            p = out / "comparison.csv"
            write_table(self.headline(), p)
            written.append(p)
        if "xlsx" in formats:
            written.append(atomic(out / "comparison.xlsx", workbook))
        if "html" in formats:
            written.append(atomic(out / "comparison.html", text(_html(self))))
        return written


def check_formats(formats: Sequence[str]) -> None:
    unknown = [f for f in formats if f not in FORMATS]
    if unknown:
        raise SpecError([("--format", unknown[0], f"unknown format for compare (use {', '.join(FORMATS)})")])
    from .extras import check_formats as check_extras

    check_extras(formats)


def _term_label(term: str) -> str:
    """A balance term as people read it: ``losses: motor_inverter`` -> "Losses: motor inverter"."""
    if term.startswith("losses: "):
        return f"Losses: {words(term[len('losses: ') :])}"
    return term[:1].upper() + term[1:]


def _terms(*maps: Mapping[str, float]) -> list[str]:
    """The balance terms of the maps in the order of :func:`breakdown_kwh`, every block's losses
    together (a block one variant has and another has not included)."""
    keys = _keys(*maps)
    losses = sorted(k for k in keys if k.startswith("losses: "))
    head = [k for k in keys if not k.startswith("losses: ")]
    return head[:2] + losses + head[2:]


def _keys(*maps: Mapping[str, Any]) -> list[str]:
    """The keys of the maps in the order first seen."""
    seen: dict[str, None] = {}
    for m in maps:
        seen.update(dict.fromkeys(m))
    return list(seen)


def _html(c: Comparison) -> str:
    import html

    from .extras import require

    go = require("plotly.graph_objects", "the HTML comparison")

    def table(df: pd.DataFrame) -> str:
        df = df.rename(columns={"figure": "Figure", "unit": "Unit", "term": "Term", "block": "Block"})
        return df.to_html(index=False, float_format=lambda x: f"{x:,.3f}", border=0, na_rep="")

    parts: list[str] = []
    for column in ("speed_kmh", "pantograph_kw"):
        f = go.Figure()
        for v in c.variants:
            ts = v.result.simulation.timeseries
            f.add_scatter(x=ts["position_m"] / 1e3, y=ts[column], name=v.name, mode="lines")
        f.update_layout(
            title=f"{label(column)} over the line", xaxis_title="Position [km]", yaxis_title=heading(column)
        )
        parts.append(f.to_html(full_html=False, include_plotlyjs=not parts, default_width="100%"))
    names = ", ".join(html.escape(v.name) for v in c.variants)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>railwatt comparison: {names}</title>
<style>body{{font-family:system-ui,sans-serif;margin:2em auto;max-width:1320px;padding:0 1em}}
table{{border-collapse:collapse;margin:0.5em 0 1.5em}}
th{{background:#f4f4f4;overflow-wrap:anywhere;max-width:10em;vertical-align:bottom}}
th,td{{padding:3px 8px;text-align:right;border-bottom:1px solid #ddd;font-variant-numeric:tabular-nums}}
td:first-child{{text-align:left;white-space:nowrap}}</style></head><body>
<h1>railwatt comparison: {names}</h1>
<p>Baseline: {html.escape(c.baseline.name)}. Differences are variant less baseline.</p>
<h2>Headline</h2>{table(c.headline())}
<h2>Where the difference comes from (kWh)</h2>{table(c.breakdown())}
<h2>Losses per block (kWh)</h2>{table(c.losses())}
<h2>Net energy at the pantograph per section (kWh)</h2>{table(c.sections())}
{"".join(parts)}
</body></html>
"""


def run_variants(
    variants: Sequence[tuple[str, _case.Case]], progress: Callable[[str], None] | None = None
) -> Comparison:
    """Runs each named case; the first is the baseline. Names must be distinct, there must be at
    least two, and every variant is checked before the first runs."""
    names = [n for n, _ in variants]
    if len(names) < 2:
        raise SpecError([("compare", "variants", f"a comparison needs at least two variants, got {len(names)}")])
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise SpecError([("compare", "variants", f"variant names must differ: {', '.join(twice)} given twice")])
    # every variant checked before any runs
    problems = [(f"variant {name}: {f}", p, m) for name, case in variants for f, p, m in _case.validate(case)]
    if problems:
        raise SpecError(problems)
    out = []
    for i, (name, case) in enumerate(variants):
        if progress:
            progress(f"variant {i + 1} of {len(variants)}: {name}")
        out.append(Variant(name, _case.run(case)))
    return Comparison(out)


# a variant given on the command line: NAME:PATH=VALUE[,PATH=VALUE...]; a comma starts a new
# assignment only where a path and "=" follow
_ASSIGNMENTS = re.compile(r",(?=\s*[A-Za-z_][\w.\[\]-]*\s*=)")


def parse_variant(text: str) -> tuple[str, list[str]]:
    """``NAME:PATH=VALUE[,PATH=VALUE]`` as its name and its assignments."""
    name, sep, sets = text.partition(":")
    if not sep or not name.strip() or "=" not in sets:
        raise SpecError([("--variant", text, "expected NAME:PATH=VALUE[,PATH=VALUE...]")])
    return name.strip(), [s.strip() for s in _ASSIGNMENTS.split(sets)]
