"""Many trains on one power supply: the load flow of a DC traction network (``load_flow``).

A network file (YAML or JSON, or a library name such as ``yizhuang_metro_dc``) gives the system's
voltages, the tracks with their contact-line and rail resistances, cross-bonds and substations; the
core solves it (see ``railwatt_core::network``)."""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from . import _core
from .errors import SimulationError, SpecError
from .io.documents import to_json
from .io.inputs import Loaded, load_document

#: what an injection is given as: (track, position_km, power_kw), or a dict with those keys
InjectionLike = Sequence[Any] | Mapping[str, Any] | str


def load_network(network: str | Path | Mapping[str, Any] | None = None) -> Loaded:
    """A network from a library name, a path or a dict (default: the embedded metro network)."""
    from . import library

    return load_document("networks", network, library.DEFAULT_NETWORK, "network")


def parse_injection(text: str) -> tuple[str, float, float]:
    """``TRACK:KM:KW`` (kW > 0 drawn, < 0 fed back) as a tuple; the track name may hold colons."""
    parts = text.rsplit(":", 2)
    try:
        if len(parts) != 3 or not parts[0]:
            raise ValueError
        return parts[0], float(parts[1]), float(parts[2])
    except ValueError:
        raise SpecError([("--inject", text, "expected TRACK:KM:KW, e.g. up:3.5:2000")]) from None


def _injection(i: InjectionLike, k: int) -> tuple[str, float, float]:
    if isinstance(i, str):
        return parse_injection(i)
    try:
        if isinstance(i, Mapping):
            return str(i["track"]), float(i["position_km"]), float(i["power_kw"])
        track, km, kw = tuple(i)
        return str(track), float(km), float(kw)
    except (KeyError, TypeError, ValueError):
        raise SpecError(
            [("injections", f"[{k}]", "expected (track, position_km, power_kw) or a dict with those keys")]
        ) from None


def load_flow(
    network: str | Path | Mapping[str, Any] | None = None, injections: Iterable[InjectionLike] = ()
) -> dict[str, Any]:
    """One snapshot of the network with constant-power injections (kW > 0 drawn, < 0 fed back):
    a dict with ``injections`` (track, position_km, power_kw, voltage_v, current_a, accepted_kw,
    state), ``substations`` (name, voltage_v, current_a, power_kw, grid_power_kw, loss_kw),
    ``losses_kw`` (contact lines and rails), ``converged``. Raises ``SimulationError`` when the
    network has no solution for them."""
    net = load_network(network)
    inj = [_injection(i, k) for k, i in enumerate(injections)]
    try:
        out: dict[str, Any] = json.loads(_core.load_flow(to_json(net.doc), inj))
    except _core.SpecError as e:
        raise SpecError([(net.source if d == "network" else d, p, m) for d, p, m in e.args[1]]) from None
    except _core.SimulationError as e:
        raise SimulationError(str(e)) from None
    return out
