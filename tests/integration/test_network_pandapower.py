"""Snapshots of random DC networks against pandapower's power flow (an independent solver).

pandapower models a DC grid as single conductors against ground, so the networks here give every
track the same rail-to-contact resistance ratio: then the rails' voltages mirror the contact
lines' and each track is exactly its loop (contact plus rail resistance). Substations are
reversible and unlimited, and the voltage window wide, so that both tools solve the same linear
sources with constant-power loads. pandapower solves a DC grid only beside a converter (VSC):
one at zero power is added, and the sources' buses come first (see below)."""

import random
import warnings

import pytest

from railwatt import network

pp = pytest.importorskip("pandapower")


def random_case(rng: random.Random):
    n_tracks = rng.choice([1, 1, 2, 3])
    ratio = rng.uniform(0.5, 2.0)
    nominal = rng.choice([750.0, 1500.0, 3000.0])
    length = rng.uniform(4.0, 30.0)
    tracks = []
    for t in range(n_tracks):
        rc = rng.uniform(0.01, 0.03) * (750.0 / nominal) ** 0.5
        tracks.append({"name": f"t{t}", "contact_ohm_per_km": rc, "rail_ohm_per_km": rc * ratio})
    n_subs = rng.randint(2, 10)
    # spread along the line (with jitter), so that the loads are ones it can carry
    spacing = length / (n_subs - 1)
    positions = [min(max(k * spacing + rng.uniform(-0.3, 0.3) * spacing, 0.0), length) for k in range(n_subs)]
    subs = [
        {
            "name": f"S{k}",
            "position_km": x,
            "no_load_voltage_v": nominal * rng.uniform(1.05, 1.12),
            "internal_resistance_ohm": rng.uniform(0.01, 0.08) * nominal / 750.0,
            "type": "reversible",
            "feedback_efficiency": 1.0,
        }
        for k, x in enumerate(positions)
    ]
    cross = sorted(rng.uniform(0.0, length) for _ in range(rng.randint(0, 3))) if n_tracks > 1 else []
    doc = {
        "name": "random",
        "system": "dc",
        "nominal_voltage_v": nominal,
        "max_voltage_v": 3.0 * nominal,
        "min_voltage_v": 0.1 * nominal,
        "low_voltage_threshold_v": 0.11 * nominal,
        "tracks": tracks,
        "cross_bonds_km": cross,
        "substations": subs,
    }
    injections = [
        (f"t{rng.randrange(n_tracks)}", rng.uniform(-1.0, length + 1.0), rng.uniform(-1.0, 2.0) * nominal / 3.0)
        for _ in range(rng.randint(1, 30))
    ]
    return doc, injections


def pandapower_voltages(doc, injections):
    """The injections' voltages from pandapower, the circuit built here from the network file."""
    net = pp.create_empty_network()
    vb = doc["nominal_voltage_v"] / 1e3
    # the sources' buses first: pandapower 3.5 fails to converge when a DC slack bus comes later
    sources = [pp.create_bus_dc(net, vn_kv=vb) for _ in doc["substations"]]
    bonds = sorted({s["position_km"] for s in doc["substations"]} | set(doc["cross_bonds_km"]))
    bond_bus = {x: pp.create_bus_dc(net, vn_kv=vb) for x in bonds}
    inj_bus = []
    for track in doc["tracks"]:
        sites = [(x, bond_bus[x]) for x in bonds]
        for k, (name, x, _) in enumerate(injections):
            if name == track["name"]:
                sites.append((x, pp.create_bus_dc(net, vn_kv=vb)))
                inj_bus.append((k, sites[-1][1]))
        sites.sort(key=lambda s: s[0])
        r = track["contact_ohm_per_km"] + track["rail_ohm_per_km"]
        for (x0, b0), (x1, b1) in zip(sites, sites[1:]):
            pp.create_line_dc_from_parameters(net, b0, b1, length_km=x1 - x0, r_ohm_per_km=r, max_i_ka=100.0)
    for s, src in zip(doc["substations"], sources):
        pp.create_source_dc(net, src, vm_pu=s["no_load_voltage_v"] / doc["nominal_voltage_v"])
        pp.create_line_dc_from_parameters(
            net,
            src,
            bond_bus[s["position_km"]],
            length_km=1.0,
            r_ohm_per_km=s["internal_resistance_ohm"],
            max_i_ka=100.0,
        )
    for k, bus in inj_bus:
        pp.create_load_dc(net, bus, p_dc_mw=injections[k][2] / 1e3)
    ac = pp.create_bus(net, vn_kv=10.0)
    pp.create_ext_grid(net, ac)
    ac2 = pp.create_bus(net, vn_kv=10.0)
    pp.create_line_from_parameters(net, ac, ac2, 1.0, 0.1, 0.1, 0.0, 1.0)
    idle = pp.create_bus_dc(net, vn_kv=vb)
    pp.create_line_dc_from_parameters(net, bond_bus[bonds[0]], idle, length_km=1.0, r_ohm_per_km=0.01, max_i_ka=100.0)
    pp.create_vsc(
        net, ac2, idle, r_ohm=0.1, x_ohm=1.0, r_dc_ohm=0.1,
        control_mode_ac="q_mvar", control_value_ac=0.0, control_mode_dc="p_mw", control_value_dc=0.0,
    )  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        pp.runpp(net, numba=False, tolerance_mva=1e-9, max_iteration=50)
    volts = net.res_bus_dc.vm_pu * doc["nominal_voltage_v"]
    return {k: float(volts[bus]) for k, bus in inj_bus}


@pytest.mark.parametrize("seed", range(25))
def test_snapshots_agree_with_pandapower(seed):
    rng = random.Random(seed)
    doc, injections = random_case(rng)
    ours = network.load_flow(doc, injections)
    assert all(i["state"] == "free" for i in ours["injections"]), "the case stays inside the voltage window"
    theirs = pandapower_voltages(doc, injections)
    for k, i in enumerate(ours["injections"]):
        assert i["voltage_v"] == pytest.approx(theirs[k], rel=1e-6), (k, i, theirs[k])
