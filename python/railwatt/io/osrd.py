"""Rolling stock from OSRD (RailJSON, versions 3.x) as a railwatt train.

RailJSON gives the vehicle: ``mass`` kg, ``length`` m, ``max_speed`` m/s, ``inertia_coefficient``
(effective mass over mass), ``rolling_resistance`` (Davis A N, B N/(m/s), C N/(m/s)^2),
``effort_curves.modes[MODE].default_curve`` (speeds m/s, max_efforts N), ``comfort_acceleration``
and ``gamma`` (service braking), m/s2. It carries no traction chain: that comes from a template,
a library train or a train file (its topology, components, wheel and adhesion), with the
ratings of its traction path scaled to the imported train's power.

How each value maps, and what is synthetic, is written into the train's ``source``.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._core import GRAVITY_MPS2 as G
from ..errors import SpecError

#: the library train whose chain an electric mode gets unless ``chain`` is given
DEFAULT_CHAINS = {
    "25000V": "high_speed_25kv",
    "15000V": "regional_emu_15kv",
    "1500V": "intercity_1500v",
    "750V": "metro_750v",
}
#: the supply each RailJSON electrical mode names
SUPPLY_OF_MODE = {
    "25000V": "ac_25kv_50hz",
    "15000V": "ac_15kv_16.7hz",
    "3000V": "dc_3000v",
    "1500V": "dc_1500v",
    "750V": "dc_750v",
}
#: components that serve the train's own loads, not traction: their ratings are not scaled
NOT_TRACTION = ("auxiliary_", "onboard_battery_")
KMH = 3.6


@dataclass
class Imported:
    """An imported train: its document, the mode used, and what to look at (implausible values,
    values taken from the template or raised)."""

    train: dict[str, Any]
    mode: str
    warnings: list[str] = field(default_factory=list)


def _number(rs: Mapping[str, Any], key: str, src: str, low: float, high: float, unit: str) -> float:
    v = rs
    for k in key.split("."):
        if not isinstance(v, Mapping) or k not in v:
            raise SpecError([(src, key, "missing")])
        v = v[k]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise SpecError([(src, key, f"{v!r}: expected a number ({unit})")])
    if not low <= v <= high:
        raise SpecError([(src, key, f"{v:g} {unit} is outside [{low:g}, {high:g}] {unit}")])
    return float(v)


def _curve(c: Any, where: str, src: str) -> tuple[list[float], list[float]]:
    """A RailJSON effort curve, checked: speeds rising from 0, efforts not negative."""
    if not isinstance(c, Mapping) or "speeds" not in c or "max_efforts" not in c:
        raise SpecError([(src, where, "expected {speeds, max_efforts}")])
    v, f = c["speeds"], c["max_efforts"]
    if not isinstance(v, list) or not isinstance(f, list) or len(v) < 2:
        raise SpecError([(src, where, "speeds and max_efforts must be lists of at least 2 values")])
    if len(v) != len(f):
        raise SpecError([(src, f"{where}.max_efforts", f"{len(f)} efforts for {len(v)} speeds")])
    try:
        vs, fs = [float(x) for x in v], [float(x) for x in f]
    except (TypeError, ValueError):
        raise SpecError([(src, where, "speeds and max_efforts must be numbers")]) from None
    if not all(math.isfinite(x) for x in vs + fs):
        raise SpecError([(src, where, "speeds and max_efforts must be finite")])
    if any(b <= a for a, b in zip(vs, vs[1:])) or vs[0] < 0:
        raise SpecError([(src, f"{where}.speeds", "must rise from 0 or more")])
    if min(fs) < 0:
        raise SpecError([(src, f"{where}.max_efforts", "must not be negative")])
    return vs, fs


def _envelope(curves: Sequence[tuple[list[float], list[float]]]) -> tuple[list[float], list[float]]:
    """The largest effort of several curves at every speed any of them names (each linear between
    its points and level past its ends, as the train's table is read)."""
    import numpy as np

    speeds = sorted({v for vs, _ in curves for v in vs})
    best = np.max([np.interp(speeds, vs, fs) for vs, fs in curves], axis=0)
    return speeds, [float(x) for x in best]


def _peak_power(vs: Sequence[float], fs: Sequence[float]) -> float:
    """The highest F v of a curve linear between its points, W."""
    best = max(v * f for v, f in zip(vs, fs))
    for (v0, f0), (v1, f1) in zip(zip(vs, fs), zip(vs[1:], fs[1:])):
        s = (f1 - f0) / (v1 - v0)
        if s < 0:
            v = (s * v0 - f0) / (2 * s)
            if v0 < v < v1:
                best = max(best, v * (f0 + s * (v - v0)))
    return best


def _template_power_w(vehicle: Mapping[str, Any]) -> float:
    e = vehicle["traction_effort"]
    if e.get("form") == "parametric":
        return float(e["max_power_kw"]) * 1e3
    return _peak_power([v / KMH for v in e["speed_kmh"]], [f * 1e3 for f in e["force_kn"]])


def pick_mode(rs: Mapping[str, Any], src: str, mode: str | None) -> str:
    """The mode to import: the one asked, else the file's default if electric, else its only
    electric one; a file with no electric mode needs ``mode`` named."""
    modes = (rs.get("effort_curves") or {}).get("modes")
    if not isinstance(modes, Mapping) or not modes:
        raise SpecError([(src, "effort_curves.modes", "no effort curves")])
    if mode is not None:
        if mode not in modes:
            raise SpecError([(src, "effort_curves.modes", f"no mode '{mode}' (its modes: {', '.join(modes)})")])
        return mode
    electric = [m for m, v in modes.items() if isinstance(v, Mapping) and v.get("is_electric")]
    if not electric:
        raise SpecError(
            [
                (
                    src,
                    "effort_curves.modes",
                    f"has no electric mode (only {', '.join(modes)}): railwatt simulates electric traction; "
                    "give --mode thermal to import its effort envelope with an electric chain",
                )
            ]
        )
    default = (rs.get("effort_curves") or {}).get("default_mode")
    return str(default) if default in electric else str(electric[0])


def import_osrd(rolling_stock: str | Path | Mapping[str, Any], mode: str | None = None, chain: Any = None) -> Imported:
    """A railwatt train from a RailJSON rolling stock (a file or its dict). ``mode``: the
    electrical mode (e.g. ``25000V``; default: the file's electric default; ``thermal`` only when
    named); ``chain``: the train (library name, file or dict) whose traction chain it gets
    (default: the library's for the mode's voltage)."""
    from ..api import load_train

    if isinstance(rolling_stock, Mapping):
        rs, src = dict(rolling_stock), "<rolling stock dict>"
    else:
        src = str(rolling_stock)
        try:
            rs = json.loads(Path(rolling_stock).read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise SpecError([(src, "", "no such file")]) from None
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            raise SpecError([(src, "", f"not RailJSON (JSON): {e}")]) from None
    if not isinstance(rs, dict):
        raise SpecError([(src, "", "expected a RailJSON rolling stock (a JSON object)")])
    warnings: list[str] = []
    name = str(rs.get("name") or Path(src).stem)
    mode = pick_mode(rs, src, mode)
    m = rs["effort_curves"]["modes"][mode]
    where = f"effort_curves.modes.{mode}"
    curves = []
    if m.get("default_curve") and (m["default_curve"].get("speeds") or []):
        curves.append(_curve(m["default_curve"], f"{where}.default_curve", src))
    thermal = not m.get("is_electric")
    if thermal or not curves:
        for i, c in enumerate(m.get("curves") or []):
            curves.append(_curve((c or {}).get("curve"), f"{where}.curves[{i}].curve", src))
    if not curves:
        raise SpecError([(src, where, "no effort curve in this mode")])
    speeds, efforts = _envelope(curves) if len(curves) > 1 else curves[0]

    mass = _number(rs, "mass", src, 1000.0, 1e7, "kg")
    length = _number(rs, "length", src, 1.0, 3000.0, "m")
    v_max = _number(rs, "max_speed", src, 1.0, 200.0, "m/s")
    inertia = _number(rs, "inertia_coefficient", src, 1.0, 2.0, "")
    comfort = _number(rs, "comfort_acceleration", src, 0.01, 5.0, "m/s2")
    gamma = _number(rs, "gamma.value", src, 0.01, 5.0, "m/s2")
    res = rs.get("rolling_resistance")
    if not isinstance(res, Mapping) or str(res.get("type", "")).lower() != "davis":
        raise SpecError([(src, "rolling_resistance", "expected {type: davis, A, B, C}")])
    a = _number(rs, "rolling_resistance.A", src, 0.0, 1e6, "N")
    b = _number(rs, "rolling_resistance.B", src, 0.0, 1e5, "N/(m/s)")
    c = _number(rs, "rolling_resistance.C", src, 0.0, 1e5, "N/(m/s)^2")
    if a < 1.0:
        raise SpecError(
            [
                (
                    src,
                    "rolling_resistance.A",
                    f"{a:g} N is implausible for a train of {mass / 1e3:g} t: it looks like a value per kg "
                    "(newer RailJSON files); give the coefficients of the whole train, in N",
                )
            ]
        )
    # a train that its own effort cannot take to its maximum speed on the level, or whose
    # resistance there is a steep gradient's worth, has odd coefficients: name the largest term
    import numpy as np

    r_top = a + b * v_max + c * v_max**2
    f_top = float(np.interp(v_max, speeds, efforts))
    if r_top > f_top or r_top > 0.05 * mass * G:
        terms = {"A": a, "B": b * v_max, "C": c * v_max**2}
        worst = max(terms, key=lambda k: terms[k])
        warnings.append(
            f"{src}: rolling_resistance.{worst}: implausible: the resistance at the maximum speed "
            f"{v_max * KMH:.0f} km/h is {r_top / 1e3:.0f} kN ({r_top / (mass * G) * 1e3:.0f} per mille of the "
            f"weight), above the effort there ({f_top / 1e3:.0f} kN); the train cannot reach its maximum speed"
        )

    template = chain if chain is not None else DEFAULT_CHAINS.get(mode)
    if template is None:
        raise SpecError(
            [
                (
                    src,
                    where,
                    f"no library train runs on '{mode}': give the chain to use (--chain, a library train or a file)",
                )
            ]
        )
    tpl = load_train(template)
    tv = tpl["vehicle"]
    k = _peak_power(speeds, efforts) / _template_power_w(tv)
    components = copy.deepcopy(tpl["components"])
    for comp in components.values():
        if "p_max_kw" in comp and not str(comp.get("kind", "")).startswith(NOT_TRACTION):
            comp["p_max_kw"] = round(float(comp["p_max_kw"]) * k, 6)
    supply = tpl["infrastructure"]["supply"]
    if thermal:
        warnings.append(
            f"{src}: {where}: a thermal mode's effort with the electric chain of {tpl['name']}: railwatt "
            "computes the energy of an electric train that performs as this one"
        )
    elif SUPPLY_OF_MODE.get(mode, supply) != supply:
        warnings.append(
            f"{src}: {where}: the chain of {tpl['name']} is for {supply}, not {SUPPLY_OF_MODE[mode]}: "
            "give --chain a train of that supply"
        )
    # RailJSON's efforts are what the train achieves, adhesion included: railwatt's adhesion limit
    # (on the whole mass) must not cut them
    mu = float(tv["adhesion"]["traction_mu"])
    mu_needed = max(efforts) / (mass * G)
    if mu_needed > mu:
        warnings.append(
            f"{src}: {where}: the effort curve needs an adhesion of {mu_needed:.3f} on the whole mass "
            f"(more than {mu:g}, {tpl['name']}'s): raised to it so as not to cut the curve"
            + ("; implausible for a train" if mu_needed > 0.45 else "")
        )
        mu = mu_needed * (1 + 1e-12)
    table = {
        "form": "table",
        "speed_kmh": [v * KMH for v in speeds],
        "force_kn": [f / 1e3 for f in efforts],
    }
    train = {
        "name": name,
        "description": f"Imported from the OSRD RailJSON rolling stock '{name}', mode {mode}, "
        f"with the traction chain of {tpl['name']}.",
        "source": (
            f"OSRD RailJSON {Path(src).name} (mode {mode}): mass, length, max speed, inertia coefficient, Davis "
            f"A/B/C, effort curve ({'the envelope of the mode' if len(curves) > 1 else 'default_curve'}), comfort "
            f"acceleration, gamma ({rs['gamma'].get('type', 'CONST')}) as the comfort deceleration. From "
            f"{tpl['name']}: topology, components (the traction path's p_max_kw scaled by {k:.4f}, the ratio of "
            f"the peak traction powers), wheel diameter, braking adhesion. Synthetic: the electrodynamic brake "
            f"effort is the traction curve (RailJSON has none); the whole mass is taken as driven, with the "
            f"traction adhesion {mu:.4g}."
        ),
        "topology": tpl.get("topology"),
        "vehicle": {
            "mass_t": mass / 1e3,
            "rotating_mass_factor": round(inertia - 1.0, 12),
            "length_m": length,
            "traction_mass_t": mass / 1e3,
            "wheel_diameter_m": tv["wheel_diameter_m"],
            "max_speed_kmh": v_max * KMH,
            "resistance": {
                "form": "davis",
                "c0_kn": a / 1e3,
                "c1_kn_per_kmh": b / 1e3 / KMH,
                "c2_kn_per_kmh2": c / 1e3 / KMH**2,
            },
            "traction_effort": table,
            "brake_effort": copy.deepcopy(table),
            "adhesion": {"traction_mu": mu, "braking_mu": tv["adhesion"]["braking_mu"]},
            "comfort": {"max_acceleration_mps2": comfort, "max_deceleration_mps2": gamma},
        },
        "components": components,
        "infrastructure": copy.deepcopy(tpl["infrastructure"]),
    }
    if train["topology"] is None:
        del train["topology"]
    from .. import _core
    from .documents import to_json

    problems = _core.validate("train", to_json(train))
    if problems:
        raise SpecError([(src, f"as imported: {path}", msg) for _, path, msg in problems])
    return Imported(train, mode, warnings)


def write_train(imported: Imported, rolling_stock: str, out: str | Path, force: bool = False) -> Path:
    """Writes an imported train as YAML with a header saying where it came from."""
    from .. import __version__
    from .output import write_train_yaml

    header = (
        f"# Imported by railwatt {__version__} from the OSRD RailJSON rolling stock {Path(rolling_stock).name}\n"
        f"# (mode {imported.mode}). This file is yours to edit; where each value comes from: its `source`.\n"
    )
    return write_train_yaml(imported.train, header, out, force)
