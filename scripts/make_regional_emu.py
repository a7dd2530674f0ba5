"""Writes the embedded default train, python/railwatt/library/trains/regional_emu_15kv.yaml.

Vehicle data are those of the Stadler FLIRT (TPF) parameter set of TTOBench v1.5 (BSD-2-Clause,
nuorail/ttobench, trains/CH_Stadler_FLIRT_TPF.json); its quadratic resistance coefficient is stored
doubled there and is halved here. Everything else is synthetic: the efficiency maps come from the
simple per-unit loss models below, with parameters chosen so that motor and inverter together reach
about 0.93 at rated load and high speed, and gearbox to DC link about 0.90, the constant traction
efficiency TTOBench assumes for this train; the 16.7 Hz transformer loses several per cent. Run it again after changing a model.
"""

from pathlib import Path

import yaml

from railwatt.schemas import modeline

OUT = Path(__file__).resolve().parents[1] / "python/railwatt/library/trains/regional_emu_15kv.yaml"

# the drives' 2-D maps start at 5 % load (below it the idle rule of report 2.4 governs: a drive
# without demand is not magnetised, and a magnetised one at low torque is beyond the method's
# scalar idle loss, so the map stays continuous at zero); the 1-D maps of blocks energised whatever
# their load are dense there, so that they follow their loss models down to 0.1 % of rated power
P_GRID = [0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.25]
P_GRID_DENSE = [0.0, 0.001, 0.002, 0.005, 0.01, 0.02] + P_GRID[1:]
W_GRID = [0.0, 0.1, 0.25, 0.5, 0.75, 1.0]


def eta(loss, p, grid=P_GRID):
    """Efficiency p / (p + loss(p)); at p = 0 the value at the first grid point above 0 is used
    (low load is governed by the idle losses, report 2.4)."""
    q = p if p > 0 else grid[1]
    return round(q / (q + loss(q)), 5)


def motor_loss(p, w):
    # per unit of rated power: iron/friction rising with speed, copper ~ torque^2 ~ (p / w)^2 above
    # base speed 0.35, stray ~ p^2
    wb = max(w, 0.35)
    return 0.008 + 0.018 * w + 0.0098 * (p / wb) ** 2 + 0.01 * p * p


def inverter_loss(p, w):
    # Si IGBT: switching ~ current, conduction ~ current^2, slightly higher at low frequency
    return 0.003 + 0.012 * p * (1.1 - 0.1 * w) + 0.008 * p * p


def curve(loss):
    return {"power_pu": list(P_GRID_DENSE), "values": [eta(loss, p, P_GRID_DENSE) for p in P_GRID_DENSE]}


def stated(loss, p_max_kw):
    """The efficiency map of a per-unit loss model and its no-load loss as the idle loss (report
    2.4: the floor of the supply-side power), for a block that is energised whatever its load
    (transformers, line converters, filters, static converters): at zero load it loses what the
    model says, and from 0.1 % of rated power on the map follows the model."""
    return {"efficiency": curve(loss), "p_idle_kw": round(loss(0.0) * p_max_kw, 3)}


def grid2(loss):
    return {
        "power_pu": list(P_GRID),
        "speed_pu": list(W_GRID),
        "values": [[eta(lambda q, w=w: loss(q, w), p) for w in W_GRID] for p in P_GRID],
    }


SYN = "synthetic: {} (scripts/make_regional_emu.py)"

# Full braking, electrodynamic and friction together, as a share of the train's weight (synthetic):
# a passenger train braked on every axle is designed for about 0.15 of its weight, the adhesion that
# brake design relies on; a long loaded freight train in brake position P reaches about 0.045 (some
# 0.44 m/s2 on the level).
BRAKE_SHARE_PASSENGER = 0.15
BRAKE_SHARE_FREIGHT = 0.045


def full_brake_kn(mass_t, share):
    """`vehicle.max_brake_force_kn` of a train of `mass_t` braked with `share` of its weight."""
    return round(mass_t * 9.80665 * share, 1)


def brake_source(vehicle):
    """The source note of `vehicle.max_brake_force_kn`."""
    share = vehicle["max_brake_force_kn"] / (vehicle["mass_t"] * 9.80665)
    return f"full brake force synthetic: {share:.3f} of the weight (scripts/make_regional_emu.py)"


def mass_separated(resistance, mass_t):
    """A Davis resistance (eq. 7) at `mass_t` written as eq. (8) with its rolling terms per tonne and
    its aerodynamic term per train, so that a change of mass changes the rolling resistance: the
    split of Davis (1926, General Electric Review 29, "The tractive resistance of electric
    locomotives and cars"), where the constant and the speed-proportional terms grow with the
    weight and the air term with the frontal area, as in Rochard and Schmid (2000, Proc. IMechE F
    214, "A review of methods to measure and calculate train resistances"). At `mass_t` the force
    is the same. A resistance already in the form of eq. (8) is left as it is."""
    if resistance["form"] != "davis":
        return resistance
    return {
        "form": "mass_separated",
        "k0_kn": 0.0,
        "k1_kn_per_kmh": 0.0,
        "k2_kn_per_t": resistance["c0_kn"] / mass_t,
        "k3_kn_per_t_kmh": resistance["c1_kn_per_kmh"] / mass_t,
        "k4_kn_per_kmh2": resistance["c2_kn_per_kmh2"],
        "k5_kn_per_t_kmh2": 0.0,
        "head_wind_kmh": resistance["head_wind_kmh"],
        "tunnel_factor": resistance["tunnel_factor"],
    }


train = {
    "name": "regional_emu_15kv",
    "description": "Four-car regional EMU on 15 kV 16.7 Hz, topology T01 (FLIRT-like).",
    "source": (
        "vehicle: TTOBench v1.5 CH_Stadler_FLIRT_TPF (BSD-2-Clause), quadratic resistance halved as "
        "documented there; tunnel factor = TTOBench tunnel coefficient (24 m2) / open-air coefficient; "
        "traction mass, wheel diameter, gear ratio, adhesion and every chain component are synthetic, "
        "derived in scripts/make_regional_emu.py"
    ),
    "topology": "T01",
    "vehicle": {
        "mass_t": 122.0,
        "rotating_mass_factor": 0.10,
        "length_m": 58.6,
        "traction_mass_t": 60.0,
        "wheel_diameter_m": 0.86,
        "max_speed_kmh": 160.0,
        "resistance": {
            "form": "davis",
            "c0_kn": 2.37888,
            "c1_kn_per_kmh": 0.01698165,
            "c2_kn_per_kmh2": 0.00046632,
            "head_wind_kmh": 0.0,
            "tunnel_factor": round(0.0011698 / 0.00093264, 4),
        },
        "traction_effort": {"form": "parametric", "max_force_kn": 200.0, "max_power_kw": 2600.0},
        "brake_effort": {"form": "parametric", "max_force_kn": 200.0, "max_power_kw": 2600.0},
        "adhesion": {"traction_mu": 0.35, "braking_mu": 0.25},
        "max_brake_force_kn": full_brake_kn(122.0, BRAKE_SHARE_PASSENGER),
        "comfort": {"max_acceleration_mps2": 1.1, "max_deceleration_mps2": 1.1},
    },
    "components": {
        "gearbox": {
            "kind": "gearbox",
            "ratio": 5.6,
            "efficiency": 0.975,
            "source": SYN.format("typical single-stage axle gear"),
        },
        "motor": {
            "kind": "motor",
            "type": "induction",
            "n": 4,
            "p_max_kw": 650.0,
            "speed_max_rpm": 6000.0,
            "torque_max_nm": 3100.0,
            "efficiency": grid2(motor_loss),
            "p_idle_kw": 0.5,
            "p_cool": 0.004,
            "source": SYN.format("per-unit loss 0.008 + 0.018 w + 0.0098 (p / max(w, 0.35))^2 + 0.01 p^2"),
        },
        "motor_inverter": {
            "kind": "motor_inverter",
            "semiconductor": "si",
            "n": 2,
            "p_max_kw": 1400.0,
            "efficiency": grid2(inverter_loss),
            "p_idle_kw": 0.3,
            "p_cool": 0.003,
            "source": SYN.format("per-unit loss 0.003 + 0.012 p (1.1 - 0.1 w) + 0.008 p^2"),
        },
        "absorption_circuit": {
            "kind": "absorption_circuit",
            "n": 2,
            "p_max_kw": 1500.0,
            "efficiency": 0.998,
            "source": SYN.format("constant efficiency, report eq. 17"),
        },
        "line_converter": {
            "kind": "line_converter",
            "n": 2,
            "p_max_kw": 1500.0,
            **stated(lambda p: 0.003 + 0.01 * p + 0.006 * p * p, 1500.0),
            "p_cool": 0.003,
            "source": SYN.format("per-unit loss 0.003 + 0.01 p + 0.006 p^2"),
        },
        "transformer": {
            "kind": "transformer",
            "n": 1,
            "p_max_kw": 3200.0,
            **stated(lambda p: 0.008 + 0.05 * p * p, 3200.0),
            "p_cool": 0.005,
            "source": SYN.format("16.7 Hz transformer: no-load 0.8 %, copper 5 % at rated power"),
        },
        "e_transformer": {
            "kind": "e_transformer",
            "n": 2,
            "p_max_kw": 1600.0,
            **stated(lambda p: 0.004 + 0.015 * p + 0.01 * p * p, 1600.0),
            "p_cool": 0.003,
            "source": SYN.format("medium-frequency e-transformer incl. rectification: 0.4 % + 1.5 % p + 1 % p^2"),
        },
        "line_inductor": {
            "kind": "line_inductor",
            "n": 1,
            "p_max_kw": 3000.0,
            **stated(lambda p: 0.001 + 0.01 * p * p, 3000.0),
            "source": SYN.format("filter inductor for a DC variant: 0.1 % + 1 % p^2"),
        },
        "auxiliary_converter": {
            "kind": "auxiliary_converter",
            "n": 2,
            "p_max_kw": 120.0,
            **stated(lambda p: 0.01 + 0.02 * p + 0.02 * p * p, 120.0),
            "source": SYN.format("per-unit loss 0.01 + 0.02 p + 0.02 p^2"),
        },
        "auxiliary_load": {
            "kind": "auxiliary_load",
            "power_kw": {"summer": 95.0, "winter": 135.0, "autumn_spring": 55.0},
            "source": SYN.format("HVAC-dominated base load of a four-car EMU per season"),
        },
        "onboard_battery_converter": {
            "kind": "onboard_battery_converter",
            "n": 1,
            "p_max_kw": 25.0,
            "efficiency": 0.9,
            "p_idle_kw": 0.1,
            "source": SYN.format("constant efficiency"),
        },
        "onboard_battery_load": {
            "kind": "onboard_battery_load",
            "power_kw": 8.0,
            "source": SYN.format("lighting, control, passenger sockets"),
        },
        "rheostat_converter": {
            "kind": "rheostat_converter",
            "n": 1,
            "p_max_kw": 2800.0,
            "efficiency": 0.99,
            "source": SYN.format("brake chopper, constant efficiency"),
        },
        "rheostat": {"kind": "rheostat", "p_max_kw": 2800.0, "source": SYN.format("sized for full ED braking")},
    },
    "infrastructure": {"supply": "ac_15kv_16.7hz"},
}


class Dumper(yaml.SafeDumper):
    def ignore_aliases(self, data):
        return True


def _list(d, data):
    flow = all(isinstance(x, (int, float)) for x in data)
    return d.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


Dumper.add_representer(list, _list)

if __name__ == "__main__":
    train["vehicle"]["resistance"] = mass_separated(train["vehicle"]["resistance"], train["vehicle"]["mass_t"])
    train["source"] += "; " + brake_source(train["vehicle"])
    OUT.parent.mkdir(parents=True, exist_ok=True)
    text = "# Generated by scripts/make_regional_emu.py: edit the script, not this file.\n"
    text += modeline("train")
    text += yaml.dump(train, Dumper=Dumper, sort_keys=False, width=110)
    OUT.write_text(text)
    print(f"wrote {OUT}")
