"""A traction chain written apart from the core, in numpy, as an oracle: it reads a topology file
and a train file as they are, and pushes the electrodynamic power at the wheel back to the
pantograph (report 2.2-2.5) with its own interpolation, its own idle rule, its own junction sums
and its own cooling fixed point (plain iteration, where the core runs a secant). It knows
nothing of the core's compiled chain, evaluation order or state. It covers a catenary that takes
everything: no storage, no receptivity limit, no neutral sections."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def efficiency(spec: Any, p_pu: float, w_pu: float) -> float:
    """A constant, a 1-D curve over load or a 2-D map over load and speed: linear between the
    points, held beyond the ends."""
    if isinstance(spec, (int, float)):
        return float(spec)
    x = np.asarray(spec["power_pu"], dtype=float)
    if "speed_pu" not in spec:
        return float(np.interp(p_pu, x, np.asarray(spec["values"], dtype=float)))
    y = np.asarray(spec["speed_pu"], dtype=float)
    z = np.asarray(spec["values"], dtype=float)
    column = np.array([np.interp(w_pu, y, z[i]) for i in range(len(x))])
    return float(np.interp(p_pu, x, column))


def block(c: Mapping[str, Any], p: float, w_pu: float) -> float:
    """Supply-side power of a block of ``n`` equal units loaded with ``p`` in all (eqs. 1-2, idle
    rule of 2.4: per unit motoring max(p / eta, P_idle), generating max(p eta, p + P_idle))."""
    n = c.get("n", 1)
    unit = p / n
    if "p_max_kw" not in c:  # the gearbox: a constant efficiency, no idle losses
        eta = float(c["efficiency"])
        return p / eta if p >= 0 else p * eta
    eta = efficiency(c["efficiency"], abs(unit) / (c["p_max_kw"] * 1e3), w_pu)
    idle = c.get("p_idle_kw", 0.0) * 1e3
    out = max(unit / eta, idle) if unit >= 0 else max(unit * eta, unit + idle)
    return out * n


class ReferenceChain:
    def __init__(self, train: Mapping[str, Any], topology: Mapping[str, Any], season: str) -> None:
        self.train = train
        self.blocks = {b["id"]: b for b in topology["blocks"]}
        self.children: dict[str, list[str]] = {i: [] for i in self.blocks}
        for b in topology["blocks"]:
            if b.get("feeds"):
                self.children[b["feeds"]].append(b["id"])
        self.season = season.replace("-", "_")
        self.root = next(i for i, b in self.blocks.items() if b["kind"] == "pantograph")
        # the cooling demand joins the topology's first auxiliary load (report 2.5.11)
        self.cooling_load = next((b["id"] for b in topology["blocks"] if b["kind"] == "auxiliary_load"), None)
        v = train["vehicle"]
        self.motor = train["components"]["motor"]
        ratio = train["components"]["gearbox"]["ratio"]
        self.rpm_per_mps = 60.0 * ratio / (math.pi * v["wheel_diameter_m"])

    def _data(self, i: str) -> Mapping[str, Any]:
        return self.train["components"][self.blocks[i].get("data", i)]

    def step(self, p_ed_w: float, speed_mps: float) -> tuple[dict[str, float], float]:
        """Every block's supply-side power (W) and the cooling demand (W) at the wheel's
        electrodynamic power ``p_ed_w`` and the train's speed."""
        w_pu = speed_mps * self.rpm_per_mps / self.motor["speed_max_rpm"]
        cooling = 0.0
        for _ in range(200):
            out: dict[str, float] = {}
            self._eval(self.root, p_ed_w, w_pu, cooling, out)
            new = sum(
                self._data(i).get("p_cool", 0.0) * abs(out[i])
                for i in out
                if self.blocks[i]["kind"] not in ("pantograph", "dc_link", "auxiliary_load", "onboard_battery_load")
            )
            if abs(new - cooling) <= 1e-12 * (1.0 + abs(p_ed_w)):
                return out, new
            cooling = new
        raise AssertionError("the cooling demand did not settle")

    def _eval(self, i: str, p_ed: float, w_pu: float, cooling: float, out: dict[str, float]) -> float:
        kind = self.blocks[i]["kind"]
        below = sum(self._eval(c, p_ed, w_pu, cooling, out) for c in self.children[i])
        if kind == "gearbox":
            p = block(self._data(i), p_ed, w_pu)
        elif kind in ("pantograph", "dc_link"):
            p = below
        elif kind == "auxiliary_load":
            p = self._data(i)["power_kw"][self.season] * 1e3 + (cooling if i == self.cooling_load else 0.0)
        elif kind == "onboard_battery_load":
            p = self._data(i)["power_kw"] * 1e3
        elif kind == "rheostat":
            p = 0.0  # the catenary takes all: nothing is dissipated
        else:
            p = block(self._data(i), below, w_pu)
        out[i] = p
        return p
