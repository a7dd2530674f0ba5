"""Writes the embedded trains and tracks other than the regional EMU (scripts/make_regional_emu.py)
and the battery EMU (scripts/make_battery_emu.py). Every value is either taken from a source named
next to it, or synthetic with its derivation stated here. Tracks from TTOBench keep their real speed
limits, gradients, curves and stops; their timetables are synthetic: the all-out running time of the
category's reference train planned by railwatt, plus a margin, rounded up to 5 s (the train must be
importable: run after `./dev.sh demo`).

Chain components of every train come from the same per-unit loss models as the regional EMU, sized
by the train's rated power (synthetic, see scripts/make_regional_emu.py).
"""

import copy
import csv
import json
import math
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
LIB = ROOT / "python/railwatt/library"
REF = ROOT.parent / "shared/data/reference"
sys.path.insert(0, str(Path(__file__).parent))
from make_regional_emu import (  # noqa: E402
    BRAKE_SHARE_FREIGHT,
    BRAKE_SHARE_PASSENGER,
    Dumper,
    brake_source,
    full_brake_kn,
    grid2,
    inverter_loss,
    mass_separated,
    motor_loss,
    stated,
)
from railwatt.schemas import modeline  # noqa: E402

SYN = "synthetic: {} (scripts/make_library.py)"


def chain(
    p_kw,
    n_mot,
    n_inv,
    dc_kv=None,
    aux=(60, 90, 40),
    obb=8.0,
    speed_max_rpm=6000.0,
    ratio=5.6,
    torque_nm=None,
    transformer_loss=(0.008, 0.05),
):
    """Components for a chain rated `p_kw` at the wheel; AC (transformer, line converter,
    e-transformer) unless `dc_kv` is given (line inductor)."""
    p_mot = round(p_kw / n_mot / 0.975, 1)
    c = {
        "gearbox": {
            "kind": "gearbox",
            "ratio": ratio,
            "efficiency": 0.975,
            "source": SYN.format("single-stage axle gear"),
        },
        "motor": {
            "kind": "motor",
            "type": "induction",
            "n": n_mot,
            "p_max_kw": p_mot,
            "speed_max_rpm": speed_max_rpm,
            "efficiency": grid2(motor_loss),
            "p_idle_kw": round(0.001 * p_mot, 2),
            "p_cool": 0.004,
            "source": SYN.format("the regional EMU's motor map, scaled by rating"),
        },
        "motor_inverter": {
            "kind": "motor_inverter",
            "semiconductor": "si",
            "n": n_inv,
            "p_max_kw": round(p_mot * n_mot / n_inv * 1.05, 1),
            "efficiency": grid2(inverter_loss),
            "p_idle_kw": 0.3,
            "p_cool": 0.003,
            "source": SYN.format("the regional EMU's inverter map"),
        },
        "auxiliary_converter": {
            "kind": "auxiliary_converter",
            "n": 2,
            "p_max_kw": round(max(aux) * 0.7, 1),
            **stated(lambda p: 0.01 + 0.02 * p + 0.02 * p * p, round(max(aux) * 0.7, 1)),
            "source": SYN.format("static converter"),
        },
        "auxiliary_load": {
            "kind": "auxiliary_load",
            "power_kw": {"summer": aux[0], "winter": aux[1], "autumn_spring": aux[2]},
            "source": SYN.format("HVAC-dominated base load per season, scaled by the train's size"),
        },
        "onboard_battery_converter": {
            "kind": "onboard_battery_converter",
            "n": 1,
            "p_max_kw": obb * 3,
            "efficiency": 0.9,
            "p_idle_kw": 0.1,
            "source": SYN.format("constant efficiency"),
        },
        "onboard_battery_load": {
            "kind": "onboard_battery_load",
            "power_kw": obb,
            "source": SYN.format("control, lighting"),
        },
        "rheostat_converter": {
            "kind": "rheostat_converter",
            "n": 1,
            "p_max_kw": round(p_kw * 1.1),
            "efficiency": 0.99,
            "source": SYN.format("brake chopper"),
        },
        "rheostat": {
            "kind": "rheostat",
            "p_max_kw": round(p_kw * 1.1),
            "source": SYN.format("sized for full ED braking"),
        },
    }
    if torque_nm:
        c["motor"]["torque_max_nm"] = torque_nm
    if dc_kv is None:
        a, b = transformer_loss
        c["absorption_circuit"] = {
            "kind": "absorption_circuit",
            "n": n_inv,
            "p_max_kw": round(p_kw / n_inv * 1.15),
            "efficiency": 0.998,
            "source": SYN.format("constant efficiency, report eq. 17"),
        }
        c["line_converter"] = {
            "kind": "line_converter",
            "n": n_inv,
            "p_max_kw": round(p_kw / n_inv * 1.15),
            **stated(lambda p: 0.003 + 0.01 * p + 0.006 * p * p, round(p_kw / n_inv * 1.15)),
            "p_cool": 0.003,
            "source": SYN.format("four-quadrant converter"),
        }
        c["transformer"] = {
            "kind": "transformer",
            "n": 1,
            "p_max_kw": round(p_kw * 1.25),
            **stated(lambda p: a + b * p * p, round(p_kw * 1.25)),
            "p_cool": 0.005,
            "source": SYN.format(f"no-load {a:.1%}, copper {b:.0%} at rated power"),
        }
    else:
        c["line_inductor"] = {
            "kind": "line_inductor",
            "n": 1,
            "p_max_kw": round(p_kw * 1.2),
            **stated(lambda p: 0.001 + 0.01 * p * p, round(p_kw * 1.2)),
            "source": SYN.format("DC line filter"),
        }
    return c


def davis(a_kn, b, c, tunnel=1.3, wind=0.0):
    return {
        "form": "davis",
        "c0_kn": a_kn,
        "c1_kn_per_kmh": b,
        "c2_kn_per_kmh2": c,
        "head_wind_kmh": wind,
        "tunnel_factor": tunnel,
    }


def train(name, desc, source, topology, vehicle, components, supply, receptivity=None):
    t = {
        "name": name,
        "description": desc,
        "source": source,
        "topology": topology,
        "vehicle": vehicle,
        "components": components,
        "infrastructure": {"supply": supply},
    }
    if receptivity is not None:
        t["infrastructure"]["receptivity_kw"] = receptivity
    return t


def ttob(name):
    return json.loads((REF / "ttobench/trains" / f"{name}.json").read_text())


def trains():
    out = []
    regional = yaml.safe_load((LIB / "trains/regional_emu_15kv.yaml").read_text())
    t2 = copy.deepcopy(regional)
    t2.update(
        name="regional_emu_15kv_etransformer",
        topology="T02",
        description="The regional EMU with a medium-frequency e-transformer in place of transformer and line converter (T02).",
    )
    out.append(t2)

    b = ttob("CN_Beijing_Subway")
    out.append(
        train(
            "metro_750v",
            "Six-car metro on 750 V DC (T03), Beijing subway parameter set.",
            "vehicle: TTOBench v1.5 CN_Beijing_Subway (BSD-2-Clause): mass 278 t, 3100 kW / 310 kN traction, 4333 kW / 260 kN "
            "regenerative braking, 80 km/h, resistance r0 3.9476 kN and r2 0.0022294 kN/(km/h)^2 (not affected by the doubling "
            "noted for other TTOBench trains), no rotating-mass factor given (0.08 assumed, synthetic); length, traction mass, "
            "wheel, comfort limits and the chain synthetic",
            "T03",
            {
                "mass_t": b["mass"]["value"] / 1e3,
                "rotating_mass_factor": 0.08,
                "length_m": 118.0,
                "traction_mass_t": 185.0,
                "wheel_diameter_m": 0.84,
                "max_speed_kmh": 80.0,
                "resistance": davis(
                    b["rolling resistance r0"]["value"], 0.0, b["rolling resistance r2"]["value"], tunnel=1.5
                ),
                "traction_effort": {"form": "parametric", "max_force_kn": 310.0, "max_power_kw": 3100.0},
                "brake_effort": {"form": "parametric", "max_force_kn": 260.0, "max_power_kw": 4333.0},
                "adhesion": {"traction_mu": 0.25, "braking_mu": 0.2},
                "max_brake_force_kn": full_brake_kn(b["mass"]["value"] / 1e3, BRAKE_SHARE_PASSENGER),
                "comfort": {"max_acceleration_mps2": 1.0, "max_deceleration_mps2": 1.0},
            },
            chain(3100, 16, 4, dc_kv=0.75, aux=(110, 120, 60), obb=10, ratio=6.0, speed_max_rpm=4500),
            "dc_750v",
        )
    )

    out.append(
        train(
            "intercity_1500v",
            "Six-car double-deck intercity on 1.5 kV DC (T03), NS VIRM-6 parameter set.",
            "vehicle: TTOBench v1.5 NL_Intercity_VIRM6 (BSD-2-Clause): mass 391 t, rotating mass 6 %, 2157 kW / 213.9 kN "
            "traction, 3616 kW / 142.5 kN regenerative braking, 140 km/h, Davis 5.854 kN, 0.0206 kN/(km/h), "
            "0.001 kN/(km/h)^2, max deceleration 0.66 m/s2; auxiliary 27 kW (ms-eetc simulations, "
            "shared/data/reference/efficiency_and_losses_found.csv) as the autumn/spring load; length, traction mass, "
            "wheel and the chain synthetic",
            "T03",
            {
                "mass_t": 391.0,
                "rotating_mass_factor": 0.06,
                "length_m": 162.0,
                "traction_mass_t": 130.0,
                "wheel_diameter_m": 0.92,
                "max_speed_kmh": 140.0,
                "resistance": davis(5.854, 0.0206, 0.001),
                "traction_effort": {"form": "parametric", "max_force_kn": 213.9, "max_power_kw": 2157.0},
                "brake_effort": {"form": "parametric", "max_force_kn": 142.5, "max_power_kw": 3616.0},
                "adhesion": {"traction_mu": 0.3, "braking_mu": 0.2},
                "max_brake_force_kn": full_brake_kn(391.0, BRAKE_SHARE_PASSENGER),
                "comfort": {"max_acceleration_mps2": 0.8, "max_deceleration_mps2": 0.66},
            },
            chain(2157, 8, 4, dc_kv=1.5, aux=(60, 90, 27), obb=10, ratio=5.0, speed_max_rpm=4500),
            "dc_1500v",
        )
    )

    # freight: a TRAXX P160 AC2 and 20 loaded Facs 124 wagons, railtoolkit values
    loco = yaml.safe_load((REF / "railtoolkit-rolling-stock/traction-unit/Bombardier_Traxx_2_P160.yaml").read_text())[
        "vehicles"
    ][0]
    wag = yaml.safe_load((REF / "railtoolkit-rolling-stock/freight-wagon/Facs124.yaml").read_text())["vehicles"][0]
    n_w = 20
    m_loco, m_wag = loco["mass"], wag["mass"] + wag["load_limit"]
    mass = m_loco + n_w * m_wag
    g = 9.80665

    # specific resistance in per mille of the weight: base + air ((v + 15) / 100)^2, v in km/h
    def abc(m, base, air):
        w = m * g  # kN per per-mille = m[t] * g / 1000 * 1000
        k = w * 1e-3
        return k * (base + air * 0.0225), k * air * 2 * 15 / 1e4, k * air / 1e4

    a1, b1, c1 = abc(m_loco, loco["base_resistance"], loco["air_resistance"])
    a2, b2, c2 = abc(n_w * m_wag, wag["base_resistance"], wag["air_resistance"])
    rot = (m_loco * (loco["rotation_mass"] - 1) + n_w * m_wag * (wag["rotation_mass"] - 1)) / mass
    te = loco["tractive_effort"]
    sampled = te[::5] if te[::5][-1] == te[-1] else te[::5] + [te[-1]]
    speeds = [float(p[0]) for p in sampled]
    forces = [round(p[1] / 1e3, 2) for p in sampled]
    out.append(
        train(
            "freight_traxx_15kv",
            "A Bombardier TRAXX P160 AC2 with 20 loaded Facs 124 wagons on 15 kV 16.7 Hz (T01).",
            "vehicles: railtoolkit rolling-stock-data v2022.06 (CC BY 4.0): Bombardier_Traxx_2_P160 (85 t, 18.9 m, rotating "
            "mass 1.09, base 2.5 and air 6.0 per mille, tractive effort table sampled every 5 km/h) and Facs124 (25 t + 59 t "
            "load, 19.04 m, 100 km/h, rotating mass 1.03, base 1.4 and air 3.9 per mille), their specific resistances "
            "converted to Davis coefficients with the 15 km/h head-wind term and 100 km/h reference speed (our reading of "
            "the railtoolkit formula); electrodynamic brake 150 kN / 5600 kW, the chain and the consist size synthetic",
            "T01",
            {
                "mass_t": round(mass, 1),
                "rotating_mass_factor": round(rot, 4),
                "length_m": round(loco["length"] + n_w * wag["length"], 1),
                "traction_mass_t": float(loco["mass_traction"]),
                "wheel_diameter_m": 1.25,
                "max_speed_kmh": float(wag["speed_limit"]),
                "resistance": davis(round(a1 + a2, 3), round(b1 + b2, 5), round(c1 + c2, 6), tunnel=1.2),
                "traction_effort": {"form": "table", "speed_kmh": speeds, "force_kn": forces},
                "brake_effort": {"form": "parametric", "max_force_kn": 150.0, "max_power_kw": 5600.0},
                "adhesion": {"traction_mu": 0.36, "braking_mu": 0.2},
                "max_brake_force_kn": full_brake_kn(round(mass, 1), BRAKE_SHARE_FREIGHT),
                "comfort": {"max_acceleration_mps2": 0.3, "max_deceleration_mps2": 0.4},
            },
            chain(5600, 4, 4, aux=(30, 35, 25), obb=5, ratio=4.8, speed_max_rpm=4000),
            "ac_15kv_16.7hz",
        )
    )

    hs = chain(8000, 16, 8, aux=(220, 300, 150), obb=20, ratio=2.8, speed_max_rpm=6000, transformer_loss=(0.006, 0.035))
    out.append(
        train(
            "high_speed_25kv",
            "Eight-car high-speed EMU on 25 kV 50 Hz (T01), 300 km/h.",
            "synthetic: a 200 m, 420 t eight-car high-speed EMU of 8 MW and 300 km/h; Davis coefficients of the size "
            "usual for such trains (A 2.7 kN, B 0.033 kN/(km/h), C 0.00065 kN/(km/h)^2: about 70 kN at 300 km/h), not "
            "a specific train's; the 25 kV "
            "50 Hz transformer lighter and more efficient than the 16.7 Hz one (no-load 0.6 %, copper 3.5 %)",
            "T01",
            {
                "mass_t": 420.0,
                "rotating_mass_factor": 0.05,
                "length_m": 200.0,
                "traction_mass_t": 260.0,
                "wheel_diameter_m": 0.92,
                "max_speed_kmh": 300.0,
                "resistance": davis(2.7, 0.033, 0.00065, tunnel=1.6),
                "traction_effort": {"form": "parametric", "max_force_kn": 300.0, "max_power_kw": 8000.0},
                "brake_effort": {"form": "parametric", "max_force_kn": 250.0, "max_power_kw": 9000.0},
                "adhesion": {"traction_mu": 0.3, "braking_mu": 0.2},
                "max_brake_force_kn": full_brake_kn(420.0, BRAKE_SHARE_PASSENGER),
                "comfort": {"max_acceleration_mps2": 0.6, "max_deceleration_mps2": 0.7},
            },
            hs,
            "ac_25kv_50hz",
        )
    )

    tram = chain(560, 4, 2, dc_kv=0.75, aux=(35, 45, 15), obb=3, ratio=6.5, speed_max_rpm=4500)
    tram["dlc"] = {
        "kind": "dlc",
        "n_series": 14,
        "n_parallel": 3,
        "module_capacitance_f": 165.0,
        "module_esr_ohm": 0.0063,
        "module_u_min_v": 24.0,
        "module_u_max_v": 48.0,
        "module_i_max_a": 400.0,
        "soc_initial": 0.8,
        "source": "Maxwell BMOD0165 P048 (165 F, 6.3 mOhm ESR, 48 V rated; datasheet doc 1009365.13, "
        "shared/data/reference/storage_components_found.csv); 14 x 3 bank, usable window half to "
        "full voltage and the 400 A module current (of its 1900 A peak) synthetic",
    }
    tram["dlc_converter"] = {
        "kind": "dlc_converter",
        "n": 1,
        "p_max_kw": 600.0,
        "efficiency": 0.97,
        "p_idle_kw": 0.3,
        "source": SYN.format("DC/DC converter"),
    }
    out.append(
        train(
            "tram_dlc_750v",
            "Five-module low-floor tram on 750 V DC (T03) with a double-layer capacitor at the DC link.",
            "synthetic vehicle: a 32 m, 42 t tram of 560 kW and 70 km/h with resistance of the usual size for such "
            "vehicles; DLC modules Maxwell BMOD0165 P048 (cited at the component)",
            "T03",
            {
                "mass_t": 42.0,
                "rotating_mass_factor": 0.1,
                "length_m": 32.0,
                "traction_mass_t": 28.0,
                "wheel_diameter_m": 0.6,
                "max_speed_kmh": 70.0,
                "resistance": davis(0.8, 0.006, 0.00025),
                "traction_effort": {"form": "parametric", "max_force_kn": 48.0, "max_power_kw": 560.0},
                "brake_effort": {"form": "parametric", "max_force_kn": 48.0, "max_power_kw": 700.0},
                "adhesion": {"traction_mu": 0.2, "braking_mu": 0.2},
                "max_brake_force_kn": full_brake_kn(42.0, BRAKE_SHARE_PASSENGER),
                "comfort": {"max_acceleration_mps2": 1.2, "max_deceleration_mps2": 1.2},
            },
            tram,
            "dc_750v",
            receptivity=300.0,
        )
    )
    return out


def ttob_track(name, stop_names, mode_train, margin, dwell_min, first_limit_only=False):
    """A TTOBench line in the layout of the manual's Table 1."""
    d = json.loads((REF / "ttobench/tracks" / f"{name}.json").read_text())
    stops = d["stops"]["values"]
    length = stops[-1]
    bps = {0.0}
    for key in ("speed limits", "gradients"):
        bps |= {float(p[0]) for p in d.get(key, {}).get("values", [])}
    for p in d.get("curvatures", {}).get("values", []):
        bps.add(float(p[0]))
    bps |= {float(s) for s in stops}
    pts = sorted(x for x in bps if x <= length)

    def at(key, x, default):
        v = default
        for p in d.get(key, {}).get("values", []):
            if p[0] <= x + 1e-9:
                v = p[1:] if key == "curvatures" else p[1]
        return v

    h = d.get("altitude", {}).get("value", 0.0)
    rows = []
    for i, x in enumerate(pts):
        if i > 0:
            h += at("gradients", pts[i - 1], 0.0) * (x - pts[i - 1]) / 1e3
        curv = at("curvatures", x, ["infinity", "infinity"])
        r = curv[0] if isinstance(curv, list) else curv
        radius = 10000.0 if r in ("infinity", "Infinity") or r is None or abs(float(r)) >= 10000 else abs(float(r))
        stop = stop_names.get(round(x, 1)) if any(abs(x - s) < 1e-6 for s in stops) else None
        rows.append(
            {
                "stop": stop,
                "distance_km": round(x / 1e3, 5),
                "speed_limit_kmh": at("speed limits", x, 0.0),
                "height_m": round(h, 3),
                "curve_radius_m": radius,
                "tunnel": 0,
                "neutral_section": 0,
            }
        )
    rows[-1]["speed_limit_kmh"] = 0.0
    for r in rows:
        if r["stop"] is None and any(abs(r["distance_km"] * 1e3 - s) < 1e-3 for s in stops):
            r["stop"] = f"km {r['distance_km']:.1f}"
    # timetable: all-out running time of the reference train plus the margin
    import railwatt

    track = {"name": name, "rows": rows}
    rows[0]["departure_s"] = 0.0
    for r in rows[1:]:
        if r["stop"]:
            r["travel_time_s"] = 1e6
    allout = railwatt.plan(train=mode_train, track=track, mode="all-out").summary["sections"]
    t = 0.0
    k = 0
    for i, r in enumerate(rows):
        if i == 0 or not r["stop"]:
            continue
        run = math.ceil(allout[k]["all_out_s"] * (1 + margin) / 5) * 5
        k += 1
        r["travel_time_s"] = float(run)
        r["arrival_s"] = t + run
        last = i == len(rows) - 1
        r["stopping_time_min"] = 0.0 if last else dwell_min
        r["departure_s"] = r["arrival_s"] + (0 if last else dwell_min * 60)
        t = r["departure_s"]
    return rows


COLS = [
    "stop",
    "distance_km",
    "speed_limit_kmh",
    "height_m",
    "travel_time_s",
    "stopping_time_min",
    "arrival_s",
    "departure_s",
    "curve_radius_m",
    "tunnel",
    "neutral_section",
]


def write_track(name, rows):
    path = LIB / "tracks" / f"{name}.csv"
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, COLS)
        w.writeheader()
        for r in rows:
            w.writerow({c: ("" if r.get(c) is None else r.get(c)) for c in COLS})
    print(f"wrote {path}")


def high_speed_line():
    """Synthetic: 150 km, two intermediate stations, 300 km/h with 200 km/h station approaches, a
    12 per mille climb through a 3 km tunnel, a neutral section at each phase break."""
    pts = [
        ("Nord", 0, 160, 50),
        (None, 4, 300, 50),
        (None, 40, 300, 170),
        (None, 43, 300, 206, "tunnel"),
        (None, 46, 300, 206),
        (None, 60, 300, 120),
        ("Mitte", 70, 200, 110),
        (None, 74, 300, 110),
        (None, 100, 300, 80, "neutral"),
        (None, 100.3, 300, 80),
        (None, 118, 300, 60),
        ("Sued-Ost", 120, 200, 60),
        (None, 124, 300, 60),
        (None, 146, 200, 30),
        ("Sued", 150, 0, 30),
    ]
    rows = []
    for p in pts:
        stop, km, lim, h = p[:4]
        flag = p[4] if len(p) > 4 else ""
        rows.append(
            {
                "stop": stop,
                "distance_km": km,
                "speed_limit_kmh": lim,
                "height_m": h,
                "curve_radius_m": 10000,
                "tunnel": int(flag == "tunnel"),
                "neutral_section": int(flag == "neutral"),
            }
        )
    return rows


def tram_line():
    """Synthetic: 8.4 km, 15 stops 600 m apart, 50 km/h (30 km/h in the two street sections), gentle
    grades, tight curves at the junctions."""
    rows = []
    for i in range(15):
        km = round(0.6 * i, 3)
        street = 3 <= i < 5 or 10 <= i < 12
        rows.append(
            {
                "stop": f"Stop {i + 1}",
                "distance_km": km,
                "speed_limit_kmh": 30 if street else 50,
                "height_m": round(4 * math.sin(i / 2.0), 2),
                "curve_radius_m": 10000,
                "tunnel": 0,
                "neutral_section": 0,
            }
        )
        if i < 14:
            rows.append(
                {
                    "stop": None,
                    "distance_km": round(km + 0.3, 3),
                    "speed_limit_kmh": 30 if street else 50,
                    "height_m": round(4 * math.sin((i + 0.5) / 2.0), 2),
                    "curve_radius_m": 60 if i in (4, 9) else 10000,
                    "tunnel": 0,
                    "neutral_section": 0,
                }
            )
    rows[-1]["speed_limit_kmh"] = 0
    return rows


def timetable(rows, train, margin, dwell_s):
    """Running times: all-out of `train` plus `margin`, rounded up to 5 s; dwell `dwell_s`."""
    import railwatt

    rows[0]["departure_s"] = 0.0
    for r in rows[1:]:
        if r["stop"]:
            r["travel_time_s"] = 1e6
    allout = railwatt.plan(train=train, track={"name": "t", "rows": rows}, mode="all-out").summary["sections"]
    t, k = 0.0, 0
    for i, r in enumerate(rows):
        if i == 0 or not r["stop"]:
            continue
        run = math.ceil(allout[k]["all_out_s"] * (1 + margin) / 5) * 5
        k += 1
        last = i == len(rows) - 1
        r.update(travel_time_s=float(run), arrival_s=t + run, stopping_time_min=0.0 if last else dwell_s / 60)
        r["departure_s"] = r["arrival_s"] + (0 if last else dwell_s)
        t = r["departure_s"]
    return rows


def main():
    for t in trains():
        t["vehicle"]["resistance"] = mass_separated(t["vehicle"]["resistance"], t["vehicle"]["mass_t"])
        if "full brake force" not in t["source"]:  # (a copy of the regional EMU has its note)
            t["source"] += "; " + brake_source(t["vehicle"])
        path = LIB / "trains" / f"{t['name']}.yaml"
        text = "# Generated by scripts/make_library.py: edit the script, not this file.\n"
        text += modeline("train")
        path.write_text(text + yaml.dump(t, Dumper=Dumper, sort_keys=False, width=110))
        print(f"wrote {path}")
    write_track(
        "stgallen_wil", ttob_track("CH_StGallen_Wil", {0.0: "St. Gallen", 29556.1: "Wil"}, "regional_emu_15kv", 0.07, 1)
    )
    write_track(
        "fribourg_bern_freight",
        ttob_track("CH_Fribourg_Bern", {0.0: "Fribourg", 31240.7: "Bern"}, "freight_traxx_15kv", 0.10, 0),
    )
    write_track(
        "yizhuang_metro",
        ttob_track("CN_Songjiazhuang_Yizhuang", {0.0: "Songjiazhuang", 22728.0: "Yizhuang"}, "metro_750v", 0.06, 0.5),
    )
    write_track("vasteras_kolback", ttob_track("SE_Vasteras_Kolback", {}, "intercity_1500v", 0.07, 1))
    write_track("high_speed_line", timetable(high_speed_line(), "high_speed_25kv", 0.06, 120))
    write_track("tram_line", timetable(tram_line(), "tram_dlc_750v", 0.10, 20))


if __name__ == "__main__":
    main()
