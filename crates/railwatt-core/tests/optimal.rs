//! The energy-optimal planner mode against the heuristic modes and an independent reference.

mod common;

use common::{assert_balanced, energy_price_w, library_track, pantograph_energy, pantograph_map, reference_dp, topology_json, track_csv, train, train_json};
use railwatt_core::planner::{plan, Mode, PlanOptions};
use railwatt_core::vehicle::Vehicle;

const CASES: [(&str, &str); 9] = [
    ("regional_emu_15kv", "regional_140"),
    ("regional_emu_15kv_etransformer", "regional_140"),
    ("regional_emu_15kv", "stgallen_wil"),
    ("battery_emu_15kv", "stgallen_wil"),
    ("high_speed_25kv", "high_speed_line"),
    ("metro_750v", "yizhuang_metro"),
    ("intercity_1500v", "vasteras_kolback"),
    ("freight_traxx_15kv", "fribourg_bern_freight"),
    ("tram_dlc_750v", "tram_line"),
];

fn track(name: &str) -> railwatt_core::spec::track::TrackSpec {
    library_track(name)
}

/// The track with each section given the running time `times[i]`.
fn retimed(k: &railwatt_core::spec::track::TrackSpec, times: &[f64]) -> railwatt_core::spec::track::TrackSpec {
    let mut k = k.clone();
    let stops: Vec<usize> = k.rows.iter().enumerate().filter(|(_, r)| r.stop.is_some()).map(|(i, _)| i).collect();
    for (w, &t) in stops[1..].iter().zip(times) {
        k.rows[*w].travel_time_s = Some(t);
    }
    k
}

#[test]
fn energy_optimal_beats_the_heuristics_on_every_library_case() {
    let mut report = String::new();
    for (tn, kn) in CASES {
        let veh = Vehicle::from_spec(&train(tn).vehicle);
        let k = track(kn);
        let po = |mode| PlanOptions { mode, ..Default::default() };
        let t0 = std::time::Instant::now();
        let o = plan(&veh, &k, &po(Mode::EnergyOptimal)).unwrap();
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        // the heuristics at the optimum's running times (fitted to 0.01 s), and the optimum moved
        // to exactly their times with its time price (dE/dT = -lambda): at 100-10 000 kW, the
        // heuristics' own time tolerance would otherwise be worth as much as the differences
        let times: Vec<f64> = o.sections.iter().map(|s| s.achieved_s).collect();
        let kt = retimed(&k, &times);
        let fine = |mode| PlanOptions { mode, tolerance_s: 0.01, ..Default::default() };
        let c = plan(&veh, &kt, &fine(Mode::Coasting)).unwrap();
        let r = plan(&veh, &kt, &fine(Mode::ReducedSpeed)).unwrap();
        let at = |h: &railwatt_core::planner::Plan| -> f64 {
            o.sections
                .iter()
                .zip(&h.sections)
                .map(|(so, sh)| so.energy_wheel_traction_kwh * 3.6e6 + so.time_price_kw.unwrap_or(0.0) * 1e3 * (so.achieved_s - sh.achieved_s))
                .sum()
        };
        let (ec, er) = (c.energy_wheel_traction_j, r.energy_wheel_traction_j);
        let (eoc, eor) = (at(&c), at(&r));
        let eo = o.energy_wheel_traction_j;
        report.push_str(&format!(
            "{tn} on {kn}: energy-optimal {:.2} kWh, coasting {:.2}, reduced speed {:.2}: {:.2} % less than coasting ({ms:.0} ms)\n",
            eo / 3.6e6,
            ec / 3.6e6,
            er / 3.6e6,
            100.0 * (1.0 - eoc / ec)
        ));
        for ((so, sc), sr) in o.sections.iter().zip(&c.sections).zip(&r.sections) {
            if so.mode == "energy-optimal" {
                assert!((sc.achieved_s - so.achieved_s).abs() <= 0.01 && (sr.achieved_s - so.achieved_s).abs() <= 0.01);
            }
            report.push_str(&format!(
                "   {} -> {}: {:.1} s, {:.4} / {:.4} / {:.4} kWh\n",
                so.from, so.to, so.achieved_s, so.energy_wheel_traction_kwh, sc.energy_wheel_traction_kwh, sr.energy_wheel_traction_kwh
            ));
        }
        println!("{report}");
        // on flat sections accelerate-coast-brake, which coasting mode fits, is itself the
        // optimum of the wheel objective: there the two agree to the DP's resolution (a few
        // 1e-5), which is the only slack allowed
        assert!(eoc <= ec * (1.0 + 1e-4) && eor <= er * (1.0 + 1e-4), "{report}");
        report.clear();
    }
}

/// One section from `rows` (stop, km, limit km/h, height m), the second stop's running time `t_s`.
fn single_stop(rows: &[(&str, f64, f64, f64)], t_s: f64) -> railwatt_core::spec::track::TrackSpec {
    let mut csv = String::from("stop,distance_km,speed_limit_kmh,height_m,travel_time_s\n");
    for (i, (stop, km, lim, hgt)) in rows.iter().enumerate() {
        let t = if i + 1 == rows.len() { format!("{t_s}") } else { String::new() };
        csv.push_str(&format!("{stop},{km},{lim},{hgt},{t}\n"));
    }
    track_csv(&csv, "case")
}

fn against_reference(tn: &str, k: &railwatt_core::spec::track::TrackSpec, what: &str) {
    let veh = Vehicle::from_spec(&train(tn).vehicle);
    let t0 = std::time::Instant::now();
    let p = plan(&veh, k, &PlanOptions { mode: Mode::EnergyOptimal, ..Default::default() }).unwrap();
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let s = &p.sections[0];
    assert_eq!(s.mode, "energy-optimal");
    let (tr, er) = reference_dp::reference(&veh, k, 0.05, 24, 5.0);
    // at equal running time: the planner's energy moved to the reference's time with its time
    // price (dE/dT = -lambda at the optimum; the times differ by a fraction of a second)
    let lambda = energy_price_w(None, s.time_price_kw.unwrap());
    let ep = p.energy_wheel_traction_j + lambda * (s.achieved_s - tr);
    println!(
        "{what}: planner {:.4} kWh in {:.2} s ({ms:.0} ms; {:.4} kWh at the reference's time), reference {:.4} kWh in {tr:.2} s: {:+.3} %",
        p.energy_wheel_traction_j / 3.6e6,
        s.achieved_s,
        ep / 3.6e6,
        er / 3.6e6,
        100.0 * (ep / er - 1.0)
    );
    assert!((s.achieved_s - s.scheduled_s).abs() <= 0.05 + 1e-9, "{what}: planner time {} for {}", s.achieved_s, s.scheduled_s);
    assert!((tr - s.scheduled_s).abs() <= 0.3, "{what}: reference time {tr} for {}", s.scheduled_s);
    // the accuracy asked of the planner: 0.1 % (measured: -0.012 % to +0.000 %)
    assert!((ep / er - 1.0).abs() <= 1e-3, "{what}: planner {ep} J, reference {er} J");
}

#[test]
fn matches_the_reference_on_flat_track() {
    let k = single_stop(&[("A", 0.0, 140.0, 0.0), ("B", 3.0, 140.0, 0.0)], 170.0);
    against_reference("regional_emu_15kv", &k, "flat 3 km");
}

#[test]
fn matches_the_reference_on_a_graded_track() {
    // up 15 per mille, a crest, down 20 per mille, with a speed restriction on the descent
    let k = single_stop(
        &[("A", 0.0, 120.0, 0.0), ("", 1.0, 120.0, 0.0), ("", 2.0, 120.0, 15.0), ("", 2.6, 80.0, 15.0), ("", 3.2, 120.0, 3.0), ("B", 4.0, 120.0, 3.0)],
        215.0,
    );
    against_reference("regional_emu_15kv", &k, "graded 4 km");
}

/// The gap between the energy-optimal plan on the planner's grid and on the grid halved in space
/// and speed, at equal running time (with the halved grid's time price), for `train` on the section
/// `rows` run in `1 + margin` times its all-out time.
fn grid_vs_halving(train_name: &str, rows: &[(&str, f64, f64, f64)], margin: f64) -> f64 {
    let veh = Vehicle::from_spec(&train(train_name).vehicle);
    let all_out = plan(&veh, &single_stop(rows, 1e5), &PlanOptions { mode: Mode::AllOut, ..Default::default() }).unwrap().sections[0].achieved_s;
    let k = single_stop(rows, (all_out * (1.0 + margin)).round());
    let run = |step: f64, dv: f64| {
        let p = plan(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, max_step_m: step, speed_step_mps: dv, ..Default::default() }).unwrap();
        let s = &p.sections[0];
        assert!((s.achieved_s - s.scheduled_s).abs() <= 0.05 + 1e-9, "steps {step} m: {} s for {} s", s.achieved_s, s.scheduled_s);
        (p.energy_wheel_traction_j, s.achieved_s, s.time_price_kw.unwrap() * 1e3)
    };
    let (e, t, _) = run(5.0, 0.05);
    let (eh, th, lh) = run(2.5, 0.025);
    e / (eh + lh * (th - t)) - 1.0
}

/// A climb into the stop (a family section: 46 km/h for 4.4 km down 13 and 33 per mille, then
/// 2.5 km up 12 per mille): the train coasts up and brakes late, from a low speed. A step of
/// constant deceleration from point to point brakes the last few metres too gently (at 5 m, a
/// second late); with the steps halved toward the stop the plan on the planner's grid and on the
/// grid halved in space and speed agree within the issue's 0.05 % (without: 0.11 %).
#[test]
fn a_climb_into_the_stop_converges_under_refinement() {
    let gap =
        grid_vs_halving("regional_emu_15kv", &[("A", 0.0, 46.0, 0.0), ("", 1.291, 46.0, -17.4), ("", 4.36, 156.0, -118.4), ("B", 6.849, 156.0, -87.8)], 0.33);
    println!("climb into the stop, margin 33 %: grid vs halving {:+.4} %", 100.0 * gap);
    assert!(gap.abs() <= 5e-4, "grid vs halving {:+.4} %", 100.0 * gap);
}

/// A short accelerate-and-coast (a family section: 2.1 km down 17 per mille, 34 % margin): the
/// acceleration ends at 22 km/h after 30 m, and the train coasts to the brake. On the grid the step
/// where it ends runs at constant acceleration, 7 ms slower than full traction then coasting for
/// the same energy; driven as those two, the grid and its halving agree within 0.01 % (without:
/// 0.054 %).
#[test]
fn the_end_of_an_acceleration_converges_under_refinement() {
    let gap = grid_vs_halving("intercity_1500v", &[("A", 0.0, 98.0, 0.0), ("B", 2.1172, 98.0, -35.482)], 0.34);
    println!("accelerate and coast down 17 per mille, margin 34 %: grid vs halving {:+.4} %", 100.0 * gap);
    assert!(gap.abs() <= 1e-4, "grid vs halving {:+.4} %", 100.0 * gap);
}

#[test]
fn keeps_the_time_where_it_jumps_with_the_time_price() {
    // the running time jumps by seconds as the time price changes (near-equivalent ways up the
    // climb): the drives on either side are mixed to the scheduled time, within its tolerance
    let (veh, k0) = common::pathological_climb();
    let a = plan(&veh, &retimed(&k0, &[1e4]), &PlanOptions { mode: Mode::AllOut, ..Default::default() }).unwrap();
    for margin in [0.15, 0.20, 0.25] {
        let t = (a.sections[0].achieved_s * (1.0 + margin)).round();
        let k = retimed(&k0, &[t]);
        let p = plan(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, ..Default::default() }).unwrap();
        let s = &p.sections[0];
        assert_eq!(s.mode, "energy-optimal");
        assert!((s.achieved_s - t).abs() <= 0.05 + 1e-9, "margin {margin}: {} s for {t} s", s.achieved_s);
        // no more than the heuristics at that time
        for mode in [Mode::Coasting, Mode::ReducedSpeed] {
            let h = plan(&veh, &retimed(&k, &[s.achieved_s]), &PlanOptions { mode, tolerance_s: 0.01, ..Default::default() }).unwrap();
            let at = p.energy_wheel_traction_j + s.time_price_kw.unwrap() * 1e3 * (s.achieved_s - h.sections[0].achieved_s);
            assert!(at <= h.energy_wheel_traction_j * (1.0 + 1e-4), "margin {margin}: {at} J against {} {} J", mode.name(), h.energy_wheel_traction_j);
        }
    }
}

/// The first section of the Yizhuang metro line (real limits and gradients).
fn yizhuang_first_section() -> railwatt_core::spec::track::TrackSpec {
    let full = track("yizhuang_metro");
    let mut rows = Vec::new();
    let mut stops = 0;
    for r in full.rows {
        if r.stop.is_some() {
            stops += 1;
        }
        rows.push(r);
        if stops == 2 {
            break;
        }
    }
    railwatt_core::spec::track::TrackSpec { name: "yizhuang_1".into(), source: String::new(), rows }
}

#[test]
fn matches_the_reference_on_a_real_profile() {
    against_reference("metro_750v", &yizhuang_first_section(), "Yizhuang section 1");
}

/// The planned speed at position `s` (steps of constant acceleration in time: `v^2` linear in
/// the position), m/s.
fn speed_at(p: &railwatt_core::planner::Plan, s: f64) -> f64 {
    let st = p.steps.iter().filter(|st| st.ds > 0.0).find(|st| st.s + st.ds >= s - 1e-9).expect("a step reaches the position");
    let x = ((s - st.s) / st.ds).clamp(0.0, 1.0);
    (st.v0 * st.v0 + (st.v1 * st.v1 - st.v0 * st.v0) * x).max(0.0).sqrt()
}

fn track_json(k: &railwatt_core::spec::track::TrackSpec) -> String {
    serde_json::to_string(k).unwrap()
}

/// Both objectives' plans, with their switches inside steps where a mix of two drives has them.
#[test]
fn plans_keep_limits_comfort_timetable_and_balance() {
    use railwatt_core::planner::optimal::Objective;
    for (tn, kn) in [("regional_emu_15kv", "stgallen_wil"), ("metro_750v", "yizhuang_metro"), ("tram_dlc_750v", "tram_line")] {
        let t = train(tn);
        let veh = Vehicle::from_spec(&t.vehicle);
        let k = track(kn);
        let topology = t.topology.as_deref().unwrap_or("T01");
        let map = pantograph_map(&t);
        let a = plan(&veh, &k, &PlanOptions { mode: Mode::AllOut, ..Default::default() }).unwrap();
        let (a_max, b) = veh.comfort.unwrap();
        for objective in [Objective::Wheel, Objective::Pantograph] {
            let what = format!("{tn} on {kn}, {} objective", objective.name());
            let o = railwatt_core::planner::plan_with(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, objective, ..Default::default() }, Some(&map), None)
                .unwrap();
            for so in &o.steps {
                // the all-out drive is the braking envelope of every limit (tested with the planner)
                let (u0, u1) = (speed_at(&a, so.s), speed_at(&a, so.s + so.ds));
                assert!(so.v1 <= u1 + 1e-9 && so.v0 <= u0 + 1e-9, "{what}: {} m/s above all-out {u1} at {} m", so.v1, so.s);
                if so.ds > 0.0 {
                    let acc = so.acceleration();
                    assert!(acc <= a_max + 1e-9 && acc >= -b - 1e-9, "{what}: acceleration {acc} at {} m", so.s);
                }
            }
            for s in &o.sections {
                assert_eq!(s.mode, "energy-optimal");
                assert!((s.achieved_s - s.scheduled_s).abs() <= 0.05 + 1e-9, "{what}: {} s for {} s", s.achieved_s, s.scheduled_s);
            }
            let opts = format!(r#"{{"mode": "energy-optimal", "objective": "{}"}}"#, objective.name());
            let (p, r) = railwatt_core::plan_and_simulate_documents(&train_json(tn), &topology_json(topology), &track_json(&k), &opts, "{}").unwrap();
            assert_balanced(&r);
            assert_eq!(r.summary.traction_limit_exceeded_steps, 0, "{what}");
            assert!((r.summary.energy_wheel_traction_kwh - p.energy_wheel_traction_j / 3.6e6).abs() < 1e-9 * r.summary.energy_wheel_traction_kwh);
        }
    }
}

#[test]
fn a_total_running_time_is_distributed_for_less_energy() {
    let t = train("regional_emu_15kv");
    let veh = Vehicle::from_spec(&t.vehicle);
    let k = track("regional_140");
    let per_section = plan(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, ..Default::default() }).unwrap();
    let total = PlanOptions { mode: Mode::EnergyOptimal, total_time_s: Some(per_section.duration_s), ..Default::default() };
    let o = plan(&veh, &k, &total).unwrap();
    println!(
        "Regional 140 in {:.1} s: timetable {:.3} kWh, distributed {:.3} kWh in {:.1} s",
        per_section.duration_s,
        per_section.energy_wheel_traction_j / 3.6e6,
        o.energy_wheel_traction_j / 3.6e6,
        o.duration_s
    );
    assert!((o.duration_s - per_section.duration_s).abs() <= 1.0);
    assert!(o.energy_wheel_traction_j < per_section.energy_wheel_traction_j);
    // one time price for the whole run
    let prices: Vec<f64> = o.sections.iter().map(|s| s.time_price_kw.unwrap()).collect();
    assert!(prices.iter().all(|&p| p == prices[0]));
    // a margin on top of all-out
    let a = plan(&veh, &k, &PlanOptions { mode: Mode::AllOut, ..Default::default() }).unwrap();
    let m = plan(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, time_margin_percent: Some(8.0), ..Default::default() }).unwrap();
    let running = |p: &railwatt_core::planner::Plan| p.sections.iter().map(|s| s.achieved_s).sum::<f64>();
    assert!((running(&m) - 1.08 * running(&a)).abs() <= 1.0, "{} for {}", running(&m), 1.08 * running(&a));
    // too short a total time is refused, naming the field
    let e = plan(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, total_time_s: Some(0.5 * a.duration_s), ..Default::default() }).unwrap_err();
    assert!(e.issues().iter().any(|i| i.path == "total_time_s"), "{e}");
    // and so is a total time in another mode
    let e = plan(&veh, &k, &PlanOptions { mode: Mode::Coasting, time_margin_percent: Some(5.0), ..Default::default() }).unwrap_err();
    assert!(e.issues().iter().any(|i| i.path == "time_margin_percent"), "{e}");
}

#[test]
fn the_pantograph_objective_credits_the_chain() {
    let mut report = String::new();
    for (tn, kn) in CASES {
        let t = train(tn);
        let k = track(kn);
        let (tj, gj) = (train_json(tn), topology_json(t.topology.as_deref().unwrap_or("T01")));
        // net energy at the pantograph with the storage brought back to its start state (a battery
        // train may end with more or less charge than it started with)
        let run = |k: &railwatt_core::spec::track::TrackSpec, opts: &str| {
            let (p, r) = railwatt_core::plan_and_simulate_documents(&tj, &gj, &track_json(k), opts, "{}").unwrap();
            assert_balanced(&r);
            let mut s = r.summary;
            s.energy_pantograph_net_kwh = s.energy_pantograph_net_corrected_kwh.unwrap_or(s.energy_pantograph_net_kwh);
            (p, s)
        };
        let (pp, sp) = run(&k, r#"{"mode": "energy-optimal", "objective": "pantograph"}"#);
        assert_eq!(pp.summary().objective.as_deref(), Some("pantograph"));
        // the time within the tolerance, as at the wheel
        for s in &pp.sections {
            assert!((s.achieved_s - s.scheduled_s).abs() <= 0.05 + 1e-9, "{tn} on {kn}: {} s for {} s", s.achieved_s, s.scheduled_s);
        }
        // the wheel objective and the heuristics at the same running times; the pantograph plan
        // moved to them with its time price
        let times: Vec<f64> = pp.sections.iter().map(|s| s.achieved_s).collect();
        let kt = retimed(&k, &times);
        let (pw, sw) = run(&kt, r#"{"mode": "energy-optimal", "objective": "wheel"}"#);
        let (pc, sc) = run(&kt, r#"{"mode": "coasting", "tolerance_s": 0.01}"#);
        let (pr, sr) = run(&kt, r#"{"mode": "reduced-speed", "tolerance_s": 0.01}"#);
        let at = |h: &railwatt_core::planner::Plan| -> f64 {
            sp.energy_pantograph_net_kwh
                + pp.sections.iter().zip(&h.sections).map(|(a, b)| a.time_price_kw.unwrap_or(0.0) * (a.achieved_s - b.achieved_s) / 3600.0).sum::<f64>()
        };
        report.push_str(&format!(
            "{tn} on {kn}: net at the pantograph: pantograph objective {:.2} kWh, wheel objective {:.2}, coasting {:.2} ({:.1} % less), reduced speed {:.2}\n",
            sp.energy_pantograph_net_kwh,
            sw.energy_pantograph_net_kwh,
            sc.energy_pantograph_net_kwh,
            100.0 * (1.0 - at(&pc) / sc.energy_pantograph_net_kwh),
            sr.energy_pantograph_net_kwh
        ));
        println!("{report}");
        assert!(at(&pw) <= sw.energy_pantograph_net_kwh * (1.0 + 1e-3), "{report}");
        assert!(at(&pc) <= sc.energy_pantograph_net_kwh && at(&pr) <= sr.energy_pantograph_net_kwh, "{report}");
        report.clear();
    }
    // without the chain the objective is refused
    let veh = Vehicle::from_spec(&train("regional_emu_15kv").vehicle);
    let e = plan(
        &veh,
        &track("tram_line"),
        &PlanOptions { mode: Mode::EnergyOptimal, objective: railwatt_core::planner::optimal::Objective::Pantograph, ..Default::default() },
    )
    .unwrap_err();
    assert!(e.issues().iter().any(|i| i.path == "objective"), "{e}");
}

#[test]
fn no_traction_on_neutral_sections() {
    let csv = "stop,distance_km,speed_limit_kmh,height_m,travel_time_s,neutral_section\n\
               A,0,140,0,,0\n,2.0,140,0,,1\n,2.4,140,10,,0\nB,5.0,140,0,230,0\n";
    let k = track_csv(csv, "neutral");
    let veh = Vehicle::from_spec(&train("regional_emu_15kv").vehicle);
    let o = plan(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, ..Default::default() }).unwrap();
    assert_eq!(o.sections[0].mode, "energy-optimal");
    let mut on_neutral = 0;
    for st in o.steps.iter().filter(|s| s.neutral) {
        let f: f64 = veh.step_forces(st.acceleration(), 0.5 * (st.v0 + st.v1), st.tunnel, st.gradient_permille, st.radius).iter().sum();
        assert!(f <= 1e-6 * veh.mass, "traction {f} N on the neutral section at {} m", st.s);
        on_neutral += 1;
    }
    assert!(on_neutral > 50);
}

mod random_tracks {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

        /// Random single-stop tracks (gradients, speed limits, a neutral section): the planner
        /// never fails where all-out can run, keeps the time within 1 s, stays under the all-out
        /// speeds and the comfort limits, and needs no more traction energy than coasting mode
        /// at its running time.
        #[test]
        fn random_graded_sections(
            heights in prop::collection::vec(-25.0f64..25.0, 6),
            limits in prop::collection::vec(prop::sample::select(vec![60.0, 80.0, 100.0, 120.0, 140.0]), 6),
            neutral_at in prop::option::of(1usize..5),
            margin in 0.03f64..0.4,
        ) {
            let mut csv = String::from("stop,distance_km,speed_limit_kmh,height_m,neutral_section,travel_time_s\n");
            let mut h = 0.0;
            for i in 0..6 {
                let stop = if i == 0 { "A" } else { "" };
                csv.push_str(&format!("{stop},{},{},{h},{},\n", 0.8 * i as f64, limits[i], (neutral_at == Some(i)) as u8));
                h += heights[i];
            }
            csv.push_str(&format!("B,4.8,{},{h},0,1\n", limits[5]));
            let veh = Vehicle::from_spec(&train("regional_emu_15kv").vehicle);
            let k0 = track_csv(&csv, "random");
            // a climb too steep for the train is refused by every mode alike
            let Ok(a) = plan(&veh, &k0, &PlanOptions { mode: Mode::AllOut, ..Default::default() }) else { return Ok(()) };
            let t = (a.sections[0].achieved_s * (1.0 + margin)).round();
            let k = retimed(&k0, &[t]);
            let o = plan(&veh, &k, &PlanOptions { mode: Mode::EnergyOptimal, ..Default::default() }).unwrap();
            let s = &o.sections[0];
            prop_assert_eq!(s.mode.as_str(), "energy-optimal");
            prop_assert!((s.achieved_s - t).abs() <= 0.05 + 1e-9, "{} s for {t} s", s.achieved_s);
            let (a_max, b) = veh.comfort.unwrap();
            for so in &o.steps {
                prop_assert!(so.v1 <= speed_at(&a, so.s + so.ds) + 1e-9);
                let acc = so.acceleration();
                // gravity alone may decelerate beyond the comfort limit on the steepest climbs
                let coast = -(veh.resistance.force(0.5 * (so.v0 + so.v1), so.tunnel) + veh.gradient_force(so.gradient_permille)) / veh.mass_eff;
                prop_assert!(acc <= a_max + 1e-9 && acc >= (-b).min(coast) - 1e-6, "acceleration {acc} at {} m", so.s);
            }
            let c = plan(&veh, &retimed(&k, &[s.achieved_s]), &PlanOptions { mode: Mode::Coasting, tolerance_s: 0.01, ..Default::default() }).unwrap();
            let sc = &c.sections[0];
            let eo = s.energy_wheel_traction_kwh + s.time_price_kw.unwrap() * (s.achieved_s - sc.achieved_s) / 3600.0;
            prop_assert!(eo <= sc.energy_wheel_traction_kwh * (1.0 + 1e-4) + 1e-6, "optimal {eo} kWh, coasting {} kWh", sc.energy_wheel_traction_kwh);
        }
    }
}

/// The pantograph objective against the reference DP (its controls with levels of the force, as
/// the chain's table needs: see `reference_dp::reference_with`) on the regional train (T01) and the
/// metro (T03), on the planner's grid and on the grid halved in space and speed. The plain
/// reference cannot pulse inside its steps, only alternate whole steps, so on its grid it stays
/// above the optimum where pulsing pays (the metro: its energy falls by 0.03 % with every halving);
/// the planner pulses ([`StepCost::relaxed_energy`]) and must come within 0.1 % of the same
/// reference run on the pulsed costs (the relaxed problem, whose optimum finer and finer
/// alternation approaches), and never above the plain one. The planner's energy is counted on its
/// own steps through the plain table, pulses and all, so the pulses must be driven to count.
#[test]
fn the_pantograph_objective_matches_the_reference_on_its_grid_and_the_halved_one() {
    use railwatt_core::planner::optimal::{Objective, StepCost};
    let graded = [("A", 0.0, 120.0, 0.0), ("", 1.0, 120.0, 10.0), ("", 2.0, 120.0, 10.0), ("B", 3.0, 120.0, -5.0)];
    let regional = |rows: &[(&str, f64, f64, f64)], margin: f64| {
        let veh = Vehicle::from_spec(&train("regional_emu_15kv").vehicle);
        let all_out = plan(&veh, &single_stop(rows, 1e5), &PlanOptions { mode: Mode::AllOut, ..Default::default() }).unwrap().sections[0].achieved_s;
        single_stop(rows, (all_out * (1.0 + margin)).round())
    };
    // the gap allowed: the issue's 0.1 %
    let cases = [
        ("regional_emu_15kv", "flat 3 km", regional(&[("A", 0.0, 140.0, 0.0), ("B", 3.0, 140.0, 0.0)], 0.25), 1e-3),
        ("regional_emu_15kv", "+10 / 0 / -15 per mille", regional(&graded, 0.2), 1e-3),
        ("metro_750v", "Yizhuang section 1", yizhuang_first_section(), 1e-3),
    ];
    // the references, each case's two on a thread of its own (the pulsed one takes minutes)
    let references: Vec<((f64, f64), (f64, f64))> = std::thread::scope(|scope| {
        let runs: Vec<_> = cases
            .iter()
            .map(|(tn, _, k, _)| {
                scope.spawn(move || {
                    let t = train(tn);
                    let map = pantograph_map(&t);
                    let veh = Vehicle::from_spec(&t.vehicle);
                    let cost = StepCost::Pantograph(&map);
                    let plain =
                        reference_dp::reference_with(&veh, k, 0.05, (12, 20), 5.0, |g, kk, v0, v1, ds, dt, _| cost.energy(&veh, g, kk, v0, v1, ds, dt).0);
                    (plain, reference_dp::reference_with(&veh, k, 0.05, reference_dp::PULSED_CONTROLS, 5.0, reference_dp::pulsed(&veh, cost)))
                })
            })
            .collect();
        runs.into_iter().map(|r| r.join().expect("a reference runs")).collect()
    });
    for ((tn, what, k, gap), ((tr, er), (tx, ex))) in cases.into_iter().zip(references) {
        let t = train(tn);
        let map = pantograph_map(&t);
        let veh = Vehicle::from_spec(&t.vehicle);
        let mut on_grid = None;
        for (step, dv) in [(5.0, 0.05), (2.5, 0.025)] {
            let opts = PlanOptions { mode: Mode::EnergyOptimal, objective: Objective::Pantograph, max_step_m: step, speed_step_mps: dv, ..Default::default() };
            let p = railwatt_core::planner::plan_with(&veh, &k, &opts, Some(&map), None).unwrap();
            let s = &p.sections[0];
            // at the references' times, with the planner's price (that of the energy above the
            // standstill draw)
            let lambda = energy_price_w(Some(&map), s.time_price_kw.unwrap());
            let at = |t: f64| pantograph_energy(&veh, &map, &p) + lambda * (s.achieved_s - t);
            let (e, ep) = (at(tr), at(tx));
            println!(
                "{tn}, {what}, steps {step} m, {dv} m/s: planner {:.4} kWh ({:.2} s planned); reference {:.4} kWh at {tr:.2} s: {:+.3} %, pulsed {:.4} kWh at {tx:.2} s: {:+.3} %",
                e / 3.6e6,
                s.achieved_s,
                er / 3.6e6,
                100.0 * (e / er - 1.0),
                ex / 3.6e6,
                100.0 * (ep / ex - 1.0)
            );
            assert!((s.achieved_s - s.scheduled_s).abs() <= 0.05 + 1e-9, "{what}: {} s for {} s", s.achieved_s, s.scheduled_s);
            assert!(e <= er * (1.0 + 1e-4), "{what}, steps {step} m: planner {e} J, reference {er} J");
            assert!((ep / ex - 1.0).abs() <= gap, "{what}, steps {step} m: planner {ep} J, pulsed reference {ex} J");
            // the issue's 0.05 % between a grid and its halving
            let e0 = *on_grid.get_or_insert(e);
            assert!((e / e0 - 1.0).abs() <= 5e-4, "{what}: {e} J on the halved grid, {e0} J on the planner's");
        }
    }
}

/// A total running time over two sections, for both objectives, against the reference run over the
/// whole line with one time price bisected on the summed time ([`reference_dp::reference_total_with`]):
/// the planner must spend the margin where the reference does, within the issue's 0.1 % at equal
/// running time, and keep the total within the tolerance of a single section's time.
#[test]
fn a_total_running_time_matches_the_reference_for_both_objectives() {
    use railwatt_core::planner::optimal::{Objective, StepCost};
    // a flat section and a graded one, whose descent saves time cheaply
    let k = track_csv(
        "stop,distance_km,speed_limit_kmh,height_m,travel_time_s,stopping_time_min\n\
         A,0,140,0,,\n\
         B,2,140,0,1000,0.5\n\
         ,3,140,10,,\n\
         ,4,140,10,,\n\
         C,5,140,-5,1000,\n",
        "two sections",
    );
    let t = train("regional_emu_15kv");
    let veh = Vehicle::from_spec(&t.vehicle);
    let map = pantograph_map(&t);
    let running = |p: &railwatt_core::planner::Plan| p.sections.iter().map(|s| s.achieved_s).sum::<f64>();
    let all_out = running(&plan(&veh, &k, &PlanOptions { mode: Mode::AllOut, ..Default::default() }).unwrap());
    let margin = 20.0;
    let total = all_out * (1.0 + margin / 100.0);
    let cost = StepCost::Pantograph(&map);
    for objective in [Objective::Wheel, Objective::Pantograph] {
        let opts = PlanOptions { mode: Mode::EnergyOptimal, objective, time_margin_percent: Some(margin), ..Default::default() };
        let p = railwatt_core::planner::plan_with(&veh, &k, &opts, Some(&map), None).unwrap();
        assert_eq!(p.sections.len(), 2);
        let prices: Vec<f64> = p.sections.iter().map(|s| s.time_price_kw.unwrap()).collect();
        assert!(prices.iter().all(|&x| x == prices[0]), "one time price: {prices:?}");
        let (e, lambda, (tr, er)) = match objective {
            Objective::Wheel => (
                p.energy_wheel_traction_j,
                energy_price_w(None, prices[0]),
                reference_dp::reference_total_with(&veh, &k, 0.05, (24, 0), 5.0, total, reference_dp::wheel(&veh)),
            ),
            Objective::Pantograph => {
                // on the pulsed costs, as the single-section check
                let r = reference_dp::reference_total_with(&veh, &k, 0.05, (12, 20), 5.0, total, reference_dp::pulsed(&veh, cost));
                (pantograph_energy(&veh, &map, &p), energy_price_w(Some(&map), prices[0]), r)
            }
        };
        let achieved = running(&p);
        let at_reference = e + lambda * (achieved - tr);
        println!(
            "{objective:?}: planner {:.4} kWh in {achieved:.2} s ({:.1} + {:.1} s), reference {:.4} kWh in {tr:.2} s, for {total:.2} s: {:+.3} %",
            e / 3.6e6,
            p.sections[0].achieved_s,
            p.sections[1].achieved_s,
            er / 3.6e6,
            100.0 * (at_reference / er - 1.0)
        );
        assert!((achieved - total).abs() <= 0.05 + 1e-9, "{objective:?}: {achieved} s for {total} s");
        assert!((tr - total).abs() <= 0.3, "{objective:?}: reference {tr} s for {total} s");
        assert!((at_reference / er - 1.0).abs() <= 1e-3, "{objective:?}: planner {at_reference} J, reference {er} J");
    }
}
