//! Helpers shared by the integration tests: the embedded library, small hand-made chains, profiles.
#![allow(dead_code)]

use railwatt_core::spec::{ProfileSpec, SimulationOptions, TopologySpec, TrainSpec};
use railwatt_core::{simulate_profile, Model, Results};
use std::path::PathBuf;

pub mod reference_dp;

pub fn library() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../python/railwatt/library")
}

fn yaml_to_json(path: &PathBuf) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let v: serde_json::Value = serde_yaml_ng::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    v.to_string()
}

pub fn train_json(name: &str) -> String {
    yaml_to_json(&library().join(format!("trains/{name}.yaml")))
}

pub fn topology_json(name: &str) -> String {
    yaml_to_json(&library().join(format!("topologies/{name}.yaml")))
}

pub fn train(name: &str) -> TrainSpec {
    railwatt_core::spec::from_json("train", &train_json(name)).expect("library train parses")
}

/// The pantograph objective's table of a library train's chain: its own topology (T01 where it
/// names none), no storage.
pub fn pantograph_map(t: &TrainSpec) -> railwatt_core::planner::optimal::PantographMap {
    let bare = SimulationOptions { storage: railwatt_core::spec::StorageChoice::None, ..Default::default() };
    let model = Model::compile(t, &topology(t.topology.as_deref().unwrap_or("T01")), &bare).expect("library train compiles");
    railwatt_core::planner::optimal::PantographMap::new(&model, false).expect("the chain's table")
}

/// The pantograph objective's energy of a plan (above the standstill draw, as the planner counts
/// it), J: each step's wheel force through the chain table, under the catenary.
pub fn pantograph_energy(veh: &railwatt_core::vehicle::Vehicle, map: &railwatt_core::planner::optimal::PantographMap, p: &railwatt_core::planner::Plan) -> f64 {
    p.steps
        .iter()
        // standing at a stop draws the standstill power alone
        .filter(|st| st.ds > 0.0)
        .map(|st| {
            let a = (st.v1 * st.v1 - st.v0 * st.v0) / (2.0 * st.ds);
            let vm = 0.5 * (st.v0 + st.v1);
            let f: f64 = veh.step_forces(a, vm, st.tunnel, st.gradient_permille, st.radius).iter().sum();
            (map.power(vm, f) - map.standstill_w()) * st.dt
        })
        .sum()
}

/// The time price (W) that moves a plan's energy along its running time (`dE = -lambda dT`), from
/// a section's reported price (kW): with the train's `chain` (the pantograph objective, whose
/// energy is counted above the standstill draw) that price plus the draw, the inverse of
/// `StepCost::time_price`.
pub fn energy_price_w(chain: Option<&railwatt_core::planner::optimal::PantographMap>, price_kw: f64) -> f64 {
    price_kw * 1e3 + chain.map_or(0.0, railwatt_core::planner::optimal::PantographMap::standstill_w)
}

pub fn topology(name: &str) -> TopologySpec {
    railwatt_core::spec::from_json("topology", &topology_json(name)).expect("library topology parses")
}

/// The embedded example profile (CSV: time_s, speed_kmh, position_m).
pub fn example_profile() -> ProfileSpec {
    let text = std::fs::read_to_string(library().join("profiles/regional_140_example.csv")).expect("profile");
    let mut p = ProfileSpec::default();
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line.split(',').map(|x| x.trim().parse().expect("number")).collect();
        p.time_s.push(f[0]);
        p.speed_mps.push(f[1] / 3.6);
    }
    p
}

pub fn run(train: &TrainSpec, topo: &TopologySpec, profile: &ProfileSpec, options: &SimulationOptions) -> Results {
    let model = Model::compile(train, topo, options).unwrap_or_else(|e| panic!("compile: {e}"));
    simulate_profile(&model, profile, options).unwrap_or_else(|e| panic!("simulate: {e}"))
}

/// Both balance identities, asserted on every integration run.
pub fn assert_balanced(r: &Results) {
    let s = &r.summary;
    assert!(s.energy_balance_residual <= 1e-9, "pantograph balance residual {}", s.energy_balance_residual);
    assert!(s.vehicle_balance_residual <= 1e-9, "vehicle balance residual {}", s.vehicle_balance_residual);
    let mut names = r.columns.names.clone();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), r.columns.names.len(), "duplicate column names");
    for (name, col) in r.columns.names.iter().zip(&r.columns.data) {
        assert!(col.iter().all(|v| v.is_finite()), "column {name} has a non-finite value");
        if name.ends_with("_loss_kw") {
            assert!(col.iter().all(|v| *v >= -1e-12), "column {name} has a negative loss");
        }
    }
    for (k, v) in &s.losses_kwh {
        assert!(*v >= 0.0, "losses of {k} negative: {v}");
    }
}

/// A minimal chain with constant efficiencies for analytic checks: DC supply, topology
/// gearbox -> motor -> motor_inverter -> dc_link -> line_inductor -> pantograph.
pub fn constant_chain_json(eta_gb: f64, eta_m: f64, eta_i: f64, eta_l: f64, idle_kw: f64) -> (String, String) {
    let train = format!(
        r#"{{
        "name": "analytic", "topology": "T",
        "vehicle": {{
            "mass_t": 100.0, "rotating_mass_factor": 0.1, "length_m": 50.0, "traction_mass_t": 50.0,
            "wheel_diameter_m": 0.9, "max_speed_kmh": 160.0,
            "resistance": {{"form": "davis", "c0_kn": 2.0, "c1_kn_per_kmh": 0.02, "c2_kn_per_kmh2": 0.0005}},
            "traction_effort": {{"form": "parametric", "max_force_kn": 200.0, "max_power_kw": 3000.0}},
            "brake_effort": {{"form": "parametric", "max_force_kn": 200.0, "max_power_kw": 3000.0}},
            "adhesion": {{"traction_mu": 0.4, "braking_mu": 0.4}}
        }},
        "components": {{
            "gearbox": {{"kind": "gearbox", "ratio": 5.0, "efficiency": {eta_gb}}},
            "motor": {{"kind": "motor", "type": "induction", "n": 4, "p_max_kw": 800.0, "speed_max_rpm": 5000.0,
                      "efficiency": {eta_m}, "p_idle_kw": {idle_kw}}},
            "motor_inverter": {{"kind": "motor_inverter", "semiconductor": "sic", "n": 2, "p_max_kw": 1600.0,
                               "efficiency": {eta_i}, "p_idle_kw": {idle_kw}}},
            "line_inductor": {{"kind": "line_inductor", "n": 1, "p_max_kw": 3500.0, "efficiency": {eta_l}, "p_idle_kw": {idle_kw}}},
            "rheostat_converter": {{"kind": "rheostat_converter", "p_max_kw": 3000.0, "efficiency": 1.0}},
            "rheostat": {{"kind": "rheostat", "p_max_kw": 3000.0}}
        }},
        "infrastructure": {{"supply": "dc_3000v"}}
    }}"#
    );
    let topo = r#"{"name": "T", "blocks": [
        {"id": "gearbox", "kind": "gearbox", "feeds": "motor"},
        {"id": "motor", "kind": "motor", "feeds": "motor_inverter"},
        {"id": "motor_inverter", "kind": "motor_inverter", "feeds": "dc_link"},
        {"id": "rheostat", "kind": "rheostat", "feeds": "rheostat_converter"},
        {"id": "rheostat_converter", "kind": "rheostat_converter", "feeds": "dc_link"},
        {"id": "dc_link", "kind": "dc_link", "feeds": "line_inductor"},
        {"id": "line_inductor", "kind": "line_inductor", "feeds": "pantograph"},
        {"id": "pantograph", "kind": "pantograph"}
    ]}"#
    .to_string();
    (train, topo)
}

pub fn parse_train(json: &str) -> TrainSpec {
    railwatt_core::spec::from_json("train", json).unwrap_or_else(|e| panic!("{e}"))
}

pub fn parse_topology(json: &str) -> TopologySpec {
    railwatt_core::spec::from_json("topology", json).unwrap_or_else(|e| panic!("{e}"))
}

/// A profile of `n` steps of `dt` seconds at constant speed `v` (m/s).
pub fn constant_speed(v: f64, n: usize, dt: f64) -> ProfileSpec {
    ProfileSpec { time_s: (0..=n).map(|i| i as f64 * dt).collect(), speed_mps: vec![v; n + 1], ..Default::default() }
}

/// Accelerate at `a` to `v`, cruise, brake at `b` to a stop; 1 s samples (last ones fractional).
pub fn trapezoid(v: f64, a: f64, cruise_s: f64, b: f64) -> ProfileSpec {
    let mut p = ProfileSpec::default();
    let mut t = 0.0;
    let mut push = |t: f64, v: f64| {
        p.time_s.push(t);
        p.speed_mps.push(v);
    };
    let ta = v / a;
    let mut k = 0.0;
    while k < ta {
        push(t + k, a * k);
        k += 1.0;
    }
    t += ta;
    push(t, v);
    let mut k = 1.0;
    while k < cruise_s {
        push(t + k, v);
        k += 1.0;
    }
    t += cruise_s;
    push(t, v);
    let tb = v / b;
    let mut k = 1.0;
    while k < tb {
        push(t + k, v - b * k);
        k += 1.0;
    }
    push(t + tb, 0.0);
    p
}

/// A track from a CSV file in the manual's Table 1 layout (empty cells: absent).
/// The energy-optimal planner's hardest known case: 850 t, linear effort 450 kN at standstill to
/// 180 kN at 300 km/h, Davis 5525 N + 244.8 N/(m/s) + 13.2 N/(m/s)^2, 0.5 m/s2 braking, 10 km at
/// +20 per mille with a stop at the end (the running time jumps with the time price). The track
/// has no running time yet.
pub fn pathological_climb() -> (railwatt_core::vehicle::Vehicle, railwatt_core::spec::track::TrackSpec) {
    let spec = r#"{"mass_t": 850, "rotating_mass_factor": 0.0, "length_m": 200, "traction_mass_t": 850, "wheel_diameter_m": 0.92,
        "max_speed_kmh": 300,
        "resistance": {"form": "davis", "c0_kn": 5.525, "c1_kn_per_kmh": 0.068, "c2_kn_per_kmh2": 0.0010185185185185185},
        "traction_effort": {"form": "table", "speed_kmh": [0, 300], "force_kn": [450, 180]},
        "brake_effort": {"form": "parametric", "max_force_kn": 300, "max_power_kw": 10000},
        "adhesion": {"traction_mu": 1.0, "braking_mu": 1.0},
        "comfort": {"max_acceleration_mps2": 1.0, "max_deceleration_mps2": 0.5}}"#;
    let vs: railwatt_core::spec::VehicleSpec = serde_json::from_str(spec).expect("vehicle");
    let track = track_csv("stop,distance_km,speed_limit_kmh,height_m\nA,0,300,0\nB,10,300,200\n", "pathological climb");
    (railwatt_core::vehicle::Vehicle::from_spec(&vs), track)
}

pub fn track_csv(text: &str, name: &str) -> railwatt_core::spec::track::TrackSpec {
    use railwatt_core::spec::track::{TrackRow, TrackSpec};
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(|s| s.trim().to_string()).collect();
    let mut rows = Vec::new();
    for line in lines {
        let cells: Vec<&str> = line.split(',').map(|s| s.trim()).collect();
        let get = |k: &str| -> Option<f64> {
            let i = header.iter().position(|h| h == k)?;
            cells.get(i).filter(|c| !c.is_empty()).map(|c| c.parse().unwrap())
        };
        let stop = cells[header.iter().position(|h| h == "stop").unwrap()];
        rows.push(TrackRow {
            stop: if stop.is_empty() { None } else { Some(stop.to_string()) },
            distance_km: get("distance_km").unwrap(),
            speed_limit_kmh: get("speed_limit_kmh").unwrap(),
            height_m: get("height_m"),
            travel_time_s: get("travel_time_s"),
            stopping_time_min: get("stopping_time_min"),
            arrival_s: get("arrival_s"),
            departure_s: get("departure_s"),
            curve_radius_m: get("curve_radius_m"),
            tunnel: get("tunnel") == Some(1.0),
            neutral_section: get("neutral_section") == Some(1.0),
            electrified: get("electrified").map(|v| v == 1.0),
            receptivity_kw: get("receptivity_kw"),
        });
    }
    TrackSpec { name: name.to_string(), source: String::new(), rows }
}

/// A library track by name.
pub fn library_track(name: &str) -> railwatt_core::spec::track::TrackSpec {
    track_csv(&std::fs::read_to_string(library().join(format!("tracks/{name}.csv"))).unwrap(), name)
}

pub fn regional_140() -> railwatt_core::spec::track::TrackSpec {
    library_track("regional_140")
}
