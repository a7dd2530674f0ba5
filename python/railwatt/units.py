"""The unit of a field, read off its name: railwatt's names end in their unit (``mass_t``,
``p_max_kw``, ``speed_kmh``, ``energy_kwh``). The one rule of it, for every file and page that
shows a unit beside a value."""

from __future__ import annotations

#: name suffix -> unit as a person writes it; the longest matching suffix wins
SUFFIX_UNITS: dict[str, str] = {
    "_kwh": "kWh",
    "_kw": "kW",
    "_w": "W",
    "_kn": "kN",
    "_n": "N",
    "_nm": "N m",
    "_kn_per_kmh": "kN/(km/h)",
    "_kn_per_kmh2": "kN/(km/h)²",
    "_kn_per_t": "kN/t",
    "_kn_per_t_kmh": "kN/(t km/h)",
    "_kn_per_t_kmh2": "kN/(t (km/h)²)",
    "_kmh": "km/h",
    "_mps": "m/s",
    "_mps2": "m/s²",
    "_rpm": "rpm",
    "_t": "t",
    "_kg": "kg",
    "_m": "m",
    "_km": "km",
    "_m2": "m²",
    "_s": "s",
    "_h": "h",
    "_v": "V",
    "_a": "A",
    "_ah": "Ah",
    "_ohm": "Ω",
    "_f": "F",
    "_j": "J",
    "_pu": "pu",
    "_percent": "%",
    "_permille": "‰",
    "_permille_m": "‰ m",
    "_ohm_per_km": "Ω/km",
}

#: names whose unit is not their suffix
NAMED_UNITS = {"cell_v_min": "V", "cell_v_max": "V", "wh_per_km": "Wh/km", "wh_per_tkm": "Wh/(t km)"}

_BY_LENGTH = sorted(SUFFIX_UNITS, key=len, reverse=True)


def unit_of(name: str) -> str:
    """The unit of a field or key (``""`` for a number without one): the last dotted part's suffix."""
    last = name.rsplit(".", 1)[-1]
    if last in NAMED_UNITS:
        return NAMED_UNITS[last]
    for suffix in _BY_LENGTH:
        if last.endswith(suffix) and len(last) > len(suffix):
            return SUFFIX_UNITS[suffix]
    return ""
