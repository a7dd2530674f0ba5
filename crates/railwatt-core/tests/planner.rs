//! The trajectory planner: Regional 140 against its timetable, and hand-checkable cases.

mod common;

use common::*;
use railwatt_core::planner::section::Drive;
use railwatt_core::planner::{plan, Mode, Plan, PlanOptions};
use railwatt_core::spec::track::{TrackRow, TrackSpec};
use railwatt_core::spec::SimulationOptions;
use railwatt_core::vehicle::Vehicle;

fn vehicle() -> Vehicle {
    Vehicle::from_spec(&train("regional_emu_15kv").vehicle)
}

fn opts(mode: Mode) -> PlanOptions {
    PlanOptions { mode, ..Default::default() }
}

/// Every step within the limits of the track (with the train length), the comfort limits, and the
/// effort curve; stops at stations.
fn check_feasible(p: &Plan, veh: &Vehicle, track: &TrackSpec) {
    let line = railwatt_core::planner::compile_track(track).unwrap();
    let (a_max, b_max) = veh.comfort.unwrap();
    for st in &p.steps {
        let a = st.acceleration();
        assert!(a <= a_max + 1e-9, "acceleration {a} at {} m", st.s);
        if st.drive != Drive::Coast {
            assert!(a >= -b_max - 1e-9, "deceleration {a} at {} m", st.s);
        }
        if st.ds > 0.0 {
            // the limit holding anywhere under the train during the step
            let lo = (st.s - veh.length).max(0.0);
            let mut lim = f64::INFINITY;
            for k in 0..line.start.len() {
                let seg_end = if k + 1 < line.start.len() { line.start[k + 1] } else { line.end };
                if seg_end > lo && line.start[k] < st.s + st.ds {
                    lim = lim.min(line.limit[k]);
                }
            }
            assert!(st.v0.max(st.v1) <= lim + 1e-9, "speed {} km/h over the limit {} km/h at {} m", st.v0.max(st.v1) * 3.6, lim * 3.6, st.s);
        }
    }
    // stations: the train is at rest exactly at each station position
    for &(_, x) in &line.stations[1..] {
        let arrive = p.steps.iter().find(|s| (s.s + s.ds - x).abs() < 1e-9 && s.ds > 0.0).expect("a step ends at the station");
        assert_eq!(arrive.v1, 0.0);
        assert!((arrive.s + arrive.ds - x).abs() <= 0.5);
    }
}

#[test]
fn regional_140_keeps_the_timetable_in_both_timetable_modes() {
    let veh = vehicle();
    let track = regional_140();
    for mode in [Mode::ReducedSpeed, Mode::Coasting] {
        let p = plan(&veh, &track, &opts(mode)).unwrap();
        assert_eq!(p.sections.len(), 14);
        for s in &p.sections {
            if s.all_out_s < s.scheduled_s {
                assert!(
                    (s.achieved_s - s.scheduled_s).abs() <= 1.0,
                    "{:?}: {} -> {} achieved {} s, scheduled {} s",
                    mode,
                    s.from,
                    s.to,
                    s.achieved_s,
                    s.scheduled_s
                );
                assert_eq!(s.mode, mode.name());
            } else {
                assert_eq!(s.mode, "all-out");
                assert!(s.shortfall_s > 0.0);
            }
        }
        check_feasible(&p, &veh, &track);
    }
}

#[test]
fn all_out_is_fastest_and_coasting_needs_less_traction_than_reduced_speed() {
    let veh = vehicle();
    let track = regional_140();
    let a = plan(&veh, &track, &opts(Mode::AllOut)).unwrap();
    let r = plan(&veh, &track, &opts(Mode::ReducedSpeed)).unwrap();
    let c = plan(&veh, &track, &opts(Mode::Coasting)).unwrap();
    check_feasible(&a, &veh, &track);
    for i in 0..a.sections.len() {
        assert!(a.sections[i].achieved_s <= r.sections[i].achieved_s + 1e-9);
        assert!(a.sections[i].achieved_s <= c.sections[i].achieved_s + 1e-9);
    }
    assert!(
        c.energy_wheel_traction_j < r.energy_wheel_traction_j,
        "coasting {} kWh, reduced {} kWh",
        c.energy_wheel_traction_j / 3.6e6,
        r.energy_wheel_traction_j / 3.6e6
    );
    assert!(r.energy_wheel_traction_j < a.energy_wheel_traction_j);
    // the timetable: 4140 s from the departure at A to the arrival at O
    assert!((c.duration_s - 4140.0).abs() < 14.0, "{}", c.duration_s);
}

#[test]
fn planned_trajectories_simulate_with_balanced_energy_and_within_the_effort_curve() {
    let t = train("regional_emu_15kv");
    let veh = Vehicle::from_spec(&t.vehicle);
    let track = regional_140();
    for mode in [Mode::AllOut, Mode::ReducedSpeed, Mode::Coasting] {
        let p = plan(&veh, &track, &opts(mode)).unwrap();
        let r = run(&t, &topology("T01"), &p.to_profile(), &SimulationOptions::default());
        assert_balanced(&r);
        assert_eq!(r.summary.traction_limit_exceeded_steps, 0, "{mode:?}");
        let sim_e = r.summary.energy_wheel_traction_kwh;
        assert!((sim_e - p.energy_wheel_traction_j / 3.6e6).abs() < 1e-9 * sim_e.max(1.0), "{sim_e}");
        assert!((r.summary.distance_km - 70.0).abs() < 1e-6);
    }
}

fn flat_track(length_km: f64, limit_kmh: f64, run_s: f64) -> TrackSpec {
    TrackSpec {
        name: "flat".into(),
        source: String::new(),
        rows: vec![
            TrackRow { stop: Some("A".into()), distance_km: 0.0, speed_limit_kmh: limit_kmh, departure_s: Some(0.0), ..Default::default() },
            TrackRow { stop: Some("B".into()), distance_km: length_km, speed_limit_kmh: 0.0, travel_time_s: Some(run_s), ..Default::default() },
        ],
    }
}

/// A train with constant effort and no resistance: hand-checkable kinematics.
fn ideal_vehicle(a_max: f64, b: f64) -> Vehicle {
    let mut spec = train("regional_emu_15kv").vehicle;
    spec.resistance = railwatt_core::spec::ResistanceSpec::Davis(railwatt_core::spec::train::DavisSpec {
        c0_kn: 0.0,
        c1_kn_per_kmh: 0.0,
        c2_kn_per_kmh2: 0.0,
        head_wind_kmh: 0.0,
        tunnel_factor: 1.0,
    });
    spec.traction_effort = railwatt_core::spec::EffortSpec::Parametric { max_force_kn: 1000.0, max_power_kw: 1e5, v2_kmh: None };
    spec.adhesion.traction_mu = 1.0;
    spec.traction_mass_t = spec.mass_t;
    spec.comfort = Some(railwatt_core::spec::train::ComfortSpec { max_acceleration_mps2: a_max, max_deceleration_mps2: b });
    Vehicle::from_spec(&spec)
}

#[test]
fn constant_acceleration_to_a_limit_then_braking_distance_v2_over_2a() {
    let (a, b) = (0.5, 0.8);
    let veh = ideal_vehicle(a, b);
    let v = 72.0 / 3.6;
    let p = plan(&veh, &flat_track(3.0, 72.0, 1e6), &opts(Mode::AllOut)).unwrap();
    // accelerating: v^2 = 2 a s until 20 m/s at 400 m; braking from 3000 - 250 m
    let s_acc = v * v / (2.0 * a);
    let s_brake = v * v / (2.0 * b);
    for st in &p.steps {
        let x = st.s + st.ds;
        if x <= s_acc + 1e-6 {
            assert!((st.v1 - (2.0 * a * x).sqrt()).abs() < 1e-9, "at {x} m");
            assert_eq!(st.drive, Drive::Accelerate);
        } else if st.s >= 3000.0 - s_brake - 1e-6 {
            assert!((st.v1 - (2.0 * b * (3000.0 - x)).max(0.0).sqrt()).abs() < 1e-9, "at {x} m");
            assert_eq!(st.drive, Drive::Brake);
        } else if st.s >= s_acc + 1e-6 && x <= 3000.0 - s_brake - 1e-6 {
            assert!((st.v0 - v).abs() < 1e-9 && (st.v1 - v).abs() < 1e-9);
            assert_eq!(st.drive, Drive::Cruise);
        }
    }
    // the time by hand: v/a + cruise + v/b
    let t = v / a + (3000.0 - s_acc - s_brake) / v + v / b;
    assert!((p.duration_s - t).abs() < 1e-6, "{} vs {t}", p.duration_s);
}

#[test]
fn braking_to_a_lower_limit_reaches_it_exactly_where_it_starts() {
    let veh = ideal_vehicle(0.5, 0.8);
    let mut track = flat_track(4.0, 108.0, 1e6);
    track.rows.insert(1, TrackRow { distance_km: 2.0, speed_limit_kmh: 54.0, ..Default::default() });
    let p = plan(&veh, &track, &opts(Mode::AllOut)).unwrap();
    let at = p.steps.iter().find(|s| (s.s + s.ds - 2000.0).abs() < 1e-9).unwrap();
    assert!((at.v1 - 15.0).abs() < 1e-9, "speed at the drop {} m/s", at.v1);
    // braking starts (v1^2 - v0^2) / (2 b) before: 30 -> 15 m/s at 0.8 m/s2 is 421.875 m
    let first_brake = p.steps.iter().find(|s| s.drive == Drive::Brake).unwrap();
    assert!((first_brake.s - (2000.0 - 421.875)).abs() < 5.0 + 1e-9, "{}", first_brake.s);
}

#[test]
fn speed_raise_waits_for_the_tail_of_the_train() {
    let veh = ideal_vehicle(0.5, 0.8);
    let mut track = flat_track(4.0, 54.0, 1e6);
    track.rows.insert(1, TrackRow { distance_km: 1.0, speed_limit_kmh: 108.0, ..Default::default() });
    let p = plan(&veh, &track, &opts(Mode::AllOut)).unwrap();
    let l = veh.length;
    for st in &p.steps {
        if st.s + st.ds <= 1000.0 + l + 1e-9 {
            assert!(st.v1 <= 15.0 + 1e-9, "accelerating before the tail clears, at {} m", st.s);
        }
    }
    let after = p.steps.iter().find(|s| s.s >= 1000.0 + l - 1e-9).unwrap();
    assert_eq!(after.drive, Drive::Accelerate);
    assert!((after.s - (1000.0 + l)).abs() < 1e-6);
}

#[test]
fn a_coast_down_a_gradient_follows_the_hand_computed_speed() {
    // no resistance: coasting on -10 per mille accelerates at g * 0.01 / (1 + rotating mass factor)
    let veh = ideal_vehicle(0.5, 0.8);
    let mut track = flat_track(6.0, 200.0, 330.0);
    track.rows[0].height_m = Some(60.0);
    track.rows[1].height_m = Some(0.0);
    let p = plan(&veh, &track, &PlanOptions { mode: Mode::Coasting, ..Default::default() }).unwrap();
    let g = railwatt_core::vehicle::G * 0.01 * veh.mass / veh.mass_eff;
    let mut checked = 0;
    for st in p.steps.iter().filter(|s| s.drive == Drive::Coast) {
        let want = (st.v0 * st.v0 + 2.0 * g * st.ds).sqrt();
        assert!((st.v1 - want).abs() < 1e-9, "coast step at {} m", st.s);
        checked += 1;
    }
    assert!(checked > 10);
}

#[test]
fn an_impossible_timetable_is_driven_all_out_with_its_shortfall() {
    let veh = vehicle();
    let p = plan(&veh, &flat_track(5.0, 140.0, 100.0), &opts(Mode::Coasting)).unwrap();
    let s = &p.sections[0];
    assert_eq!(s.mode, "all-out");
    assert!((s.shortfall_s - (s.all_out_s - 100.0)).abs() < 1e-9 && s.shortfall_s > 0.0);
}

#[test]
fn coasting_uphill_re_motors_instead_of_stalling() {
    let veh = vehicle();
    let mut track = flat_track(8.0, 120.0, 700.0);
    track.rows[0].height_m = Some(0.0);
    track.rows[1].height_m = Some(200.0); // 25 per mille up
    let p = plan(&veh, &track, &opts(Mode::Coasting)).unwrap();
    let s = &p.sections[0];
    assert!((s.achieved_s - 700.0).abs() <= 1.0, "{}", s.achieved_s);
    let v_min = p.steps[5..p.steps.len() - 50].iter().map(|s| s.v1).fold(f64::INFINITY, f64::min);
    assert!(v_min > 5.0, "the train crawls at {v_min} m/s");
}

#[test]
fn bad_tracks_are_refused_with_the_row() {
    let veh = vehicle();
    let bad = |f: &dyn Fn(&mut TrackSpec), path: &str, words: &str| {
        let mut t = regional_140();
        f(&mut t);
        let e = plan(&veh, &t, &opts(Mode::Coasting)).unwrap_err();
        assert!(e.issues().iter().any(|i| i.doc == "track" && i.path == path && i.message.contains(words)), "{e}");
    };
    bad(&|t| t.rows[3].distance_km = 1.0, "rows[3].distance_km", "distances must increase");
    bad(&|t| t.rows[4].arrival_s = Some(100.0), "rows[4].arrival_s", "before the departure");
    bad(&|t| t.rows[5].stopping_time_min = Some(-1.0), "rows[5].stopping_time_min", "negative dwell");
    bad(&|t| t.rows[6].speed_limit_kmh = 0.0, "rows[6].speed_limit_kmh", "only possible at the end");
    bad(&|t| t.rows[7].travel_time_s = Some(999.0), "rows[7].travel_time_s", "inconsistent times");
}

#[test]
fn no_traction_in_neutral_sections() {
    let veh = vehicle();
    let mut track = flat_track(6.0, 120.0, 260.0);
    track.rows.insert(1, TrackRow { distance_km: 2.5, speed_limit_kmh: 120.0, neutral_section: true, ..Default::default() });
    track.rows.insert(2, TrackRow { distance_km: 3.0, speed_limit_kmh: 120.0, ..Default::default() });
    for mode in [Mode::AllOut, Mode::Coasting] {
        let p = plan(&veh, &track, &opts(mode)).unwrap();
        let inside: Vec<_> = p.steps.iter().filter(|s| s.neutral).collect();
        assert!(!inside.is_empty());
        for s in inside {
            assert!(matches!(s.drive, Drive::Coast | Drive::Brake), "{:?} at {} m", s.drive, s.s);
            assert!(s.v1 <= s.v0 + 1e-12, "speed rises in the neutral section at {} m", s.s);
        }
        // simulated: nothing drawn from the catenary there, nothing unserved but the auxiliaries
        let t = train("regional_emu_15kv");
        let r = run(&t, &topology("T01"), &p.to_profile(), &SimulationOptions::default());
        assert_balanced(&r);
        let neutral = r.columns.get("neutral_section").unwrap();
        let pant = r.columns.get("pantograph_kw").unwrap();
        let ped = r.columns.get("power_electrodynamic_kw").unwrap();
        for i in 0..neutral.len() {
            if neutral[i] == 1.0 {
                assert_eq!(pant[i], 0.0);
                assert!(ped[i] <= 1e-6, "traction in the neutral section: {} kW", ped[i]);
            }
        }
    }
}

#[test]
fn a_null_electrified_cell_keeps_the_catenary() {
    let k: railwatt_core::spec::track::TrackSpec = railwatt_core::spec::from_json(
        "track",
        r#"{"name": "n", "rows": [{"stop": "A", "distance_km": 0, "speed_limit_kmh": 80, "electrified": null},
                                 {"stop": "B", "distance_km": 1, "speed_limit_kmh": 80, "electrified": 0, "travel_time_s": 90}]}"#,
    )
    .unwrap();
    assert!(k.rows[0].is_electrified());
    assert!(!k.rows[1].is_electrified());
}

/// All-out driving integrated in time at 0.01 s, written apart from the planner: the same
/// equations (effort curve, resistance, gradient and curve at the front of the train, the limits
/// under the whole train, comfort limits, full braking of eqs. 57-58 with resistance and gradient)
/// but none of its grid, steps or envelope code. The braking curve is integrated backwards in
/// space at 0.1 m by RK4 in `v^2 / 2`, the drive forwards by the midpoint rule in time, held
/// to the lower of the limit and the braking curve. Returns the running time of each section, s.
fn converged_all_out(veh: &Vehicle, track: &TrackSpec) -> Vec<f64> {
    let line = railwatt_core::planner::compile_track(track).unwrap();
    let (a_max, b_max) = veh.comfort.unwrap();
    let seg = |x: f64| line.segment(x);
    let static_force = |x: f64| {
        let i = seg(x);
        let r = if line.radius[i] >= railwatt_core::planner::line::STRAIGHT_RADIUS_M { f64::INFINITY } else { line.radius[i] };
        veh.gradient_force(line.gradient_permille[i]) + veh.curve_force(r)
    };
    let limit = |x: f64| {
        let (i0, i1) = (seg((x - veh.length).max(line.start[0])), seg(x));
        (i0..=i1).map(|i| line.limit[i]).fold(veh.max_speed, f64::min)
    };
    let accel = |v: f64, x: f64| {
        let i = seg(x);
        let f_t = if line.neutral[i] { 0.0 } else { veh.traction_max(v) };
        ((f_t - veh.resistance.force(v, line.tunnel[i]) - static_force(x)) / veh.mass_eff).min(a_max)
    };
    let decel = |v: f64, x: f64| ((veh.brake_force_max + veh.resistance.force(v, line.tunnel[seg(x)]) + static_force(x)) / veh.mass_eff).min(b_max);
    let mut times = Vec::new();
    for pair in line.stations.windows(2) {
        let (sa, sb) = (pair[0].1, pair[1].1);
        // the braking curve as w = v^2 / 2 at every h metres, backwards from the stop
        let h = 0.1;
        let n = ((sb - sa) / h).ceil() as usize;
        let h = (sb - sa) / n as f64;
        let mut w = vec![0.0; n + 1];
        for i in (0..n).rev() {
            let x = sb - (n - i) as f64 * h;
            let (w1, x1) = (w[i + 1], x + h);
            let f = |w: f64, x: f64| decel((2.0 * w.max(0.0)).sqrt(), x);
            let k1 = f(w1, x1);
            let k2 = f(w1 + 0.5 * h * k1, x1 - 0.5 * h);
            let k3 = f(w1 + 0.5 * h * k2, x1 - 0.5 * h);
            let k4 = f(w1 + h * k3, x);
            let wl = 0.5 * limit(x).powi(2);
            w[i] = (w1 + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).min(wl);
        }
        let curve = |x: f64| {
            let u = ((x - sa) / h).clamp(0.0, n as f64);
            let i = (u.floor() as usize).min(n - 1);
            let f = u - i as f64;
            (2.0 * (w[i] * (1.0 - f) + w[i + 1] * f).max(0.0)).sqrt()
        };
        let cap = |x: f64| limit(x).min(curve(x));
        let dt = 0.01;
        let (mut x, mut v, mut t) = (sa, 0.0, 0.0);
        loop {
            let a0 = accel(v, x);
            let a1 = accel(v + 0.5 * dt * a0, x + 0.5 * dt * v);
            let mut v1 = (v + dt * a1).max(0.0);
            let mut x1 = x + 0.5 * (v + v1) * dt;
            if v1 > cap(x1) {
                for _ in 0..4 {
                    v1 = cap(x1);
                    x1 = x + 0.5 * (v + v1) * dt;
                }
            }
            if x1 >= sb || v1 <= 0.0 && x > sa {
                // the last stretch to the stop at the deceleration it ends with
                t += 2.0 * (sb - x) / v;
                break;
            }
            (x, v, t) = (x1, v1, t + dt);
        }
        times.push(t);
    }
    times
}

#[test]
fn all_out_running_times_equal_a_converged_integration() {
    let mut freight = train("freight_traxx_15kv").vehicle;
    // brakes weaker than the comfort limit on the descents: braking capability decides there
    freight.max_brake_force_kn = Some(freight.mass_t * 0.3);
    let cases = [
        (Vehicle::from_spec(&train("regional_emu_15kv").vehicle), "stgallen_wil"),
        (Vehicle::from_spec(&freight), "fribourg_bern_freight"),
        (Vehicle::from_spec(&train("metro_750v").vehicle), "yizhuang_metro"),
        (Vehicle::from_spec(&train("high_speed_25kv").vehicle), "high_speed_line"),
    ];
    for (veh, name) in &cases {
        let track = library_track(name);
        let reference = converged_all_out(veh, &track);
        // within 0.05 % at 20 m steps and 0.01 % at the default 5 m and below
        for (step, tol) in [(20.0, 5e-4), (5.0, 1e-4), (1.0, 1e-4)] {
            let p = plan(veh, &track, &PlanOptions { mode: Mode::AllOut, max_step_m: step, ..Default::default() }).unwrap();
            for (s, r) in p.sections.iter().zip(&reference) {
                let gap = s.achieved_s / r - 1.0;
                println!("{name} {} -> {} at {step} m: {:.3} s, converged {r:.3} s ({:+.4} %)", s.from, s.to, s.achieved_s, 100.0 * gap);
                assert!(gap.abs() <= tol, "{name} {} -> {} at {step} m steps: {} s against {r} s", s.from, s.to, s.achieved_s);
            }
        }
    }
}

#[test]
fn brakes_weaker_than_the_comfort_limit_brake_earlier_and_softer() {
    // no resistance: on a descent of 10 per mille, full braking with force F decelerates at
    // (F - M g 0.01) / M_eff; with F / M_eff = 0.5 m/s2 that is below the comfort limit 0.8
    let (a, b) = (0.5, 0.8);
    let mut veh = ideal_vehicle(a, b);
    let mut track = flat_track(3.0, 72.0, 1e6);
    track.rows[0].height_m = Some(30.0);
    track.rows[1].height_m = Some(0.0);
    let comfort = plan(&veh, &track, &opts(Mode::AllOut)).unwrap();
    veh.brake_force_max = 0.5 * veh.mass_eff;
    let weak = plan(&veh, &track, &opts(Mode::AllOut)).unwrap();
    let d = 0.5 - railwatt_core::vehicle::G * 0.01 * veh.mass / veh.mass_eff;
    let v = 20.0;
    let s_brake = v * v / (2.0 * d);
    let braking: Vec<_> = weak.steps.iter().filter(|s| s.drive == Drive::Brake).collect();
    assert!((braking[0].s - (3000.0 - s_brake)).abs() < 1e-6, "braking starts at {} m, by hand {} m", braking[0].s, 3000.0 - s_brake);
    for st in &braking {
        // every braking step at the hand-computed deceleration, the last one stops at the station
        assert!((st.acceleration() + d).abs() < 1e-9, "{} m/s2 at {} m", st.acceleration(), st.s);
        assert!((st.v1 - (2.0 * d * (3000.0 - st.s - st.ds)).max(0.0).sqrt()).abs() < 1e-6, "at {} m", st.s);
    }
    let first_comfort = comfort.steps.iter().find(|s| s.drive == Drive::Brake).unwrap();
    assert!(braking[0].s < first_comfort.s - 100.0);
    // the time by hand: accelerating on the descent, cruising, braking at d
    let a_acc = a; // the comfort limit binds: the effort curve gives far more
    let s_acc = v * v / (2.0 * a_acc);
    let t = v / a_acc + (3000.0 - s_acc - s_brake) / v + v / d;
    assert!((weak.duration_s - t).abs() < 1e-6, "{} s, by hand {t} s", weak.duration_s);
}

#[test]
fn brakes_that_cannot_hold_the_train_are_refused_by_name() {
    let mut veh = ideal_vehicle(0.5, 0.8);
    let mut track = flat_track(3.0, 72.0, 1e6);
    track.rows[0].height_m = Some(90.0);
    track.rows[1].height_m = Some(0.0);
    // 30 per mille down needs M g 0.03 to stand still
    veh.brake_force_max = 0.5 * veh.mass * railwatt_core::vehicle::G * 0.03;
    let e = plan(&veh, &track, &opts(Mode::AllOut)).unwrap_err();
    assert!(e.issues().iter().any(|i| i.doc == "train" && i.path == "vehicle.max_brake_force_kn" && i.message.contains("cannot hold the train")), "{e}");
}
