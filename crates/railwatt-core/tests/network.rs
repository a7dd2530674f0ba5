//! The DC load flow against cases solved by hand: closed forms of one load on a Thevenin
//! equivalent, a scalar fixed point for two trains, and the energy conservation of random networks
//! (losses computed from the branch currents, not booked).

use railwatt_core::network::{Load, LoadState, Network};
use railwatt_core::spec::network::NetworkSpec;
use serde_json::json;

fn network(doc: serde_json::Value) -> Network {
    let spec: NetworkSpec = serde_json::from_value(doc).expect("a network file");
    Network::compile(&spec).expect("a valid network")
}

/// One track, 0.02 + 0.015 ohm/km, substations at 0 and `l_km` (diode, 825 V, 0.03 ohm).
fn two_substations(l_km: f64, kind: &str) -> Network {
    network(json!({
        "name": "test", "system": "dc", "nominal_voltage_v": 750.0, "max_voltage_v": 900.0, "min_voltage_v": 500.0,
        "tracks": [{"name": "t", "contact_ohm_per_km": 0.02, "rail_ohm_per_km": 0.015}],
        "substations": [
            {"name": "A", "position_km": 0.0, "no_load_voltage_v": 825.0, "internal_resistance_ohm": 0.03, "type": kind},
            {"name": "B", "position_km": l_km, "no_load_voltage_v": 825.0, "internal_resistance_ohm": 0.03, "type": kind},
        ],
    }))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1.0)
}

#[test]
fn one_load_between_two_substations_has_the_closed_form_voltage() {
    let net = two_substations(4.0, "diode");
    let (x, p) = (1500.0, 2.0e6);
    let flow = net.solve(&[Load { track: 0, x_m: x, power_w: p }]).unwrap();
    // by hand: each side a loop of 0.035 ohm/km behind 0.03 ohm; U^2 - E U + R P = 0
    let (r1, r2) = (0.03 + 0.035 * 1.5, 0.03 + 0.035 * 2.5);
    let rth = r1 * r2 / (r1 + r2);
    let u = (825.0 + (825.0f64.powi(2) - 4.0 * rth * p).sqrt()) / 2.0;
    let l = &flow.loads[0];
    assert!(close(l.voltage_v, u, 1e-12), "{} vs {u}", l.voltage_v);
    assert!(close(l.current_a, p / u, 1e-12));
    assert_eq!(l.state, LoadState::Free);
    let (ia, ib) = ((825.0 - u) / r1, (825.0 - u) / r2);
    assert!(close(flow.substations[0].current_a, ia, 1e-10), "{} vs {ia}", flow.substations[0].current_a);
    assert!(close(flow.substations[1].current_a, ib, 1e-10));
    // the busbar voltage is E less the internal drop
    assert!(close(flow.substations[0].voltage_v, 825.0 - 0.03 * ia, 1e-12));
    let losses = 0.035 * 1.5 * ia * ia + 0.035 * 2.5 * ib * ib;
    assert!(close(flow.conductor_loss_w(), losses, 1e-9));
    // the contact line and the rails carry the same current here: losses in their resistances' ratio
    assert!(close(flow.contact_loss_w / flow.rail_loss_w, 0.02 / 0.015, 1e-9));
}

#[test]
fn the_voltage_along_the_line_falls_linearly_from_each_substation_to_the_load() {
    let net = two_substations(4.0, "diode");
    let (x, p) = (1500.0, 2.0e6);
    let flow = net.solve(&[Load { track: 0, x_m: x, power_w: p }]).unwrap();
    let (ua, ub, u) = (flow.substations[0].voltage_v, flow.substations[1].voltage_v, flow.loads[0].voltage_v);
    // by hand: the drop from a busbar is its current times the loop resistance covered so far
    let (ia, ib) = (flow.substations[0].current_a, flow.substations[1].current_a);
    let xs = [-500.0, 0.0, 600.0, 1500.0, 2000.0, 4000.0, 4500.0];
    let expected = [ua, ua, ua - 0.035 * 0.6 * ia, u, ub - 0.035 * 2.0 * ib, ub, ub];
    let mut got = [0.0; 7];
    flow.sample_voltage(0, &xs, &mut got);
    for ((x, g), e) in xs.iter().zip(got).zip(expected) {
        assert!(close(g, e, 1e-12), "at {x} m: {g} vs {e}");
    }
}

#[test]
fn a_regenerating_train_feeds_a_motoring_one_through_the_line() {
    // one substation at 0; a motoring train at 2 km, a regenerating one at 3 km
    let net = network(json!({
        "system": "dc", "nominal_voltage_v": 750.0, "max_voltage_v": 900.0, "min_voltage_v": 500.0,
        "tracks": [{"name": "t", "contact_ohm_per_km": 0.02, "rail_ohm_per_km": 0.015}],
        "substations": [{"name": "A", "position_km": 0.0, "no_load_voltage_v": 825.0, "internal_resistance_ohm": 0.03}],
    }));
    let (pm, pr) = (1.5e6, -0.8e6);
    let flow = net.solve(&[Load { track: 0, x_m: 2000.0, power_w: pm }, Load { track: 0, x_m: 3000.0, power_w: pr }]).unwrap();
    // by hand, a scalar fixed point: the first span carries both currents, the second the regenerated one
    let (mut um, mut ur) = (750.0, 750.0);
    for _ in 0..200 {
        let (im, ir) = (pm / um, pr / ur);
        um = 825.0 - (0.03 + 0.035 * 2.0) * (im + ir);
        ur = um - 0.035 * 1.0 * ir;
    }
    let (m, r) = (&flow.loads[0], &flow.loads[1]);
    assert!(close(m.voltage_v, um, 1e-12) && close(r.voltage_v, ur, 1e-12), "{} {} vs {um} {ur}", m.voltage_v, r.voltage_v);
    assert!(r.voltage_v > m.voltage_v, "the regenerating train's voltage is the higher");
    assert!(close(r.accepted_w, pr, 1e-12), "all of it is taken");
    // the substation gives only what the regenerated power does not cover
    let s = &flow.substations[0];
    assert!(close(s.power_w, pm + pr + flow.conductor_loss_w(), 1e-12));
}

#[test]
fn with_diode_substations_regeneration_alone_is_held_at_the_maximum_voltage() {
    let net = two_substations(4.0, "diode");
    let flow = net.solve(&[Load { track: 0, x_m: 1000.0, power_w: -1.0e6 }]).unwrap();
    let l = &flow.loads[0];
    assert_eq!(l.state, LoadState::Curtailed);
    assert!(close(l.voltage_v, 900.0, 1e-12), "{}", l.voltage_v);
    assert!(l.accepted_w.abs() < 1e-6, "nothing takes it: {}", l.accepted_w);
    for s in &flow.substations {
        assert!(s.current_a.abs() < 1e-9 && s.grid_power_w.abs() < 1e-6);
    }
}

#[test]
fn reversible_substations_take_regeneration_back_to_the_grid() {
    let net = two_substations(4.0, "reversible");
    let p = -1.0e6;
    let flow = net.solve(&[Load { track: 0, x_m: 1000.0, power_w: p }]).unwrap();
    let (r1, r2) = (0.03 + 0.035 * 1.0, 0.03 + 0.035 * 3.0);
    let rth = r1 * r2 / (r1 + r2);
    // U = E + R |I|, |I| = |P| / U: U^2 - E U - R |P| = 0
    let u = (825.0 + (825.0f64.powi(2) + 4.0 * rth * -p).sqrt()) / 2.0;
    let l = &flow.loads[0];
    assert_eq!(l.state, LoadState::Free);
    assert!(close(l.voltage_v, u, 1e-12), "{} vs {u}", l.voltage_v);
    let (ia, ib) = ((825.0 - u) / r1, (825.0 - u) / r2);
    let (a, b) = (&flow.substations[0], &flow.substations[1]);
    assert!(close(a.current_a, ia, 1e-10) && close(b.current_a, ib, 1e-10));
    // the grid gets the EMF's power after the inverter (0.97 by default)
    assert!(close(a.grid_power_w, 0.97 * 825.0 * ia, 1e-10), "{} vs {}", a.grid_power_w, 0.97 * 825.0 * ia);
    let loss = 0.03 * ia * ia + 0.03 * 825.0 * -ia;
    assert!(close(a.loss_w, loss, 1e-10));
}

#[test]
fn a_load_beyond_what_the_line_can_carry_is_reduced_at_low_voltage() {
    // 8 km span: R_th = 0.155 ohm, at most E^2 / 4 R = 1.10 MW at 412 V; the train asks 3 MW
    let net = two_substations(8.0, "diode");
    let p = 3.0e6;
    let flow = net.solve(&[Load { track: 0, x_m: 4000.0, power_w: p }]).unwrap();
    let rth = (0.03 + 0.035 * 4.0) / 2.0;
    // threshold 600 V (500 V + 40 % of 250 V): P(U) = P (U - 500) / 100; U^2 - (E - k) U - k 500 = 0
    let k = rth * p / 100.0;
    let b = 825.0 - k;
    let u = (b + (b * b + 4.0 * k * 500.0).sqrt()) / 2.0;
    let l = &flow.loads[0];
    assert_eq!(l.state, LoadState::LowVoltage);
    assert!(close(l.voltage_v, u, 1e-12), "{} vs {u}", l.voltage_v);
    assert!(close(l.accepted_w, p * (u - 500.0) / 100.0, 1e-10));
    assert!(l.accepted_w.is_finite() && l.accepted_w < p);
}

#[test]
fn an_outage_moves_the_feeding_to_the_substations_left() {
    let mut spec: NetworkSpec = serde_json::from_value(json!({
        "system": "dc", "nominal_voltage_v": 1500.0, "max_voltage_v": 1800.0, "min_voltage_v": 1000.0,
        "tracks": [{"name": "t", "contact_ohm_per_km": 0.03, "rail_ohm_per_km": 0.02}],
        "substations": [
            {"name": "A", "position_km": 0.0, "no_load_voltage_v": 1650.0, "internal_resistance_ohm": 0.05},
            {"name": "B", "position_km": 5.0, "no_load_voltage_v": 1650.0, "internal_resistance_ohm": 0.05},
            {"name": "C", "position_km": 10.0, "no_load_voltage_v": 1650.0, "internal_resistance_ohm": 0.05},
        ],
    }))
    .unwrap();
    spec.substations[1].in_service = false;
    let net = Network::compile(&spec).unwrap();
    let p = 2.0e6;
    let flow = net.solve(&[Load { track: 0, x_m: 5000.0, power_w: p }]).unwrap();
    // by hand: two equal sides of 0.05 + 0.05 * 5 ohm
    let rth = (0.05 + 0.25) / 2.0;
    let u = (1650.0 + (1650.0f64.powi(2) - 4.0 * rth * p).sqrt()) / 2.0;
    assert!(close(flow.loads[0].voltage_v, u, 1e-12));
    assert_eq!(flow.substations[1].current_a, 0.0);
    assert!(close(flow.substations[0].current_a, flow.substations[2].current_a, 1e-12));
}

mod random_networks {
    use super::*;
    use proptest::prelude::*;
    use railwatt_core::network::Flow;

    /// The checks a solution must pass whatever the network: conservation with the losses computed
    /// from the branch voltages, and every state's own law.
    fn check(net: &Network, loads: &[Load], flow: &Flow) {
        let throughput: f64 = flow.substations.iter().map(|s| s.power_w.abs()).sum::<f64>() + loads.iter().map(|l| l.power_w.abs()).sum::<f64>() + 1.0;
        let fed: f64 = flow.substations.iter().map(|s| s.power_w).sum();
        let taken: f64 = flow.loads.iter().map(|l| l.accepted_w).sum();
        let residual = (fed - taken - flow.conductor_loss_w()) / throughput;
        assert!(residual.abs() <= 1e-9, "line balance {residual:e}");
        let grid: f64 = flow.substations.iter().map(|s| s.grid_power_w).sum();
        let sub_loss: f64 = flow.substations.iter().map(|s| s.loss_w).sum();
        let residual = (grid - taken - flow.conductor_loss_w() - sub_loss) / throughput;
        assert!(residual.abs() <= 1e-9, "grid balance {residual:e}");
        for (s, r) in net.substations.iter().zip(&flow.substations) {
            assert!(r.voltage_v.is_finite() && r.current_a.is_finite());
            if !s.in_service {
                assert_eq!(r.current_a, 0.0);
            }
            if !s.reversible {
                assert!(r.current_a >= -1e-6, "a diode substation takes nothing back: {}", r.current_a);
            }
            assert!(r.current_a <= s.i_max * (1.0 + 1e-12) + 1e-9, "{} above its limit {}", r.current_a, s.i_max);
            assert!(r.current_a >= -s.i_back_max * (1.0 + 1e-12) - 1e-9);
            assert!(r.loss_w >= -1e-9);
        }
        for (l, r) in loads.iter().zip(&flow.loads) {
            assert!(r.voltage_v.is_finite() && r.accepted_w.is_finite());
            match r.state {
                LoadState::Curtailed => {
                    assert!(close(r.voltage_v, net.max_v, 1e-9), "held at the maximum: {}", r.voltage_v);
                    assert!(r.accepted_w >= l.power_w - 1e-6 * l.power_w.abs() && r.accepted_w <= 1e-6, "{} of {}", r.accepted_w, l.power_w);
                }
                LoadState::Free => assert!(close(r.accepted_w, l.power_w, 1e-9), "{} of {}", r.accepted_w, l.power_w),
                LoadState::LowVoltage => assert!(r.accepted_w >= -1e-9 && r.accepted_w <= l.power_w * (1.0 + 1e-12)),
            }
            if l.power_w < 0.0 {
                assert!(r.voltage_v <= net.max_v * (1.0 + 1e-9), "{} above the maximum", r.voltage_v);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]

        #[test]
        fn every_solution_conserves_energy_and_keeps_its_states(
            n_tracks in 1usize..4,
            subs in prop::collection::vec((0.0f64..1.0, 1.0f64..1.15, 0.01f64..0.1, any::<bool>(), prop::option::of(1000.0f64..8000.0), prop::bool::weighted(0.9), prop::option::of(500.0f64..4000.0)), 1..8),
            loads in prop::collection::vec((0usize..3, -0.1f64..1.1, -3000.0f64..4000.0), 0..30),
            bonds in prop::collection::vec(0.0f64..1.0, 0..3),
            length_km in 2.0f64..20.0,
            rc in 0.005f64..0.05,
            rr in 0.005f64..0.05,
            held in prop::collection::vec(any::<bool>(), 1..8),
        ) {
            let tracks: Vec<_> = (0..n_tracks).map(|t| json!({"name": format!("t{t}"), "contact_ohm_per_km": rc * (1.0 + 0.3 * t as f64), "rail_ohm_per_km": rr})).collect();
            let mut substations: Vec<_> = subs.iter().enumerate().map(|(k, &(x, e, r, rev, pmax, on, back))| {
                let mut s = json!({"name": format!("S{k}"), "position_km": x * length_km, "no_load_voltage_v": 750.0 * e, "internal_resistance_ohm": r,
                    "type": if rev { "reversible" } else { "diode" }, "in_service": on});
                if let Some(p) = pmax { s["max_power_kw"] = json!(p); }
                if let (true, Some(b)) = (rev, back) { s["max_feedback_kw"] = json!(b); }
                s
            }).collect();
            substations[0]["in_service"] = json!(true);
            let net = network(json!({
                "name": "random", "system": "dc", "nominal_voltage_v": 750.0, "max_voltage_v": 900.0, "min_voltage_v": 500.0,
                "tracks": tracks, "substations": substations, "cross_bonds_km": bonds.iter().map(|b| b * length_km).collect::<Vec<_>>(),
            }));
            let loads: Vec<Load> = loads.iter().map(|&(t, x, p)| Load { track: t % n_tracks, x_m: x * length_km * 1e3, power_w: p * 1e3 }).collect();
            match net.solve(&loads) {
                Ok(flow) => {
                    check(&net, &loads, &flow);
                    // a guess of the held trains (the run gives the last step's) changes the way,
                    // not the answer
                    let guess: Vec<bool> = (0..loads.len()).map(|k| held[k % held.len()]).collect();
                    let again = net.solve_from(&loads, &guess).expect("solved without the guess");
                    for (a, b) in flow.loads.iter().zip(&again.loads) {
                        prop_assert_eq!(a.state, b.state);
                        prop_assert!(close(a.voltage_v, b.voltage_v, 1e-9) && (a.accepted_w - b.accepted_w).abs() <= 1e-6 * (1.0 + a.accepted_w.abs()));
                    }
                }
                // an overload whose voltage collapses before the trains limit their current
                Err(e) => {
                    eprintln!("no solution: {e}");
                    prop_assert!(e.to_string().contains("more than it can carry"), "{e}")
                }
            }
        }
    }
}

#[test]
fn a_reversed_track_is_the_same_line_the_other_way() {
    use railwatt_core::spec::track::{TrackRow, TrackSpec};
    let row = |stop: &str, d: f64, v: f64, h: f64, t: Option<f64>, dwell: Option<f64>, tunnel: bool| TrackRow {
        stop: (!stop.is_empty()).then(|| stop.to_string()),
        distance_km: d,
        speed_limit_kmh: v,
        height_m: Some(h),
        travel_time_s: t,
        stopping_time_min: dwell,
        tunnel,
        ..Default::default()
    };
    let track = TrackSpec {
        name: "t".into(),
        source: String::new(),
        rows: vec![
            row("A", 10.0, 80.0, 100.0, None, Some(0.0), false),
            row("", 11.0, 100.0, 110.0, None, None, true),
            row("B", 13.0, 60.0, 130.0, Some(150.0), Some(0.5), false),
            row("C", 14.0, 0.0, 120.0, Some(70.0), Some(0.0), false),
        ],
    };
    let r = track.reversed();
    let d: Vec<f64> = r.rows.iter().map(|x| x.distance_km).collect();
    assert_eq!(d, vec![10.0, 11.0, 13.0, 14.0]);
    let stops: Vec<_> = r.rows.iter().map(|x| x.stop.clone().unwrap_or_default()).collect();
    assert_eq!(stops, vec!["C", "B", "", "A"]);
    // C -> B runs under B's old stretch (60 km/h), B -> km 11 under 100 in the tunnel, then 80
    let v: Vec<f64> = r.rows.iter().map(|x| x.speed_limit_kmh).collect();
    assert_eq!(v, vec![60.0, 100.0, 80.0, 0.0]);
    assert!(r.rows[1].tunnel && !r.rows[2].tunnel);
    let h: Vec<f64> = r.rows.iter().map(|x| x.height_m.unwrap()).collect();
    assert_eq!(h, vec![120.0, 130.0, 110.0, 100.0]);
    assert_eq!(r.rows[2].travel_time_s, None);
    assert_eq!((r.rows[1].travel_time_s, r.rows[3].travel_time_s), (Some(70.0), Some(150.0)));
    assert_eq!(r.rows[1].stopping_time_min, Some(0.5));
    let mut is = railwatt_core::error::Issues::new("track");
    r.validate(&mut is);
    assert!(is.is_empty(), "{:?}", is.list);
    // twice reversed is the line itself
    let rr = r.reversed();
    for (a, b) in rr.rows.iter().zip(&track.rows) {
        assert_eq!((a.distance_km, a.speed_limit_kmh, a.height_m, a.tunnel), (b.distance_km, b.speed_limit_kmh, b.height_m, b.tunnel));
    }
}

/// Two tracks, three diode substations 3 km apart, each limited to 1 MW (1212 A at 825 V).
fn limited_substations() -> Network {
    network(json!({
        "name": "limited", "system": "dc", "nominal_voltage_v": 750.0, "max_voltage_v": 900.0, "min_voltage_v": 500.0,
        "low_voltage_threshold_v": 600.0,
        "tracks": [
            {"name": "up", "contact_ohm_per_km": 0.03, "rail_ohm_per_km": 0.03},
            {"name": "down", "contact_ohm_per_km": 0.03, "rail_ohm_per_km": 0.03},
        ],
        "substations": (0..3).map(|i| json!({
            "name": format!("s{i}"), "position_km": 3.0 * i as f64, "no_load_voltage_v": 825.0,
            "internal_resistance_ohm": 0.03, "type": "diode", "max_power_kw": 1000.0,
        })).collect::<Vec<_>>(),
    }))
}

#[test]
fn a_load_past_the_fold_of_limited_substations_is_found_at_low_voltage() {
    // two trains beside the middle substation ask 2.5 MW: past the fold of the full-voltage answer
    // (the middle one saturates, the outer ones are 3 km away), so the search must find the
    // answer where the trains draw less, below the threshold
    let net = limited_substations();
    let loads = [Load { track: 0, x_m: 2927.0, power_w: 1.35e6 }, Load { track: 1, x_m: 2597.0, power_w: 1.17e6 }];
    let flow = net.solve(&loads).expect("an answer at low voltage");
    let i_max = 1.0e6 / 825.0;
    // every element on its own characteristic: each substation at its limit or on (E - U) / R, ...
    for s in &flow.substations {
        let natural = (825.0 - s.voltage_v - 0.03 * s.current_a) / 0.03;
        assert!(s.current_a <= i_max * (1.0 + 1e-12), "{} A above the limit", s.current_a);
        assert!(close(s.current_a, i_max, 1e-9) || natural.abs() < 1e-6, "{s:?}");
    }
    // ... each train on the low-voltage law P (U - 500) / 100, and drawing less than it asks
    let mut any_low = false;
    for (l, load) in flow.loads.iter().zip(&loads) {
        let law = if l.voltage_v >= 600.0 { load.power_w } else { load.power_w * (l.voltage_v - 500.0) / 100.0 };
        assert!(close(l.current_a * l.voltage_v, law, 1e-9), "{l:?}");
        any_low |= l.state == LoadState::LowVoltage;
        assert!(l.voltage_v > 500.0 && l.voltage_v < 825.0);
    }
    assert!(any_low);
    // what the substations give is what the trains take and the conductors lose
    let given: f64 = flow.substations.iter().map(|s| s.power_w).sum();
    let taken: f64 = flow.loads.iter().map(|l| l.accepted_w).sum();
    assert!(close(given, taken + flow.conductor_loss_w(), 1e-9), "{given} vs {taken} + {}", flow.conductor_loss_w());
    let currents: f64 = flow.substations.iter().map(|s| s.current_a).sum();
    let trains: f64 = flow.loads.iter().map(|l| l.current_a).sum();
    assert!(close(currents, trains, 1e-9));
}

#[test]
fn trains_held_at_one_site_share_what_the_line_takes() {
    // two braking trains at one point (one just behind the other) and a motoring one that takes
    // part of their energy: both are held at the maximum voltage, and the line takes from each in
    // proportion to what it offers
    let net = two_substations(4.0, "diode");
    let loads = [
        Load { track: 0, x_m: 1000.0, power_w: -0.9e6 },
        Load { track: 0, x_m: 1000.0 + 1e-4, power_w: -0.3e6 },
        Load { track: 0, x_m: 3000.0, power_w: 0.5e6 },
    ];
    let flow = net.solve(&loads).unwrap();
    let (a, b) = (&flow.loads[0], &flow.loads[1]);
    assert_eq!((a.state, b.state), (LoadState::Curtailed, LoadState::Curtailed));
    assert!(close(a.voltage_v, 900.0, 1e-12) && close(b.voltage_v, 900.0, 1e-12));
    assert!(close(a.accepted_w / b.accepted_w, 3.0, 1e-12), "{} / {}", a.accepted_w, b.accepted_w);
    // the motoring train takes it all and more: what the held ones give plus the substations
    let given: f64 = flow.substations.iter().map(|s| s.power_w).sum();
    let taken: f64 = flow.loads.iter().map(|l| l.accepted_w).sum();
    assert!(close(given, taken + flow.conductor_loss_w(), 1e-9));
    assert!(close(flow.loads[2].accepted_w, 0.5e6, 1e-12));
}
