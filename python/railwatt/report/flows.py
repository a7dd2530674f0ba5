"""The energy flows of a run along its chain, as the run compiled it (``summary["chain"]``): each
node of the topology with the energy it exchanges with the node it feeds and with the nodes that
feed it, each block's loss leaving it, the wheel below the gearbox and the catenary at the
pantograph, in kWh. Two phases, two diagrams: ``traction`` (the motors driving, coasting or
standing) and ``braking`` (electrodynamic braking). Within a phase each link between two nodes is
the net of the step energies that crossed it, in the direction it went; a node whose children
took more than reached it (a neutral section, a stretch off the wire) is fed that much by
"unserved demand". Every inner node balances: what flows in equals what flows out plus its loss,
the test of the diagram's own data."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ..labels import words

KWH = 1.0 / 3600.0
PHASES = ("traction", "braking")
WHEEL, CATENARY, UNSERVED = "wheel", "catenary", "unserved demand"
LOADS = ("auxiliary_load", "onboard_battery_load")
STORAGE = ("battery", "dlc")

Flow = tuple[str, str, float]


def node_label(node: str) -> str:
    """The label of a diagram's node: a chain id in words, a loss, the wheel, the catenary."""
    if node.startswith("loss:"):
        return f"Loss: {words(node[5:])}"
    if node == CATENARY:
        return "Catenary (pantograph)"
    w = words(node)
    return w[:1].upper() + w[1:]


def _supply_side(ts: pd.DataFrame, node: Mapping[str, Any]) -> np.ndarray | None:
    """The power a node takes from the node it feeds (W sign: + toward the wheel side), kW."""
    i, kind = node["id"], node["kind"]
    for col in (
        f"{i}_p_out_kw",
        f"{i}_out_kw",
        f"{i}_power_kw" if kind in STORAGE else "",
        f"{i}_kw" if kind in LOADS else "",
        "rheostat_kw" if kind == "rheostat" else "",
    ):
        if col and col in ts:
            return ts[col].to_numpy(dtype=float)
    return None


def _loss(ts: pd.DataFrame, node_id: str) -> np.ndarray:
    col = f"{node_id}_loss_kw"
    return ts[col].to_numpy(dtype=float) if col in ts else np.zeros(len(ts))


def _link(out: list[Flow], a: str, b: str, signed_kwh: float) -> None:
    """A link from ``a`` to ``b`` for a positive energy, from ``b`` to ``a`` for a negative one."""
    if signed_kwh > 0:
        out.append((a, b, signed_kwh))
    elif signed_kwh < 0:
        out.append((b, a, -signed_kwh))


def chain_flows(ts: pd.DataFrame, chain: Sequence[Mapping[str, Any]]) -> dict[str, list[Flow]]:
    """The flows of each phase, (source, target, kWh), in the chain's order from the catenary down:
    node ids, ``loss:ID``, ``wheel``, ``catenary``, ``unserved demand``."""
    dt = ts["duration_s"].to_numpy(dtype=float) * KWH
    by_id = {n["id"]: n for n in chain}
    children: dict[str, list[str]] = {n["id"]: [] for n in chain}
    for n in chain:
        if n.get("feeds"):
            children[n["feeds"]].append(n["id"])
    root = next(n["id"] for n in chain if not n.get("feeds"))
    order: list[str] = []
    stack = [root]
    while stack:  # from the pantograph down, each node's children in the chain's order
        i = stack.pop(0)
        order.append(i)
        stack = children[i] + stack
    # every node's powers once, for both phases: what it takes from the node it feeds (none for
    # the pantograph), what its children (and the wheel, below the gearbox) take from it, its loss
    wheel = ts["gearbox_p_in_kw"].to_numpy(dtype=float) if "gearbox_p_in_kw" in ts else np.zeros(len(ts))
    side = {i: _supply_side(ts, by_id[i]) for i in order if i != root}
    below: dict[str, list[tuple[str, np.ndarray]]] = {
        i: [(c, p) for c in children[i] if (p := side[c]) is not None] for i in order
    }
    for i in order:
        if by_id[i]["kind"] == "gearbox":
            below[i].append((WHEEL, wheel))
    loss = {i: _loss(ts, i) for i in order}
    # an inner node whose children took more than reached it and it lost: the rest is unserved
    short: dict[str, np.ndarray] = {}
    for i in order:
        s_node = side.get(i)
        if i != root and below[i] and s_node is not None:
            gap = sum((p for _, p in below[i]), np.zeros(len(ts))) + loss[i] - s_node
            short[i] = np.where(gap > 1e-9, gap, 0.0)
    braking = wheel < 0
    flows: dict[str, list[Flow]] = {}
    for phase, mask in zip(PHASES, (~braking, braking)):
        e = np.where(mask, dt, 0.0)
        out: list[Flow] = []
        for i in order:
            for c, p in below[i]:
                # a link's energy is the net of the steps that crossed it
                _link(out, i, c, float(np.sum(p * e)))
            lost = float(np.sum(loss[i] * e))
            if lost > 0:
                out.append((i, f"loss:{i}", lost))
            unserved = float(np.sum(short[i] * e)) if i in short else 0.0
            if unserved > 1e-12:
                out.append((UNSERVED, i, unserved))
        flows[phase] = [f for f in out if f[2] > 1e-12]
    # the pantograph's node is the catenary's
    return {
        p: [(CATENARY if a == root else a, CATENARY if b == root else b, v) for a, b, v in fl]
        for p, fl in flows.items()
    }


def node_balance(flows: Sequence[Flow]) -> dict[str, float]:
    """Inflow less outflow (losses included) of every node that has both: 0 for a balanced node."""
    inflow: dict[str, float] = {}
    outflow: dict[str, float] = {}
    for a, b, v in flows:
        outflow[a] = outflow.get(a, 0.0) + v
        inflow[b] = inflow.get(b, 0.0) + v
    return {n: inflow[n] - outflow[n] for n in inflow if n in outflow}
