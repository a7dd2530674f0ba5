//! Cases with answers worked by hand.

mod common;

use common::*;
use railwatt_core::spec::{ProfileSpec, ReceptivityAt, SimulationOptions, TopologySpec, TrainSpec};
use railwatt_core::vehicle::G;

const KMH: f64 = 1.0 / 3.6;

#[test]
fn constant_efficiency_chain_at_constant_speed_gives_f_s_over_eta() {
    let (etas, eta_m, eta_i, eta_l) = (0.97, 0.93, 0.98, 0.99);
    let (t, g) = constant_chain_json(etas, eta_m, eta_i, eta_l, 0.0);
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    let v = 100.0 * KMH;
    let prof = constant_speed(v, 600, 1.0);
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    // F = c0 + c1 v + c2 v^2 at 100 km/h = 2 + 2 + 5 kN
    let f = 9000.0;
    let s = v * 600.0;
    let eta = etas * eta_m * eta_i * eta_l;
    let e_kwh = f * s / eta / 3.6e6;
    let got = r.summary.energy_pantograph_net_kwh;
    assert!((got - e_kwh).abs() <= 1e-12 * e_kwh, "got {got}, want {e_kwh}");
    assert!((r.summary.energy_wheel_traction_kwh - f * s / 3.6e6).abs() < 1e-12 * e_kwh);
    assert!((r.summary.distance_km - v * 600.0 / 1e3).abs() < 1e-12);
    // each block's loss is its input times (1/eta - 1)
    let p_wheel = f * v;
    let gb = p_wheel / etas;
    assert!((r.summary.losses_kwh["gearbox"] - (gb - p_wheel) * 600.0 / 3.6e6).abs() < 1e-9);
}

#[test]
fn standstill_draws_exactly_the_idle_losses() {
    let idle_kw = 1.5;
    let (t, g) = constant_chain_json(0.97, 0.93, 0.98, 0.99, idle_kw);
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    let prof = constant_speed(0.0, 100, 3.0);
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    // the idle rule max(p / eta, P_idle) at each block, by hand:
    // 4 motors idle at 1.5 kW = 6 kW; 2 inverters: 3 kW each / 0.98 > 1.5 kW; line inductor / 0.99
    let inverter = 2.0 * (3.0f64 / 0.98).max(idle_kw);
    let line = (inverter / 0.99).max(idle_kw);
    let want = line * 300.0 / 3600.0;
    assert!((r.summary.energy_pantograph_net_kwh - want).abs() < 1e-12, "{} vs {want}", r.summary.energy_pantograph_net_kwh);
    assert_eq!(r.summary.energy_wheel_traction_kwh, 0.0);
}

#[test]
fn standstill_with_lossless_blocks_draws_p_idle_t() {
    let (t, g) = constant_chain_json(1.0, 1.0, 1.0, 1.0, 0.0);
    let t = t.replace(r#""p_max_kw": 3500.0, "efficiency": 1, "p_idle_kw": 0"#, r#""p_max_kw": 3500.0, "efficiency": 1, "p_idle_kw": 2.5"#);
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    let r = run(&train, &topo, &constant_speed(0.0, 10, 36.0), &SimulationOptions::default());
    assert_balanced(&r);
    assert!((r.summary.energy_pantograph_net_kwh - 2.5 * 360.0 / 3600.0).abs() < 1e-12);
    assert!((r.summary.losses_kwh["line_inductor"] - 0.25).abs() < 1e-12);
}

#[test]
fn free_coast_needs_no_effort() {
    // coasting on the flat: a = -F_res(v_mean) / M_eff; in each step solve for v1 exactly
    let (t, g) = constant_chain_json(0.97, 0.93, 0.98, 0.99, 0.0);
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    let m_eff = 100e3 * 1.1;
    let res = |v: f64| 2000.0 + 20.0 * 3.6 * v + 0.5 * 3.6 * 3.6 * v * v;
    let mut p = ProfileSpec { time_s: vec![0.0], speed_mps: vec![30.0], ..Default::default() };
    for i in 1..=60 {
        let v0 = *p.speed_mps.last().unwrap();
        // fixed point on v1 = v0 - F_res((v0 + v1) / 2) / M_eff * dt
        let mut v1 = v0;
        for _ in 0..100 {
            v1 = v0 - res(0.5 * (v0 + v1)) / m_eff;
        }
        p.time_s.push(i as f64);
        p.speed_mps.push(v1);
    }
    let r = run(&train, &topo, &p, &SimulationOptions::default());
    assert_balanced(&r);
    let fw = r.columns.get("force_wheel_kn").unwrap();
    assert!(fw.iter().all(|f| f.abs() < 1e-9), "wheel force not zero while coasting: {:?}", &fw[..3]);
    assert!(r.summary.energy_wheel_traction_kwh < 1e-12);
}

#[test]
fn constant_deceleration_braking_is_electrodynamic_within_the_curve() {
    let (t, g) = constant_chain_json(0.97, 0.93, 0.98, 0.99, 0.0);
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    let prof = trapezoid(20.0, 0.5, 10.0, 0.5);
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    // the catenary takes everything: no rheostat, no friction, and regeneration is the ED power
    // times the chain's efficiency
    assert!(r.summary.energy_friction_brake_kwh < 1e-12);
    assert!(r.summary.energy_rheostat_kwh < 1e-12);
    let eta = 0.97 * 0.93 * 0.98 * 0.99;
    let want = r.summary.energy_electrodynamic_brake_kwh * eta;
    assert!((r.summary.energy_pantograph_regenerated_kwh - want).abs() < 1e-9 * want);
}

/// The constant-efficiency chain on a catenary that takes back at most 300 kW, and a trapezoid
/// trip to 30 m/s that regenerates more than that.
fn receptive_300_kw() -> (TrainSpec, TopologySpec, ProfileSpec) {
    let (t, g) = constant_chain_json(0.97, 0.93, 0.98, 0.99, 0.0);
    let t = t.replace(r#""supply": "dc_3000v""#, r#""supply": "dc_3000v", "receptivity_kw": 300.0"#);
    (parse_train(&t), parse_topology(&g), trapezoid(30.0, 0.8, 5.0, 0.9))
}

#[test]
fn receptivity_caps_feedback_and_the_rheostat_takes_the_rest() {
    let (train, topo, prof) = receptive_300_kw();
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    let pant = r.columns.get("pantograph_kw").unwrap();
    let min = pant.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(min >= -300.0 - 1e-6, "pantograph fed back {min} kW, receptivity is 300 kW");
    assert!((min + 300.0).abs() < 1e-3, "the limit is reached exactly: {min}");
    assert!(r.summary.energy_rheostat_kwh > 0.0);
    // rheostat converter efficiency is 1: the DC link balances ED regeneration, feedback and heat
    let dc_in = r.columns.get("dc_link_in_kw").unwrap();
    let dc_out = r.columns.get("dc_link_out_kw").unwrap();
    for (a, b) in dc_in.iter().zip(dc_out) {
        assert!((a - b).abs() < 1e-6);
    }
}

#[test]
fn without_rheostat_or_receptivity_friction_brakes_take_over() {
    let (t, _) = constant_chain_json(0.97, 0.93, 0.98, 0.99, 0.2);
    let t = t.replace(r#""supply": "dc_3000v""#, r#""supply": "dc_3000v", "receptivity_kw": 0.0"#);
    let topo = parse_topology(
        r#"{"name": "no-rheostat", "blocks": [
        {"id": "gearbox", "kind": "gearbox", "feeds": "motor"},
        {"id": "motor", "kind": "motor", "feeds": "motor_inverter"},
        {"id": "motor_inverter", "kind": "motor_inverter", "feeds": "dc_link"},
        {"id": "dc_link", "kind": "dc_link", "feeds": "line_inductor"},
        {"id": "line_inductor", "kind": "line_inductor", "feeds": "pantograph"},
        {"id": "pantograph", "kind": "pantograph"}]}"#,
    );
    let train = parse_train(&t);
    let prof = trapezoid(25.0, 0.8, 5.0, 0.8);
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    let pant = r.columns.get("pantograph_kw").unwrap();
    assert!(pant.iter().all(|p| *p >= -1e-6), "nothing may be fed back");
    assert!(r.summary.energy_pantograph_regenerated_kwh < 1e-9);
    // braking energy goes to friction except what the idle losses absorb
    assert!(r.summary.energy_friction_brake_kwh > 0.9 * r.summary.energy_wheel_braking_kwh);
    assert!(r.summary.ed_brake_limited_steps > 0);
}

#[test]
fn neutral_section_exchanges_nothing_and_reports_unserved_demand() {
    let train = train("regional_emu_15kv");
    let topo = topology("T01");
    let mut prof = constant_speed(30.0, 100, 1.0);
    let mut ns = vec![false; 101];
    for f in ns.iter_mut().take(60).skip(40) {
        *f = true;
    }
    prof.neutral_section = Some(ns);
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    let pant = r.columns.get("pantograph_kw").unwrap();
    let uns = r.columns.get("unserved_kw").unwrap();
    let dc_in = r.columns.get("dc_link_in_kw").unwrap();
    for i in 40..60 {
        assert_eq!(pant[i], 0.0);
        assert!((uns[i] - dc_in[i]).abs() < 1e-9);
    }
    assert!(uns[..40].iter().all(|u| *u == 0.0));
    assert!(r.summary.energy_unserved_kwh > 0.0);
    assert!(r.summary.warnings.iter().any(|w| w.contains("neutral")));
}

#[test]
fn gradient_and_curve_forces_by_hand() {
    let (t, g) = constant_chain_json(1.0, 1.0, 1.0, 1.0, 0.0);
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    let mut prof = constant_speed(10.0, 10, 1.0);
    prof.gradient_permille = Some(vec![10.0; 11]);
    prof.curve_radius_m = Some(vec![500.0; 11]);
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    let fg = r.columns.get("force_gradient_kn").unwrap()[0];
    let fc = r.columns.get("force_curve_kn").unwrap()[0];
    assert!((fg - 100e3 * G * 0.010 / 1e3).abs() < 1e-12);
    // Roeckl: 650 / (500 - 55) per mille of the weight
    assert!((fc - 100e3 * G * 650.0 / 445.0 * 1e-3 / 1e3).abs() < 1e-12);
    // with unit efficiencies, the pantograph energy equals the work against all forces;
    // resistance at 10 m/s = 36 km/h: 2 + 0.02 * 36 + 0.0005 * 36^2 kN
    let f_res = 2.0 + 0.02 * 36.0 + 0.0005 * 36.0 * 36.0;
    let e = (fg + fc + f_res) * 1e3;
    let want = e * 100.0 / 3.6e6;
    assert!((r.summary.energy_pantograph_net_kwh - want).abs() < 1e-9 * want);
}

#[test]
fn motor_map_is_interpolated_in_load_and_speed() {
    // a 2-D motor map; at a chosen operating point the motor's electrical power is checked by hand
    let (t, g) = constant_chain_json(1.0, 0.123, 1.0, 1.0, 0.0);
    let t = t.replace(r#""efficiency": 0.123"#, r#""efficiency": {"power_pu": [0.0, 1.0], "speed_pu": [0.0, 1.0], "values": [[0.8, 0.9], [0.9, 0.96]]}"#);
    assert!(t.contains("speed_pu"), "replacement of the motor map failed");
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    let v = 20.0;
    let r = run(&train, &topo, &constant_speed(v, 5, 1.0), &SimulationOptions::default());
    let f = 2000.0 + 20.0 * 3.6 * v + 0.5 * 3.6 * 3.6 * v * v;
    let p_unit = f * v / 4.0;
    let p_pu = p_unit / 800e3;
    let w_pu = v * 5.0 * 2.0 / 0.9 / (5000.0 * std::f64::consts::PI / 30.0);
    let row0 = 0.8 + 0.1 * w_pu;
    let row1 = 0.9 + 0.06 * w_pu;
    let eta = row0 + p_pu * (row1 - row0);
    let want = f * v / eta / 1e3;
    let got = r.columns.get("motor_p_out_kw").unwrap()[0];
    assert!((got - want).abs() < 1e-9, "motor output {got} kW, by hand {want} kW");
}

#[test]
fn receptivity_at_the_dc_link_caps_its_output_and_the_pantograph_gets_that_less_the_line_losses() {
    let (train, topo, prof) = receptive_300_kw();
    let at = |receptivity_at| run(&train, &topo, &prof, &SimulationOptions { receptivity_at, ..Default::default() });
    let (pant, dc) = (at(ReceptivityAt::Pantograph), at(ReceptivityAt::DcLink));
    assert_balanced(&dc);
    let lowest = |r: &railwatt_core::Results, c: &str| r.columns.get(c).unwrap().iter().cloned().fold(f64::INFINITY, f64::min);
    // eq. (42): the DC link gives at most 300 kW; the line inductor (0.99) passes 297 kW of it
    assert!((lowest(&dc, "dc_link_out_kw") + 300.0).abs() < 1e-6, "{}", lowest(&dc, "dc_link_out_kw"));
    assert!((lowest(&dc, "pantograph_kw") + 300.0 * 0.99).abs() < 1e-6, "{}", lowest(&dc, "pantograph_kw"));
    assert!((lowest(&pant, "pantograph_kw") + 300.0).abs() < 1e-3);
    // the 3 kW the pantograph cap lets through the inductor's losses go to the rheostat instead
    assert!(dc.summary.energy_rheostat_kwh > pant.summary.energy_rheostat_kwh);
}

#[test]
fn receptivity_along_the_line_holds_where_it_is_given() {
    let (t, g) = constant_chain_json(0.97, 0.93, 0.98, 0.99, 0.0);
    let (train, topo) = (parse_train(&t), parse_topology(&g));
    // two braking runs: the first where the catenary takes nothing back, the second where it takes
    // all (the train's own receptivity, unlimited)
    let one = trapezoid(25.0, 0.8, 5.0, 0.9);
    let mut prof = one.clone();
    let t_end = *one.time_s.last().unwrap();
    prof.time_s.extend(one.time_s.iter().skip(1).map(|t| t + t_end));
    prof.speed_mps.extend(one.speed_mps.iter().skip(1));
    let half = one.time_s.len();
    prof.receptivity_kw = Some((0..prof.time_s.len()).map(|i| if i < half { 0.0 } else { f64::NAN }).collect());
    let r = run(&train, &topo, &prof, &SimulationOptions::default());
    assert_balanced(&r);
    let (pant, rheo) = (r.columns.get("pantograph_kw").unwrap(), r.columns.get("rheostat_kw").unwrap());
    let split = half - 1;
    assert!(pant[..split].iter().all(|&p| p >= -1e-9), "fed back where the catenary takes nothing");
    assert!(rheo[..split].iter().any(|&p| p > 100.0));
    assert!(pant[split..].iter().any(|&p| p < -100.0));
    assert!(rheo[split..].iter().all(|&p| p == 0.0));
}
