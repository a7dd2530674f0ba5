"""The ``railwatt`` command."""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Callable

from . import case as _case
from . import library, options
from .errors import SimulationError, SpecError
from .extras import MissingExtra, matplotlib_pyplot
from .io.output import check_table_path, write_table


def _summary_text(s: dict[str, Any], sources: dict[str, str]) -> str:
    from .labels import label, words

    lines: list[str] = []
    add = lines.append
    add(f"railwatt {s['train']} on {sources['profile']}")
    add(f"  topology {s['topology']}, season {s['season']}, {s['steps']} steps")
    add(f"  distance {s['distance_km']:.2f} km in {s['duration_s']:.0f} s")
    add("")
    add(f"  {'energy':<52} kWh")
    keys = (
        "energy_pantograph_consumed_kwh",
        "energy_pantograph_regenerated_kwh",
        "energy_pantograph_net_kwh",
        "energy_pantograph_net_corrected_kwh",
        "energy_unserved_kwh",
        "energy_wheel_traction_kwh",
        "energy_wheel_braking_kwh",
        "energy_electrodynamic_brake_kwh",
        "energy_friction_brake_kwh",
        "energy_rheostat_kwh",
        "energy_auxiliary_kwh",
        "losses_total_kwh",
        "traction_losses_kwh",
    )
    for key in keys:
        if s[key] is not None and (key != "energy_unserved_kwh" or s[key] > 0):
            add(f"  {label(key):<52} {s[key]:10.2f}")
    add("")
    add(f"  {'losses per block':<52} kWh")
    for k, v in sorted(s["losses_kwh"].items(), key=lambda kv: -kv[1]):
        add(f"  {words(k):<52} {v:10.2f}")
    add("")
    if s["soc_start"] is not None:
        add(
            f"  storage                in {s['energy_storage_charged_kwh']:.2f} kWh, out {s['energy_storage_discharged_kwh']:.2f} kWh,"
            f" losses {s['storage_losses_kwh']:.2f} kWh; SoC {s['soc_start']:.3f} -> {s['soc_end']:.3f} (lowest {s['soc_min']:.3f})"
        )
        add(f"  stored energy change   {s['energy_storage_change_kwh']:.2f} kWh")
    if s["traction_loss_saving_kwh"] != 0.0:
        add(
            f"  switch-off / load distribution saves {s['traction_loss_saving_kwh']:.2f} kWh of motor and inverter losses"
            f" against all drives on ({s['traction_losses_all_on_kwh']:.2f} kWh)"
        )
    add(f"  net consumption        {s['wh_per_km']:.1f} Wh/km, {s['wh_per_tkm']:.2f} Wh/tkm")
    add(
        f"  peak power             {s['peak_pantograph_power_kw']:.0f} kW drawn, {s['peak_regenerated_power_kw']:.0f} kW fed back"
    )
    add(f"  adhesion utilisation   {s['max_adhesion_utilisation']:.2f} at most")
    add(
        f"  balance residuals      pantograph {s['energy_balance_residual']:.1e}, vehicle {s['vehicle_balance_residual']:.1e}"
    )
    sm = s["smoothing"]
    if sm["applied"]:
        add(
            f"  smoothing              {sm['window_s']:.1f} s window, speed changed by {sm['rms_change_kmh']:.2f} km/h RMS (at most {sm['max_change_kmh']:.2f})"
        )
        add(
            f"                         noise {sm['noise_estimate_kmh']:.2f} km/h, rounding {sm['quantisation_kmh']:.2f} km/h;"
            f" noise added {sm['noise_excess_percent']:.1f} % to the acceleration work, smoothing may take {-sm['estimated_bias_percent']:.1f} %"
        )
    for w in s["warnings"]:
        add(f"  warning: {w}")
    for e in s["unserved_events"][:10]:
        add(
            f"    unserved {e['energy_kwh']:.3f} kWh from {e['start_s']:.0f} s to {e['end_s']:.0f} s,"
            f" km {e['start_m'] / 1e3:.3f} to {e['end_m'] / 1e3:.3f}"
        )
    return "\n".join(lines)


#: the other names a flag has always had
ALIASES = {
    "time_margin_percent": ["--margin"],
    "total_time_s": ["--total-time"],
    "charge_max_power_kw": ["--charge-power-kw"],
    "auxiliary_connection": ["--aux-connection"],
}
#: which options each command takes: the simulation's, the planner's, or both
PARTS = {"simulate": ("options",), "plan": ("options", "plan_options"), "run": ("options", "plan_options")}


def _value_type(opt: options.Option) -> Callable[[str], Any]:
    def parse(text: str) -> Any:
        try:
            return options.parse_value(opt, text, f"--{opt.name}")
        except SpecError as e:
            raise argparse.ArgumentTypeError(e.issues[0][2]) from None

    parse.__name__ = opt.kind
    return parse


def _record(ns: argparse.Namespace, opt: options.Option, value: Any, flag: str | None) -> None:
    """Keeps an option given on the command line with the flag it was given as, in order."""
    given = dict(getattr(ns, "given_options", None) or {})
    given[opt.name] = (value, flag or f"--{opt.name}")
    ns.given_options = given


class _Value(argparse.Action):
    def __call__(
        self, parser: argparse.ArgumentParser, ns: argparse.Namespace, values: Any, option_string: str | None = None
    ) -> None:
        _record(ns, self.const, values, option_string)


class _Flag(argparse.BooleanOptionalAction):
    opt: options.Option

    def __call__(
        self, parser: argparse.ArgumentParser, ns: argparse.Namespace, values: Any, option_string: str | None = None
    ) -> None:
        _record(ns, self.opt, not (option_string or "").startswith("--no-"), option_string)


def _option_flags(p: argparse.ArgumentParser, command: str) -> None:
    """A flag for every option of the command's parts, named after the option."""
    g = p.add_argument_group("options (each also as --set options.NAME=VALUE or plan_options.NAME=VALUE)")
    p.set_defaults(given_options=None)
    for opt in options.catalogue().values():
        if opt.path.split(".")[0] not in PARTS[command]:
            continue
        flags = [f"--{opt.name.replace('_', '-')}", *ALIASES.get(opt.name, [])]
        default = "" if opt.default is None else f" (default: {opt.default})"
        help_text = f"{opt.help}{default}".replace("%", "%%")
        dest = f"opt_{opt.name}"
        if opt.kind == "flag":
            action = g.add_argument(*flags, action=_Flag, dest=dest, default=None, help=help_text)
            assert isinstance(action, _Flag)
            action.opt = opt
        elif opt.kind == "choice":
            g.add_argument(
                *flags, action=_Value, const=opt, dest=dest, default=None, choices=opt.choices, help=help_text
            )
        else:
            metavar = "X" if opt.kind == "number" else "|".join(opt.choices) + "|X"
            g.add_argument(
                *flags,
                action=_Value,
                const=opt,
                dest=dest,
                default=None,
                type=_value_type(opt),
                metavar=metavar,
                help=help_text,
            )


def _overrides(a: argparse.Namespace) -> list[options.Override]:
    """The options given as flags (each named by the flag given), then the --set assignments, as
    the case's overrides."""
    given = getattr(a, "given_options", None) or {}
    out = [(options.find(name).path, value, flag) for name, (value, flag) in given.items()]
    return out + _case.parse_sets(a.set)


def _progress(quiet: bool) -> Callable[[str], None]:
    t0 = time.perf_counter()

    def say(msg: str) -> None:
        if not quiet:
            print(f"[{time.perf_counter() - t0:6.2f} s] {msg}", file=sys.stderr, flush=True)

    return say


def _cmd_simulate(a: argparse.Namespace) -> int:
    say = _progress(a.json)
    case = _case.build(
        train=a.train, topology=a.topology, profile=a.profile or library.DEFAULT_PROFILE, overrides=_overrides(a)
    )
    if a.out:
        check_table_path(a.out)
    say(f"simulating {case.train.source} on {case.profile.source if case.profile else ''}")
    # without an output file only the summary is kept: a long profile's time series would be most
    # of the memory
    res = _case.run(case, timeseries=bool(a.out)).simulation
    if a.out:
        write_table(res.timeseries, a.out)
        say(f"time series written to {a.out}")
    print(json.dumps(res.summary, indent=2) if a.json else _summary_text(res.summary, res.inputs.sources))
    return 0


def _plan_text(s: dict[str, Any]) -> str:
    mode = s["mode"] + (f", {s['objective']} objective" if s.get("objective") else "")
    lines = [
        f"railwatt plan of {s['track']} in {mode} mode: {s['distance_km']:.2f} km in {s['duration_s']:.0f} s, "
        f"{s['energy_wheel_traction_kwh']:.1f} kWh traction at the wheel",
        "",
        f"  {'section':<28} {'km':>7} {'scheduled s':>12} {'achieved s':>11} {'all-out s':>10} {'wheel kWh':>10}  mode",
    ]
    for x in s["sections"]:
        sec = f"{x['from']} -> {x['to']}"
        note = f"  (short by {x['shortfall_s']:.1f} s)" if x["shortfall_s"] > 0.5 else ""
        if x.get("time_price_kw") is not None:
            note += f"  (time price {x['time_price_kw']:.0f} kW)"
        lines.append(
            f"  {sec:<28} {x['distance_km']:7.2f} {x['scheduled_s']:12.1f} {x['achieved_s']:11.1f} "
            f"{x['all_out_s']:10.1f} {x['energy_wheel_traction_kwh']:10.2f}  {x['mode']}{note}"
        )
    return "\n".join(lines)


def _cmd_plan(a: argparse.Namespace) -> int:
    say = _progress(a.json)
    case = _case.build(train=a.train, topology=a.topology, track=a.track, overrides=_overrides(a))
    if a.out:
        check_table_path(a.out)
    say(f"planning {case.track.source if case.track else ''}")
    res = _case.plan(case, sample_s=1.0 if a.out else None)
    if a.out and res.samples is not None:
        write_table(res.samples, a.out)
        say(f"trajectory at 1 s written to {a.out}")
    print(json.dumps(res.summary, indent=2) if a.json else _plan_text(res.summary))
    for w in res.summary["warnings"]:
        print(f"  warning: {w}", file=sys.stderr)
    return 0


def _output_formats(
    asked: Sequence[str] | None, defaults: Sequence[str], check: Callable[[Sequence[str]], None]
) -> list[str]:
    """The formats to write, settled before the run: those asked for, checked (known, and their
    extras installed); else the defaults whose extras are installed, the others left out and said so."""
    from .extras import available

    if asked:
        check(asked)
        return list(asked)
    formats, missing = available(list(defaults))
    for line in missing:
        print(f"railwatt: note: {line}", file=sys.stderr)
    return formats


def _cmd_run(a: argparse.Namespace) -> int:
    from .extras import check_formats
    from .report import write_outputs
    from .report.writer import DEFAULT_FORMATS
    from .scenario import load_scenario

    say = _progress(a.json)
    scen = load_scenario(a.scenario)
    case = scen.case(train=a.train, topology=a.topology, track=a.track, profile=a.profile, overrides=_overrides(a))
    what = (
        f"planning {case.track.source} and simulating"
        if case.track
        else f"simulating {case.profile.source if case.profile else ''}"
    )
    asked = [f.strip() for f in a.format.split(",")] if a.format else scen.output["formats"]
    formats = _output_formats(asked, DEFAULT_FORMATS, check_formats) if a.out else list(asked or DEFAULT_FORMATS)
    say(f"scenario {scen.source}: {what}")
    res = _case.run(case, timeseries=bool(a.out))
    plan, sim = res.plan, res.simulation
    say(f"simulated {sim.summary['steps']} steps")
    if a.out:
        files = write_outputs(a.out, formats, sim, plan, scen, progress=say, xlsx_time_step_s=a.xlsx_time_step)
        say(f"wrote {len(files)} files to {a.out}")
    if a.json:
        out = dict(sim.summary)
        if plan is not None:
            out["plan"] = plan.summary
        print(json.dumps(out, indent=2))
    else:
        if plan is not None:
            print(_plan_text(plan.summary))
            print()
        print(_summary_text(sim.summary, dict(sim.inputs.sources)))
    return 0


def _comparison_text(d: dict[str, Any]) -> str:
    from .comparison import HEADLINE

    base = d["baseline"]
    lines = [f"railwatt comparison against {base}", ""]
    for v in d["variants"][1:]:
        lines.append(f"  {v['name']} - {base}")
        for key, name, unit in HEADLINE:
            delta, pct = v["delta"].get(key), v["delta_percent"].get(key)
            if delta is not None:
                lines.append(
                    f"    {name:<52} {delta:+12.3f} {unit:<6}" + (f" ({pct:+.2f} %)" if pct is not None else "")
                )
        lines.append("    where the net difference comes from (kWh):")
        for term, x in v["breakdown_kwh"].items():
            if abs(x) >= 5e-4:
                lines.append(f"      {term:<38} {x:+12.3f}")
    return "\n".join(lines)


def _cmd_compare(a: argparse.Namespace) -> int:
    from .comparison import FORMATS, check_formats, parse_variant, run_variants
    from .scenario import load_scenario

    say = _progress(a.json)
    formats = [f.strip() for f in a.format.split(",")] if a.format else list(FORMATS)
    check_formats(formats)
    common = _overrides(a)
    scenarios = [load_scenario(p) for p in a.scenarios]
    base = scenarios[0] if scenarios else load_scenario(None)
    variants = [(sc.name, sc.case(track=a.track, overrides=common)) for sc in scenarios]
    if not scenarios:
        variants.append(("baseline", base.case(track=a.track, overrides=common)))
    for train in a.train:
        variants.append((train, base.case(train=train, track=a.track, overrides=common)))
    for text in a.variant:
        name, sets = parse_variant(text)
        extra = _case.parse_sets(sets, origin="--variant")
        variants.append((name, base.case(track=a.track, overrides=[*common, *extra])))
    comparison = run_variants(variants, progress=say)
    d = comparison.to_dict()
    if a.out:
        files = comparison.write(a.out, formats)
        say(f"wrote {len(files)} files to {a.out}")
    print(json.dumps(d, indent=2) if a.json else _comparison_text(d))
    return 0


def _cmd_library(a: argparse.Namespace) -> int:
    from .library import catalogue

    if a.action in (None, "list"):
        found = catalogue.entries()
        if getattr(a, "json", False):
            print(json.dumps([e.to_dict() for e in found], indent=2))
            return 0
        print(f"{'kind':<9} {'name':<31} {'description':<64} source")
        for e in found:
            print(f"{e.kind:<9} {e.name:<31} {_clip(e.description, 64):<64} {_clip(e.source, 60)}")
        return 0
    entries = catalogue.find(a.name)
    if not entries:
        raise SpecError([(a.name, "", "no library item of that name (see: railwatt library list)")])
    if a.action == "show":
        for e in entries:
            print(f"{e.kind} {e.name}: {e.path}")
            print(f"  {e.description}")
            if e.source:
                print(f"  source: {e.source}")
            for k, v in e.figures.items():
                if v is not None:
                    print(f"  {k}: {', '.join(map(str, v)) if isinstance(v, list) else v}")
            if a.content:
                print(e.path.read_text(encoding="utf-8") if e.path.suffix != ".xlsx" else "(an Excel workbook)")
        return 0
    for e in entries:
        target = catalogue.export(e, Path(a.dir), a.force)
        print(f"exported {e.kind} {a.name} to {target}: yours to edit")
    return 0


def _clip(text: str, width: int) -> str:
    return text if len(text) <= width else text[: width - 3] + "..."


def _cmd_sweep(a: argparse.Namespace) -> int:
    from .sweep import expand, load_sweep, plot_sweep, plotted, run_sweep

    t0 = time.perf_counter()

    def say(msg: str) -> None:
        print(f"\r[{time.perf_counter() - t0:7.1f} s] {msg}   ", end="", file=sys.stderr, flush=True)

    doc, src = load_sweep(a.sweep, force=a.force)
    names, combos = expand(doc, src)
    # the command plots its results: what that needs is checked before any variant
    matplotlib_pyplot("the sweep's plots", extra="sweep")
    out = a.out or f"{Path(a.sweep).stem}_results"
    print(f"sweep {src}: {len(combos)} variants over {', '.join(names)} -> {out}", file=sys.stderr)
    table = run_sweep(
        a.sweep,
        out,
        workers=a.workers,
        scheduler=a.scheduler,
        in_process=a.in_process,
        resume=a.resume,
        chunk=a.chunk,
        progress=say,
        force=a.force,
    )
    print(file=sys.stderr)
    files = plot_sweep(table, names, out, plotted(doc))
    errors = int((table["status"] != "ok").sum())
    print(f"{len(table)} rows ({errors} errors) in {out}/results.parquet and results.csv; {len(files)} plots")
    return 0 if errors == 0 else 1


def _cmd_schema(a: argparse.Namespace) -> int:
    from .schemas import schema

    text = json.dumps(schema(a.kind), indent=2) + "\n"
    if a.out:
        from .io.atomic import atomic

        atomic(Path(a.out), lambda p: Path(p).write_text(text, encoding="utf-8"))
        print(f"wrote the {a.kind} schema to {a.out}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


def _cmd_import_osrd(a: argparse.Namespace) -> int:
    from .io.osrd import import_osrd, write_train

    imported = import_osrd(a.rolling_stock, mode=a.mode, chain=a.chain)
    for w in imported.warnings:
        print(f"railwatt: warning: {w}", file=sys.stderr)
    target = write_train(imported, a.rolling_stock, a.out, a.force)
    v = imported.train["vehicle"]
    print(
        f"imported {imported.train['name']} (mode {imported.mode}, {v['mass_t']:g} t, {v['max_speed_kmh']:.0f} km/h)"
        f" to {target}: yours to edit; use it with --train {target}"
    )
    return 0


def _cmd_import_opeus(a: argparse.Namespace) -> int:
    from . import __version__
    from .io.opeus import import_opeus
    from .io.output import write_train_yaml

    train = import_opeus(a.folder)
    header = (
        f"# Imported by railwatt {__version__} from the component workbooks in {Path(a.folder).name}/\n"
        "# (the original tool's train data layout). This file is yours to edit.\n"
    )
    target = write_train_yaml(train, header, a.out, a.force)
    print(
        f"imported {train.get('name')} ({len(train['components'])} components) to {target}: "
        f"use it with --train {target}"
    )
    return 0


def _cmd_export_opeus(a: argparse.Namespace) -> int:
    from .io.inputs import load_train
    from .io.opeus import export_opeus

    files = export_opeus(load_train(a.train).doc, a.out, a.force)
    print(f"wrote {len(files)} component workbooks to {a.out}: {', '.join(f.name for f in files)}")
    return 0


def _cmd_network_run(a: argparse.Namespace) -> int:
    from . import network
    from .report.network import NETWORK_DEFAULT_FORMATS, check_network_formats, headline_rows, write_network_outputs

    say = _progress(a.json)
    asked = [f.strip() for f in a.format.split(",")] if a.format else None
    formats = _output_formats(asked, NETWORK_DEFAULT_FORMATS, check_network_formats)
    scen = network.load_network_scenario(a.scenario)
    say(f"network scenario {scen.source}: {len(scen.trains)} trains on {scen.network.source}")
    shown = [-1]

    def progress(done: int, total: int) -> None:
        tenth = 10 * done // max(total, 1)
        if tenth > shown[0]:
            shown[0] = tenth
            say(f"network run: {done} of {total} steps")

    res = network.run(scen, timeseries=bool(a.out), progress=progress)
    if a.out:
        files = write_network_outputs(a.out, formats, res, progress=say)
        say(f"wrote {len(files)} files to {a.out}")
    s = res.summary
    if a.json:
        print(json.dumps(s, indent=2))
        return 0
    print(f"railwatt network run of {scen.name}: {s['trains_count']} trains on {s['network']}")
    print(f"  {s['steps']} steps of {s['time_step_s']:g} s from {s['start_s']:.0f} s to {s['end_s']:.0f} s")
    print("")
    for _, label, value, unit in headline_rows(s):
        print(f"  {label:<40} {value:12.4g} {unit}")
    print("")
    print(f"  {'substation':<22} {'kWh':>10} {'peak kW':>10} {'15 min kW':>10} {'rms A':>8}")
    for sub in s["substations"]:
        print(
            f"  {sub['name']:<22} {sub['energy_kwh']:10.1f} {sub['peak_power_kw']:10.1f}"
            f" {sub['peak_power_15min_kw']:10.1f} {sub['rms_current_a']:8.0f}"
        )
    for w in s["warnings"][:10]:
        print(f"  warning: {w}")
    if len(s["warnings"]) > 10:
        print(f"  ... and {len(s['warnings']) - 10} more warnings (see --json)")
    return 0


def _cmd_network_load_flow(a: argparse.Namespace) -> int:
    from . import network

    if not a.inject:
        raise SpecError([("--inject", "", "give at least one injection, TRACK:KM:KW (kW > 0 drawn, < 0 fed back)")])
    injections = [network.parse_injection(t) for t in a.inject]
    try:
        snap = network.load_flow(a.network, injections)
    except SimulationError as e:
        if a.json:
            print(json.dumps({"converged": False, "error": str(e)}, indent=2))
        raise
    if a.json:
        print(json.dumps(snap, indent=2))
        return 0
    print(f"railwatt load flow of {snap['network'] or a.network or 'the network'}")
    print(f"  {'track':<10} {'km':>8} {'asked kW':>10} {'taken kW':>10} {'voltage V':>10} {'current A':>10}  state")
    for i in snap["injections"]:
        print(
            f"  {i['track']:<10} {i['position_km']:8.3f} {i['power_kw']:10.1f} {i['accepted_kw']:10.1f}"
            f" {i['voltage_v']:10.1f} {i['current_a']:10.1f}  {i['state']}"
        )
    print(f"  {'substation':<22} {'voltage V':>10} {'current A':>10} {'power kW':>10}")
    for sub in snap["substations"]:
        off = "" if sub["in_service"] else "  (out of service)"
        print(f"  {sub['name']:<22} {sub['voltage_v']:10.1f} {sub['current_a']:10.1f} {sub['power_kw']:10.1f}{off}")
    print(
        f"  losses: {snap['losses_kw']:.1f} kW in the lines, {snap['substation_losses_kw']:.1f} kW in the substations"
    )
    return 0


def _cmd_validate(a: argparse.Namespace) -> int:
    from .validation import validate_path

    problems, kind = validate_path(a.path)
    if not problems:
        print(f"{a.path}: a valid {kind}")
        return 0
    for file, path, msg in problems:
        print(f"{file}: {path + ': ' if path else ''}{msg}")
    print(f"{len(problems)} problem{'s' if len(problems) != 1 else ''} in {a.path} ({kind})", file=sys.stderr)
    return 2


def _documents(p: argparse.ArgumentParser, *, profile: bool, track: bool, run: bool = False) -> None:
    verb = "override the scenario's" if run else "the"
    p.add_argument("--train", help=f"{verb} train: a library name or a train file (default: {library.DEFAULT_TRAIN})")
    p.add_argument("--topology", help=f"{verb} topology: T01, T02, T03 or a topology file (default: the train's own)")
    if track:
        p.add_argument(
            "--track",
            required=not run and not profile,
            help=f"{verb} track: a library name or a CSV/XLSX/YAML track file",
        )
    if profile:
        p.add_argument(
            "--profile",
            help=f"{verb} speed profile: a library name or a CSV/XLSX file"
            + ("" if run else f" (default: {library.DEFAULT_PROFILE})"),
        )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="PATH=VALUE",
        help="change a field of any document: train.vehicle.mass_t=140, general_inputs.season=winter, "
        "plan_options.time_margin_percent=8, track.rows[3].speed_limit_kmh=80 (a path without a "
        "document is the train's; repeatable)",
    )
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")


def build_parser() -> argparse.ArgumentParser:
    from . import __version__
    from .sweep import MAX_VARIANTS

    p = argparse.ArgumentParser(prog="railwatt", description="Energy simulation of electric railway vehicles.")
    p.add_argument("--version", action="version", version=f"railwatt {__version__}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an internal error")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("simulate", help="backward energy simulation of a speed profile")
    _documents(s, profile=True, track=False)
    s.add_argument("--out", help="write the time series to this file (.csv, .xlsx or .parquet)")
    _option_flags(s, "simulate")
    s.set_defaults(func=_cmd_simulate)
    pl = sub.add_parser("plan", help="plan a speed profile from a track and its timetable")
    _documents(pl, profile=False, track=True)
    pl.add_argument("--out", help="write the trajectory at 1 s steps to this file (.csv, .xlsx or .parquet)")
    _option_flags(pl, "plan")
    pl.set_defaults(func=_cmd_plan)
    rn = sub.add_parser("run", help="run a scenario: plan (unless it gives a profile), simulate, write the outputs")
    rn.add_argument("scenario", nargs="?", help="scenario file or library name (default: the embedded default)")
    _documents(rn, profile=True, track=True, run=True)
    rn.add_argument("--out", help="write the outputs into this folder")
    rn.add_argument(
        "--xlsx-time-step",
        type=float,
        metavar="S",
        help="the workbook's time series on a grid of S seconds (default: the scenario's, else 1; 0: every step)",
    )
    rn.add_argument(
        "--format",
        help="comma-separated: xlsx,html,csv,parquet,json,png (default: the scenario's, else xlsx,html,csv,json)",
    )
    _option_flags(rn, "run")
    rn.set_defaults(func=_cmd_run)
    cp = sub.add_parser("compare", help="run variants and compare them with the first: deltas and where they come from")
    cp.add_argument("scenarios", nargs="*", help="scenario files or library names, the first the baseline")
    cp.add_argument(
        "--train", action="append", default=[], help="a variant: the (first) scenario with this train (repeatable)"
    )
    cp.add_argument(
        "--variant",
        action="append",
        default=[],
        metavar="NAME:PATH=VALUE[,PATH=VALUE]",
        help="a variant: the (first) scenario with these fields changed, paths as --set (repeatable)",
    )
    cp.add_argument("--track", help="the track of every variant: a library name or a track file")
    cp.add_argument(
        "--set", action="append", default=[], metavar="PATH=VALUE", help="change a field in every variant (repeatable)"
    )
    cp.add_argument("--json", action="store_true", help="print the comparison as one JSON object")
    cp.add_argument("--out", help="write comparison.json, .csv, .xlsx and .html into this folder")
    cp.add_argument("--format", help="comma-separated: json,csv,xlsx,html (default: all)")
    _option_flags(cp, "run")
    cp.set_defaults(func=_cmd_compare)
    lib = sub.add_parser("library", help="the embedded library (and installed ones): list, show, export")
    lsub = lib.add_subparsers(dest="action")
    ls = lsub.add_parser("list", help="the trains, topologies, tracks, profiles and scenarios, described")
    ls.add_argument("--json", action="store_true", help="as one JSON list (kind, name, description, source...)")
    sh = lsub.add_parser("show", help="a library item's description, source and key figures")
    sh.add_argument("name")
    sh.add_argument("--content", action="store_true", help="print the file too")
    ex = lsub.add_parser("export", help="copy a library item into a folder, as a file of your own to edit")
    ex.add_argument("name")
    ex.add_argument("dir")
    ex.add_argument("--force", action="store_true", help="overwrite an existing file")
    lib.set_defaults(func=_cmd_library, action=None)
    sw = sub.add_parser("sweep", help="a parameter study: a base scenario and axes, on a Dask cluster or in-process")
    sw.add_argument("sweep", help="the sweep file (YAML)")
    sw.add_argument("--workers", type=int, default=2, help="workers of the local Dask cluster (or threads in-process)")
    sw.add_argument("--scheduler", help="an existing Dask cluster, tcp://HOST:PORT")
    sw.add_argument("--in-process", action="store_true", help="run in this process on --workers threads, without Dask")
    sw.add_argument("--out", help="results folder (default: SWEEP_results)")
    sw.add_argument(
        "--resume", action="store_true", help="go on with a sweep that stopped: skip the chunks already written"
    )
    sw.add_argument("--chunk", type=int, help="variants per task (default 32)")
    sw.add_argument("--force", action="store_true", help=f"run more than {MAX_VARIANTS:,} variants")
    sw.set_defaults(func=_cmd_sweep)
    from .schemas import KINDS as SCHEMA_KINDS

    sc = sub.add_parser("schema", help="the JSON Schema of a document kind, for editors")
    sc.add_argument("kind", choices=SCHEMA_KINDS)
    sc.add_argument("--out", help="write it to this file (default: print it)")
    sc.set_defaults(func=_cmd_schema)
    im = sub.add_parser("import", help="read rolling stock from another tool's files")
    isub = im.add_subparsers(dest="source", required=True)
    io = isub.add_parser("osrd", help="an OSRD RailJSON rolling stock as a railwatt train")
    io.add_argument("rolling_stock", help="the RailJSON file (JSON)")
    io.add_argument("--out", required=True, help="the train file to write (YAML)")
    io.add_argument("--mode", help="the effort curves' mode, e.g. 25000V (default: the file's electric default)")
    io.add_argument(
        "--chain", help="the train whose traction chain it gets: a library name or a file (default: by the mode)"
    )
    io.add_argument("--force", action="store_true", help="overwrite an existing file")
    io.set_defaults(func=_cmd_import_osrd)
    iop = isub.add_parser("opeus", help="a folder of component workbooks (C00_vehicle.xlsx ...) as a railwatt train")
    iop.add_argument("folder", help="the folder of the train's component workbooks")
    iop.add_argument("--out", required=True, help="the train file to write (YAML)")
    iop.add_argument("--force", action="store_true", help="overwrite an existing file")
    iop.set_defaults(func=_cmd_import_opeus)
    exp = sub.add_parser("export", help="write a train in another tool's files")
    esub = exp.add_subparsers(dest="target", required=True)
    eop = esub.add_parser("opeus", help="a train as a folder of component workbooks, the original tool's layout")
    eop.add_argument("train", help="a library train or a train file")
    eop.add_argument("--out", required=True, help="the folder to write")
    eop.add_argument("--force", action="store_true", help="replace a folder that is not empty")
    eop.set_defaults(func=_cmd_export_opeus)
    nw = sub.add_parser("network", help="many trains on one DC supply: run them, or solve one snapshot")
    nsub = nw.add_subparsers(dest="action", required=True)
    nr = nsub.add_parser("run", help="run a network scenario: every train planned and stepped with the network")
    nr.add_argument("scenario", nargs="?", help="network scenario file or library name (default: the embedded one)")
    nr.add_argument("--out", help="write the outputs into this folder")
    nr.add_argument("--format", help="comma-separated: json,csv,xlsx,html,png (default: json,csv,xlsx,html)")
    nr.add_argument("--json", action="store_true", help="print the network's summary as one JSON object")
    nr.set_defaults(func=_cmd_network_run)
    lf = nsub.add_parser("load-flow", help="one snapshot of a network with constant-power injections")
    lf.add_argument("network", nargs="?", help="network file or library name (default: the embedded metro network)")
    lf.add_argument(
        "--inject",
        action="append",
        default=[],
        metavar="TRACK:KM:KW",
        help="a constant power at a point of a track, kW > 0 drawn, < 0 fed back (repeatable)",
    )
    lf.add_argument("--json", action="store_true", help="print the snapshot as one JSON object")
    lf.set_defaults(func=_cmd_network_load_flow)
    va = sub.add_parser("validate", help="check a train, topology, track, profile or scenario and list every problem")
    va.add_argument("path")
    va.set_defaults(func=_cmd_validate)
    return p


def main(argv: list[str] | None = None) -> int:
    """The command: exit 0 when done, 2 for invalid input, 3 for a run that failed, 130 when
    interrupted; one line per problem, a traceback only with ``--debug``."""
    args = build_parser().parse_args(argv)
    command: Callable[[argparse.Namespace], int] = args.func
    try:
        return command(args)
    except SpecError as e:
        for line in str(e).splitlines():
            print(f"railwatt: error: {line}", file=sys.stderr)
        return 2
    except SimulationError as e:
        print(f"railwatt: simulation failed: {e}", file=sys.stderr)
        return 3
    except MissingExtra as e:
        print(f"railwatt: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("railwatt: interrupted", file=sys.stderr)
        return 130
    except OSError as e:
        if args.debug:
            raise
        print(f"railwatt: error: {e.filename or ''}: {e.strerror or e}", file=sys.stderr)
        return 2
    except MemoryError:
        print("railwatt: error: out of memory: the input is larger than this machine can run", file=sys.stderr)
        return 3
    except Exception as e:  # not railwatt's own: one line, the traceback with --debug
        if args.debug:
            raise
        print(
            f"railwatt: internal error: {type(e).__name__}: {e} (run with --debug for the traceback, and "
            "please report it)",
            file=sys.stderr,
        )
        return 3


if __name__ == "__main__":
    sys.exit(main())
