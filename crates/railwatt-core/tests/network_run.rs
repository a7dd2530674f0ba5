//! Many trains on one network: a stiff network gives each train its own single-train run, the
//! network's energy closes on random timetables, and regeneration goes where the network lets it.

mod common;

use common::*;
use proptest::prelude::*;
use railwatt_core::network::{run_network, NetworkResults, NetworkRunSpec};
use railwatt_core::spec::{SimulationOptions, Smoothing};
use railwatt_core::{CaseSpec, Model, Trajectory};
use serde_json::{json, Value};

/// Three stations 1.2 and 1.4 km apart, level, 80 km/h.
fn line() -> railwatt_core::spec::track::TrackSpec {
    track_csv(
        "stop,distance_km,speed_limit_kmh,height_m,travel_time_s,stopping_time_min\n\
         A,0.0,80,0,,0.5\n\
         B,1.2,80,0,75,0.5\n\
         C,2.6,0,0,85,0.5\n",
        "line",
    )
}

fn network(kind: &str, ohm_per_km: f64, r_sub: f64) -> Value {
    let mut net = json!({
        "name": "test", "system": "dc", "nominal_voltage_v": 750.0, "max_voltage_v": 900.0, "min_voltage_v": 500.0,
        "tracks": [
            {"name": "up", "contact_ohm_per_km": ohm_per_km, "rail_ohm_per_km": ohm_per_km},
            {"name": "down", "contact_ohm_per_km": ohm_per_km, "rail_ohm_per_km": ohm_per_km}
        ],
        "substations": [
            {"name": "S1", "position_km": 0.0, "no_load_voltage_v": 825.0, "internal_resistance_ohm": r_sub, "type": kind},
            {"name": "S2", "position_km": 2.6, "no_load_voltage_v": 825.0, "internal_resistance_ohm": r_sub, "type": kind}
        ],
    });
    if kind == "reversible" && r_sub < 1e-3 {
        // stiff: a lossless inverter too
        for s in net["substations"].as_array_mut().unwrap() {
            s["feedback_efficiency"] = json!(1.0);
        }
    }
    net
}

/// The metro train with an unlimited catenary of its own (on a network the line decides).
fn metro() -> Value {
    let mut t: Value = serde_json::from_str(&train_json("metro_750v")).unwrap();
    t["infrastructure"].as_object_mut().unwrap().remove("receptivity_kw");
    t
}

fn case() -> CaseSpec {
    let topology: Value = serde_json::from_str(&topology_json("T03")).unwrap();
    CaseSpec { train: metro(), train_topology: Some(topology), track: Some(serde_json::to_value(line()).unwrap()), ..Default::default() }
}

fn run(net: Value, trains: Value) -> NetworkResults {
    let spec: NetworkRunSpec = serde_json::from_value(json!({"network": net, "cases": [], "trains": trains})).unwrap();
    let spec = NetworkRunSpec { cases: vec![case()], ..spec };
    run_network(&spec, &|_, _| {}).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-12)
}

#[test]
fn on_a_stiff_network_each_train_runs_as_it_does_alone() {
    let r = run(
        network("reversible", 1e-5, 1e-5),
        json!([
            {"id": "u1", "case": 0, "track": "up", "direction": "forward", "departure_s": 0.0},
            {"id": "d1", "case": 0, "track": "down", "direction": "backward", "departure_s": 40.0},
        ]),
    );
    let s = &r.summary;
    assert!(s.network_balance_residual <= 1e-9, "{}", s.network_balance_residual);
    // each alone: the same train on its line's 1 s samples, simulated by itself
    let train = parse_train(&metro().to_string());
    let topo = topology("T03");
    let options = SimulationOptions::default();
    for (t, reverse) in s.trains.iter().zip([false, true]) {
        let track = if reverse { line().reversed() } else { line() };
        let plan = railwatt_core::plan_specs(&train, &track, &Default::default(), Some((&topo, &options))).unwrap();
        let model = Model::compile(&train, &topo, &options).unwrap();
        let alone = railwatt_core::simulate(&model, &Trajectory::from_spec(&plan.resampled_profile(1.0), Smoothing::Off).unwrap()).unwrap();
        let e = alone.summary.energy_pantograph_net_kwh;
        assert!(rel(t.summary.energy_pantograph_net_kwh, e) <= 1e-9, "{} vs {e}", t.summary.energy_pantograph_net_kwh);
        assert!(rel(t.energy_pantograph_net_kwh, e) <= 1e-9, "network side {} vs {e}", t.energy_pantograph_net_kwh);
        assert_eq!(t.curtailed_kwh, 0.0);
        let exact = railwatt_core::simulate_profile(&model, &plan.to_profile(), &options).unwrap();
        // sampled every second the plan loses a little of its detail (traction and braking in one
        // second); the error is of first order in the step
        let err = |dt: f64| {
            let r = railwatt_core::simulate(&model, &Trajectory::from_spec(&plan.resampled_profile(dt), Smoothing::Off).unwrap()).unwrap();
            rel(r.summary.energy_pantograph_net_kwh, exact.summary.energy_pantograph_net_kwh)
        };
        let (e1, e4) = (err(1.0), err(0.25));
        assert!(e1 < 0.02 && e4 < 0.5 * e1, "1 s: {e1}, 0.25 s: {e4}");
    }
    // a stiff network loses next to nothing: below 0.1 per mille of what the trains drew
    let drawn: f64 = s.trains.iter().map(|t| t.summary.energy_pantograph_consumed_kwh).sum();
    assert!(
        s.energy_conductor_losses_kwh + s.energy_substation_losses_kwh < 1e-4 * drawn,
        "{} {}",
        s.energy_conductor_losses_kwh,
        s.energy_substation_losses_kwh
    );
}

#[test]
fn with_diode_substations_a_lone_braking_train_burns_what_the_line_cannot_take() {
    let trains = json!([{"id": "u1", "case": 0, "track": "up", "departure_s": 0.0}]);
    let diode = run(network("diode", 0.03, 0.02), trains.clone());
    let reversible = run(network("reversible", 0.03, 0.02), trains);
    let (d, v) = (&diode.summary, &reversible.summary);
    for s in [d, v] {
        assert!(s.network_balance_residual <= 1e-9, "{}", s.network_balance_residual);
        assert!(s.voltage_max_v <= 900.0 * (1.0 + 1e-9));
    }
    // alone on diode substations: nothing takes its braking but its own auxiliaries' share, held at 900 V
    assert!(d.energy_regeneration_curtailed_kwh > 0.1, "{}", d.energy_regeneration_curtailed_kwh);
    assert!((d.voltage_max_v - 900.0).abs() < 1e-6, "{}", d.voltage_max_v);
    assert!(d.trains[0].summary.energy_rheostat_kwh > v.trains[0].summary.energy_rheostat_kwh + 0.1);
    assert_eq!(d.energy_substations_fed_back_kwh, 0.0);
    // reversible substations take it back to the grid
    assert!(v.energy_substations_fed_back_kwh > 0.5, "{}", v.energy_substations_fed_back_kwh);
    assert!(v.energy_regeneration_curtailed_kwh < 0.5 * d.energy_regeneration_curtailed_kwh);
    assert!(v.energy_substations_kwh < d.energy_substations_kwh - 0.5);
    // the train's own books close either way
    for s in [d, v] {
        assert!(s.trains[0].summary.energy_balance_residual <= 1e-9);
    }
}

#[test]
fn a_braking_train_feeds_one_that_accelerates() {
    // the down train leaves as the up train brakes into B
    let mut best = (0.0, 0.0);
    for dep in (40..=80).step_by(4) {
        let r = run(
            network("diode", 0.03, 0.02),
            json!([
                {"id": "u1", "case": 0, "track": "up", "departure_s": 0.0},
                {"id": "d1", "case": 0, "track": "down", "direction": "backward", "departure_s": dep as f64},
            ]),
        );
        let s = &r.summary;
        assert!(s.network_balance_residual <= 1e-9);
        assert!(s.energy_regenerated_used_by_trains_kwh <= s.energy_regenerated_kwh + 1e-9);
        if s.energy_regenerated_used_by_trains_kwh > best.0 {
            best = (s.energy_regenerated_used_by_trains_kwh, dep as f64);
        }
    }
    assert!(best.0 > 0.05, "some departure lets one train use the other's braking: {best:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

    #[test]
    fn random_timetables_keep_the_network_balanced(
        trains in prop::collection::vec((0u32..240, any::<bool>()), 1..7),
        reversible in any::<bool>(),
        ohm in 0.005f64..0.08,
    ) {
        let list: Vec<Value> = trains.iter().enumerate().map(|(k, &(dep, back))| json!({
            "id": format!("t{k}"), "case": 0, "track": if back { "down" } else { "up" },
            "direction": if back { "backward" } else { "forward" }, "departure_s": dep as f64,
        })).collect();
        let r = run(network(if reversible { "reversible" } else { "diode" }, ohm, 0.02), Value::Array(list));
        let s = &r.summary;
        prop_assert!(s.network_balance_residual <= 1e-9, "{}", s.network_balance_residual);
        for t in &s.trains {
            prop_assert!(t.summary.energy_balance_residual <= 1e-9);
            prop_assert!(t.summary.vehicle_balance_residual <= 1e-9);
            // the line's books and the train's agree on what it drew (a train the line slows down
            // draws what the line gives), but for what its chain asked beyond that even coasting
            prop_assert!((t.energy_pantograph_net_kwh + t.low_voltage_unserved_kwh - t.summary.energy_pantograph_net_kwh).abs() <= 1e-6 * (1.0 + t.summary.energy_pantograph_consumed_kwh),
                "line {} train {} curtailed {}", t.energy_pantograph_net_kwh, t.summary.energy_pantograph_net_kwh, t.curtailed_kwh);
            prop_assert!(t.curtailed_kwh >= 0.0);
        }
        prop_assert!(s.voltage_max_v <= 900.0 * (1.0 + 1e-9));
    }
}

#[test]
fn a_train_the_line_cannot_feed_drives_slower_and_arrives_late() {
    let one = json!([{"id": "t", "case": 0, "track": "up", "direction": "forward", "departure_s": 0.0}]);
    let stiff = run(network("diode", 1e-6, 1e-6), one.clone()).summary;
    let planned = stiff.trains[0].summary.duration_s;
    assert!(stiff.trains[0].delayed_s.is_none(), "a stiff line slows nobody");
    let mut delays = Vec::new();
    for ohm in [0.1, 0.2] {
        let s = run(network("diode", ohm, 0.02), one.clone()).summary;
        let t = &s.trains[0];
        assert!(t.low_voltage_s > 0.0, "{ohm} ohm/km: the train must run below the threshold");
        let delay = t.delayed_s.expect("slowed");
        assert!(delay > 0.0, "{ohm} ohm/km: {delay} s");
        // it covers the whole line, to its last stop, and its duration is the plan's and the delay
        assert!((t.summary.distance_km - 2.6).abs() <= 2e-3, "{} km", t.summary.distance_km);
        assert!((t.summary.duration_s - (planned + delay)).abs() <= 1e-9, "{} vs {planned} + {delay}", t.summary.duration_s);
        assert!((t.arrival_s - t.departure_s - t.summary.duration_s).abs() <= 1e-9);
        // its own books close, and they are the line's
        assert!(t.summary.energy_balance_residual <= 1e-9 && t.summary.vehicle_balance_residual <= 1e-9);
        assert!(s.network_balance_residual <= 1e-9);
        let (line, own) = (t.energy_pantograph_net_kwh + t.low_voltage_unserved_kwh, t.summary.energy_pantograph_net_kwh);
        assert!((line - own).abs() <= 1e-6 * own.abs(), "line {line} train {own}");
        // its driving never asks more than its effort curve: what exceeds it is the plan's own
        // sampling at 1 s (a chord across the bend of the curve), no more than on the stiff line
        let plan_excess = stiff.trains[0].summary.max_traction_excess_kn;
        assert!(t.summary.max_traction_excess_kn <= plan_excess, "{} kN vs {plan_excess} kN", t.summary.max_traction_excess_kn);
        assert!(t.summary.traction_limit_exceeded_steps <= stiff.trains[0].summary.traction_limit_exceeded_steps);
        delays.push(delay);
    }
    assert!(delays[1] > delays[0], "the weaker line delays more: {delays:?}");
}

#[test]
fn the_driver_alone_follows_its_plan() {
    // driving by the plan's speed from the start, with all the power it wants: what the driver
    // itself costs in time (a slowed train's delay is the line's, not the driver's)
    for (track, stops) in [(line(), 2.0), (library_track("yizhuang_metro"), 13.0)] {
        drive_alone(&track, stops);
    }
}

fn drive_alone(track: &railwatt_core::spec::track::TrackSpec, stops: f64) {
    use railwatt_core::network::drive::Driver;
    let train = parse_train(&metro().to_string());
    let topo = topology("T03");
    let options = SimulationOptions::default();
    let plan = railwatt_core::plan_specs(&train, track, &Default::default(), Some((&topo, &options))).unwrap();
    let traj = Trajectory::from_spec(&plan.resampled_profile(1.0), Smoothing::Off).unwrap();
    let model = Model::compile(&train, &topo, &options).unwrap();
    let mut d = Driver::new(&traj, 0.0);
    let mut own = traj.clone();
    own.truncate(1);
    let mut i = 0;
    while !d.done && i < 10_000 {
        d.extend(&model.vehicle, &traj, &mut own, i, 1.0);
        d.advance(own.position_m[i + 1], own.speed_mps[i + 1], 1.0);
        if (100..260).contains(&i) {
            eprintln!("{i} x {:.3} v {:.3} dw {}", own.position_m[i + 1], own.speed_mps[i + 1], d.dwelling());
        }
        i += 1;
    }
    assert!(d.done);
    let end = traj.position_m[traj.position_m.len() - 1];
    assert!((own.position_m[i] - end).abs() <= 2.0, "{} vs {end}", own.position_m[i]);
    // on time: never early, at most one step late over all its stops (0 s on both lines today)
    let late = own.time_s[i] - traj.time_s[traj.time_s.len() - 1];
    assert!((0.0..=1.0).contains(&late), "{late} s over {stops} stops");
    // and the same energy within a per cent
    let a = railwatt_core::simulate(&model, &traj).unwrap().summary;
    let b = railwatt_core::simulate(&model, &own).unwrap().summary;
    assert_eq!(b.traction_limit_exceeded_steps, 0, "{} kN", b.max_traction_excess_kn);
    assert!(rel(b.energy_pantograph_net_kwh, a.energy_pantograph_net_kwh) < 0.01, "{} vs {}", b.energy_pantograph_net_kwh, a.energy_pantograph_net_kwh);
}
